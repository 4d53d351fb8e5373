#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""The Python package against the tools it wraps, in the same run.

    build/venv/bin/python bench/python_vs_tools.py [BUILD] [RUNS]

Inputs are made in $MIPKIT_BENCH_DIR (default /tmp/mipkit-bench/python) from
data/photo_500.png with the build's resample: a 4000x4000 photo, eight of
about 2048x2048 and 200 small textures (64 to 512 a side). Each row is the median of RUNS (default 5), the
two sides in turn:

- one 4000^2 texture (lanczos3): mkmip as a process, mipkit.make_texture in
  this process;
- eight of about 2048^2 (lanczos3): mkmip -o DIR/ against
  mipkit.distributed.make_textures;
- the 200 small ones: mkmip -o DIR/, mipkit.make_textures, and
  mipkit.distributed.make_textures on a LocalCluster of two 1-thread worker
  processes (started once, outside the timing; its start-up is printed).

Every output is compared with mkmip's first (cmp): a row whose bytes differ
fails the run.
"""

import filecmp
import os
import statistics
import subprocess
import sys
import time

import mipkit
import mipkit.distributed

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = sys.argv[1] if len(sys.argv) > 1 else os.path.join(REPO, "build")
RUNS = int(sys.argv[2]) if len(sys.argv) > 2 else 5
DIR = os.environ.get("MIPKIT_BENCH_DIR", "/tmp/mipkit-bench/python")
MKMIP = os.path.join(BUILD, "tools", "mkmip", "mkmip")
RESAMPLE = os.path.join(BUILD, "tools", "resample", "resample")
PHOTO = os.path.join(REPO, "data", "photo_500.png")


def prepare():
    os.makedirs(os.path.join(DIR, "small"), exist_ok=True)
    big = os.path.join(DIR, "photo4k.tif")
    if not os.path.exists(big):
        subprocess.run([RESAMPLE, PHOTO, "-o", big, "--size", "4000x4000", "--filter", "lanczos3"], check=True)
    small = []
    for i in range(200):
        path = os.path.join(DIR, "small", f"s{i:03d}.png")
        if not os.path.exists(path):
            w, h = 64 + (i * 37) % 449, 64 + (i * 53) % 449
            subprocess.run([RESAMPLE, PHOTO, "-o", path, "--size", f"{w}x{h}"], check=True)
        small.append(path)
    medium = []
    for i in range(8):
        path = os.path.join(DIR, f"m{i}.tif")
        if not os.path.exists(path):
            subprocess.run([RESAMPLE, PHOTO, "-o", path, "--size", f"{2048 - 64 * i}x2048"], check=True)
        medium.append(path)
    return big, small, medium


def timed(fn):
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def same_dirs(a, b):
    names = sorted(os.listdir(a))
    assert names == sorted(os.listdir(b)), (a, b)
    for n in names:
        assert filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False), n


def row(name, sides):
    times = {label: [] for label, _ in sides}
    for _ in range(RUNS):
        for label, fn in sides:
            times[label].append(timed(fn))
    medians = {label: statistics.median(t) for label, t in times.items()}
    base = medians[sides[0][0]]
    cells = "  ".join(f"{label} {m:.3f} s ({m / base:.2f}x)" for label, m in medians.items())
    print(f"{name:<26} {cells}", flush=True)


def main():
    big, small, medium = prepare()
    out = os.path.join(DIR, "out")
    os.makedirs(out, exist_ok=True)
    tool_tx, py_tx = os.path.join(out, "tool.tx"), os.path.join(out, "py.tx")
    row("4000^2 lanczos3", [
        ("mkmip", lambda: subprocess.run([MKMIP, big, "-o", tool_tx, "--filter", "lanczos3"], check=True)),
        ("make_texture", lambda: mipkit.make_texture(big, py_tx, filter="lanczos3")),
    ])
    assert filecmp.cmp(tool_tx, py_tx, shallow=False)

    from dask.distributed import Client, LocalCluster
    t = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        client.run(lambda: __import__("mipkit"))
        print(f"{'LocalCluster start-up':<26} {time.perf_counter() - t:.3f} s (2 workers, mipkit imported)")
        dirs = {k: os.path.join(out, k) for k in ("tool", "batch", "dask", "mtool", "mdask")}
        row("8 of 2048^2, lanczos3", [
            ("mkmip -o DIR/", lambda: subprocess.run([MKMIP, *medium, "-o", dirs["mtool"] + "/", "--filter",
                                                       "lanczos3"], check=True)),
            ("distributed", lambda: mipkit.distributed.make_textures(client, medium, dirs["mdask"], threads=1,
                                                                     filter="lanczos3", progress=False)),
        ])
        row("200 small, box", [
            ("mkmip -o DIR/", lambda: subprocess.run([MKMIP, *small, "-o", dirs["tool"] + "/"], check=True)),
            ("make_textures", lambda: mipkit.make_textures(small, dirs["batch"])),
            ("distributed", lambda: mipkit.distributed.make_textures(client, small, dirs["dask"], threads=1,
                                                                     progress=False)),
        ])
    same_dirs(dirs["tool"], dirs["batch"])
    same_dirs(dirs["tool"], dirs["dask"])
    same_dirs(dirs["mtool"], dirs["mdask"])
    print("every output the same bytes as mkmip's")


if __name__ == "__main__":
    main()
