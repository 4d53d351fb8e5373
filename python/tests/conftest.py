# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""The tools the package is checked against (mkmip, resample, mipmem from the
CMake build: $MIPKIT_TOOLS, else build/tools), and test images written with
NumPy and tifffile, independently of mipkit."""

import json
import os
import subprocess

import numpy as np
import pytest
import tifffile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOLS = os.environ.get("MIPKIT_TOOLS") or os.path.join(REPO, "build", "tools")


def tool(name):
    path = os.path.join(TOOLS, name, name)
    if not os.access(path, os.X_OK):
        pytest.fail(f"{path}: not built (build the tools, or set MIPKIT_TOOLS to their directory)")
    return path


def run_tool(name, *args, check=True):
    """(exit status, stdout, stderr) of a tool run."""
    p = subprocess.run([tool(name), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"{name} {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def tool_json(name, *args):
    return json.loads(run_tool(name, *args)[1])


def without_timing(entry):
    """A --json file entry without what differs from run to run."""
    return {k: v for k, v in entry.items() if k not in ("seconds", "peak_memory_bytes")}


def write_tiff(path, values, **kwargs):
    tifffile.imwrite(str(path), values, photometric="minisblack" if values.ndim == 2 else "rgb", **kwargs)
    return str(path)


@pytest.fixture(scope="session")
def images(tmp_path_factory):
    """Inputs of awkward sizes and every array type, as files."""
    d = tmp_path_factory.mktemp("images")
    rng = np.random.default_rng(20261218)
    out = {}
    out["rgb8"] = write_tiff(d / "rgb8.tif", rng.integers(0, 256, (37, 53, 3), dtype=np.uint8))
    out["rgba8"] = write_tiff(d / "rgba8.tif", rng.integers(0, 256, (40, 31, 4), dtype=np.uint8),
                              extrasamples=["unassalpha"])
    out["rgb16"] = write_tiff(d / "rgb16.tif", rng.integers(0, 65536, (29, 64, 3), dtype=np.uint16))
    out["float"] = write_tiff(d / "float.tif", (rng.random((48, 33, 3)) * 4).astype(np.float32))
    out["gray"] = write_tiff(d / "gray.tif", rng.integers(0, 256, (17, 70), dtype=np.uint8))
    out["photo"] = os.path.join(REPO, "data", "photo_500.png")
    return out
