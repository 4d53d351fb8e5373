# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""The GIL is released while libmip works: Python threads convert at once, and
Python code runs beside a conversion."""

import filecmp
import threading
import time

import numpy as np
import pytest
import tifffile

import mipkit
from conftest import run_tool


@pytest.fixture(scope="module")
def big(tmp_path_factory):
    """An input that takes a good part of a second with one thread."""
    d = tmp_path_factory.mktemp("big")
    rng = np.random.default_rng(3)
    path = d / "big.tif"
    tifffile.imwrite(path, rng.integers(0, 256, (2560, 2560, 3), dtype=np.uint8), photometric="rgb")
    return str(path)


def test_two_threads_convert_at_once(tmp_path, big, images):
    results, errors = {}, []

    def convert(name, source):
        try:
            results[name] = mipkit.make_texture(source, tmp_path / f"{name}.tx", filter="lanczos3", threads=1)
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=convert, args=("a", big)),
               threading.Thread(target=convert, args=("b", images["photo"]))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == [] and set(results) == {"a", "b"}
    for name, source in (("a", big), ("b", images["photo"])):
        run_tool("mkmip", source, "-o", tmp_path / f"{name}-tool.tx", "--filter", "lanczos3")
        assert filecmp.cmp(tmp_path / f"{name}.tx", tmp_path / f"{name}-tool.tx", shallow=False)


@pytest.mark.parametrize("call", ["make_texture", "resample", "pyramid"])
def test_python_runs_beside_a_conversion(tmp_path, big, call):
    jobs = {
        "make_texture": lambda: mipkit.make_texture(big, tmp_path / "t.tx", filter="lanczos3", threads=1),
        "resample": lambda: mipkit.resample(big, scale=1.9, filter="lanczos3", threads=1),
        "pyramid": lambda: mipkit.pyramid(big, filter="lanczos3", threads=1),
    }
    span = {}

    def work():
        span["start"] = time.perf_counter()
        jobs[call]()
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    # Held through the call, the GIL would let this loop run only at its edges
    # (a switch interval, 5 ms, before the call is entered).
    inside = [t for t in ticks if span["start"] + 0.02 < t < span["end"] - 0.02]
    assert span["end"] - span["start"] > 0.08
    assert len(inside) > 1000
