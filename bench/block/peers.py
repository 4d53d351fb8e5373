# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""What bench/block/bc_vs_peers.py and bc6h_vs_ispc.py share: the images'
centre crops, the median of RUNS timings, and mipkit's encoder run as
bench/block/encode_image (one thread) on a raw file."""

import os
import subprocess
import time

import imagecodecs
import numpy as np

RUNS = int(os.environ.get("RUNS", "3"))


def centre_crop(path):
    """The image's RGB (8-bit), its centre 1024² (or less, whole blocks)."""
    a = imagecodecs.imread(path)[..., :3]
    h, w = a.shape[:2]
    side = min(1024, h // 4 * 4, w // 4 * 4)
    y, x = (h - side) // 2, (w - side) // 2
    return np.ascontiguousarray(a[y:y + side, x:x + side])


def image_name(path):
    """A wallpaper's name: .../NAME/contents/images/FILE."""
    return os.path.basename(os.path.dirname(os.path.dirname(os.path.dirname(path))))


def median_time(run):
    times, out = [], None
    for _ in range(RUNS):
        seconds, out = run()
        times.append(seconds)
    return sorted(times)[len(times) // 2], out


def wall(f):
    def run():
        t = time.perf_counter()
        out = f()
        return time.perf_counter() - t, out
    return run


def mipkit(work, fmt, effort, texels):
    """A run of mipkit's encoder on `texels` (RGBA8, or RGB half for bc6h)."""
    h, w = texels.shape[:2]
    raw, out = os.path.join(work, "bench.texels"), os.path.join(work, "bench.blocks")
    texels.tofile(raw)

    def run():
        seconds = float(subprocess.run([os.path.join(work, "encode_image"), fmt, str(effort), raw, str(w), str(h),
                                        out], check=True, capture_output=True, text=True).stdout)
        with open(out, "rb") as f:
            return seconds, f.read()
    return run
