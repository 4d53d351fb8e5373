# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""mipkit.distributed on a LocalCluster of two worker processes: mkmip's bytes,
update skips, one bad input fails only its own entry, a killed worker's task
is run again and leaves no partial file."""

import filecmp
import json
import os
import signal
import threading
import time

import numpy as np
import pytest
import tifffile

import dask  # the package's "test" extra installs dask[distributed]
import dask.distributed as distributed

import mipkit
import mipkit.distributed
from conftest import run_tool, without_timing


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    """24 images of assorted sizes and types, and one that is not an image."""
    d = tmp_path_factory.mktemp("batch")
    rng = np.random.default_rng(1218)
    inputs = []
    for i in range(24):
        h, w = int(rng.integers(1, 300)), int(rng.integers(1, 300))
        if i % 3 == 0:
            values = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
        elif i % 3 == 1:
            values = rng.integers(0, 65536, (h, w, 4), dtype=np.uint16)
        else:
            values = (rng.random((h, w, 3)) * 2).astype(np.float32)
        path = d / f"tex{i:02d}.tif"
        tifffile.imwrite(path, values, photometric="rgb",
                         extrasamples=["unassalpha"] if values.shape[2] == 4 else None)
        inputs.append(str(path))
    bad = d / "broken.tif"
    bad.write_bytes(b"II*\x00 this is no TIFF")
    inputs.insert(7, str(bad))
    return inputs


def mkmip_batch(inputs, out_dir, *args):
    status, out, err = run_tool("mkmip", *inputs, "-o", f"{out_dir}/", "--json", *args, check=False)
    return status, json.loads(out)["files"], err


def test_batch_is_mkmips_bytes_and_update_skips(tmp_path, client, batch):
    ours = tmp_path / "ours" / "textures"
    results = mipkit.distributed.make_textures(client, batch, ours, filter="lanczos3", wrap="periodic")
    status, files, err = mkmip_batch(batch, tmp_path / "theirs", "--filter", "lanczos3", "--wrap", "periodic")
    assert status == 1
    assert [r["input"] for r in results] == batch  # input order
    for r, f in zip(results, files):
        if "error" in f:
            assert r == {"input": f["input"], "output": str(ours / "broken.tx"), "error": f["error"]}
            assert f"mkmip: {f['error']}" in err
            continue
        assert "error" not in r and not r["skipped"]
        assert filecmp.cmp(r["output"], f["output"], shallow=False), r["output"]
        expected = without_timing(f)
        expected["output"] = r["output"]
        assert without_timing(r) == expected
    assert sum("error" in r for r in results) == 1 and "error" in results[7]
    assert sorted(os.listdir(ours)) == sorted(os.path.basename(r["output"]) for r in results if "error" not in r)

    again = mipkit.distributed.make_textures(client, batch, ours, filter="lanczos3", wrap="periodic",
                                             update=True, progress=False)
    assert [r.get("skipped") for r in again] == [None if "error" in r else True for r in results]
    assert again[7]["error"] == results[7]["error"]


def test_options_are_checked_before_anything_is_submitted(tmp_path, client, batch):
    with pytest.raises(mipkit.UsageError, match="unknown filter"):
        mipkit.distributed.make_textures(client, batch, tmp_path / "out", filter="sinc")
    with pytest.raises(mipkit.UsageError, match="two inputs"):
        mipkit.distributed.make_textures(client, [batch[0], batch[0]], tmp_path / "out")
    assert not os.path.exists(tmp_path / "out")
    assert mipkit.distributed.make_textures(client, [], tmp_path / "empty") == []


def test_exr_batch(tmp_path, client, batch):
    results = mipkit.distributed.make_textures(client, batch[:4], tmp_path / "a", format="exr", data_type="half",
                                               progress=False)
    run_tool("mkmip", *batch[:4], "-o", f"{tmp_path / 'b'}/", "--format", "exr", "-d", "half")
    for r in results:
        assert r["output"].endswith(".exr")
        assert filecmp.cmp(r["output"], tmp_path / "b" / os.path.basename(r["output"]), shallow=False)


def big_input(tmp_path, seed):
    """An input that takes a worker a second or more with one thread."""
    src = tmp_path / "big.tif"
    rng = np.random.default_rng(seed)
    tifffile.imwrite(src, rng.integers(0, 256, (4096, 4096, 3), dtype=np.uint8), photometric="rgb")
    return src


def kill_the_writer(out_dir, runner):
    """SIGKILLs the worker process writing big.tx while `runner` waits for the
    batch: the writer's temporary, .big.tx.mipkit-PID-N.tmp, names it."""
    deadline = time.monotonic() + 120
    while runner.is_alive() and time.monotonic() < deadline:
        for name in os.listdir(out_dir) if out_dir.exists() else []:
            if name.startswith(".big.tx.mipkit-"):
                pid = int(name.split("-")[1])
                os.kill(pid, signal.SIGKILL)
                return pid
        time.sleep(0.001)
    return None


def test_a_killed_worker_leaves_no_partial_file(tmp_path, client):
    src = big_input(tmp_path, 9)
    out_dir = tmp_path / "out"
    result = {}
    runner = threading.Thread(target=lambda: result.update(r=mipkit.distributed.make_textures(
        client, [str(src)], out_dir, filter="lanczos3", threads=1, progress=False)))
    runner.start()
    killed = kill_the_writer(out_dir, runner)
    runner.join()
    assert killed is not None, "the task finished before its temporary was seen"
    [entry] = result["r"]
    assert "error" not in entry, entry
    run_tool("mkmip", src, "-o", tmp_path / "tool.tx", "--filter", "lanczos3")
    assert filecmp.cmp(out_dir / "big.tx", tmp_path / "tool.tx", shallow=False)
    assert os.listdir(out_dir) == ["big.tx"]  # the killed attempt's temporary is gone


def test_stale_temporaries_are_taken_over(tmp_path, client, batch):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    stale = out_dir / ".tex00.tx.mipkit-4242-0.tmp"
    stale.write_bytes(b"half a file")
    other = out_dir / ".tex001.tx.mipkit-4242-0.tmp"  # another output's: not touched
    other.write_bytes(b"x")
    [entry] = mipkit.distributed.make_textures(client, batch[:1], out_dir, progress=False)
    assert "error" not in entry
    assert sorted(os.listdir(out_dir)) == [other.name, "tex00.tx"]


def test_a_task_dask_gives_up_on_fails_only_its_entry(tmp_path, batch):
    src = big_input(tmp_path, 10)
    out_dir = tmp_path / "out"
    inputs = [str(src), batch[0]]
    result = {}
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     dashboard_address=":0") as cluster, distributed.Client(cluster) as c:
        runner = threading.Thread(target=lambda: result.update(r=mipkit.distributed.make_textures(
            c, inputs, out_dir, filter="lanczos3", threads=1, progress=False)))
        runner.start()
        killed = kill_the_writer(out_dir, runner)
        runner.join()
    assert killed is not None, "the task finished before its temporary was seen"
    lost, fine = result["r"]
    assert lost["input"] == str(src) and "the cluster lost the task" in lost["error"], lost
    assert "error" not in fine and fine["output"] == str(out_dir / "tex00.tx")
    assert os.listdir(out_dir) == ["tex00.tx"]  # nothing of the lost one, not even its temporary
