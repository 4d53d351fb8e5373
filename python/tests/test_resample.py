# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""resample gives resample -d float's values; pyramid gives mkmip's levels;
memory gives mipmem --json."""

import numpy as np
import pytest
import tifffile

import mipkit
from conftest import run_tool, tool_json


def tool_float(tmp_path, image, *args):
    """resample -d float's output, as stored (uncompressed float TIFF)."""
    out = tmp_path / "tool.tif"
    run_tool("resample", image, "-o", out, "-d", "float", "--compression", "none", *args)
    values = tifffile.imread(out)
    return values if values.ndim == 3 else values[:, :, None]


METHODS = [
    ({"filter": "lanczos3"}, ["--filter", "lanczos3"]),
    ({"filter": "box", "wrap": "periodic"}, ["--filter", "box", "--wrap", "periodic"]),
    ({"filter": "mitchell", "wrap": "mirror"}, ["--filter", "mitchell", "--wrap", "mirror"]),
    ({"filter": "point"}, ["--filter", "point"]),
    ({"supersample": 3, "wrap": "black"}, ["--supersample", "3", "--wrap", "black"]),
]
SIZES = [({"size": (20, 13)}, ["--size", "20x13"]), ({"scale": 2.5}, ["--scale", "2.5"]),
         ({"size": (None, 7)}, ["--height", "7"]), ({"scale": (0.5, 3)}, ["--scale", "0.5x3"])]


@pytest.mark.parametrize("method,method_args", METHODS)
@pytest.mark.parametrize("size,size_args", SIZES)
def test_linear_input_equals_the_tool_exactly(tmp_path, images, method, method_args, size, size_args):
    ours = mipkit.resample(images["float"], **method, **size)
    theirs = tool_float(tmp_path, images["float"], *method_args, *size_args)
    assert ours.dtype == np.float32 and ours.shape == theirs.shape
    assert np.array_equal(ours, theirs)
    # The same values from the array as from the file.
    array = tifffile.imread(images["float"])
    assert np.array_equal(mipkit.resample(array, **method, **size), ours)


@pytest.mark.parametrize("name", ["rgb8", "rgba8", "rgb16", "photo", "gray"])
def test_srgb_input_is_the_tools_values_decoded(tmp_path, images, name):
    ours = mipkit.resample(images[name], size=(23, 19), filter="catmull-rom")
    encoded = tool_float(tmp_path, images[name], "--size", "23x19", "--filter", "catmull-rom").astype(np.float64)
    # IEC 61966-2-1, in double: the tool wrote sRGB-encoded floats (alpha is never encoded).
    decoded = np.where(encoded <= 0.04045, encoded / 12.92, ((encoded + 0.055) / 1.055) ** 2.4)
    if encoded.shape[2] == 4:
        decoded[..., 3] = encoded[..., 3]
    assert ours.shape == encoded.shape
    np.testing.assert_allclose(ours, decoded, rtol=1e-6, atol=1e-7)
    assert ours.min() >= 0  # colour is clamped after negative lobes, as the tool does


def test_arrays_read_as_files(images):
    for name in ("rgb8", "rgba8", "rgb16", "gray"):
        array = tifffile.imread(images[name])
        assert np.array_equal(mipkit.resample(array, scale=0.5), mipkit.resample(images[name], scale=0.5)), name
    # A strided view is read as its values.
    array = tifffile.imread(images["rgb8"])
    view = array[::2, ::3]
    assert np.array_equal(mipkit.resample(view, scale=1), mipkit.resample(np.ascontiguousarray(view), scale=1))


def test_integer_codes_decode_exactly():
    codes = np.arange(256, dtype=np.uint8).reshape(16, 16)
    values = mipkit.resample(codes, scale=1, filter="point")[:, :, 0].astype(np.float64)
    e = np.arange(256) / 255.0
    srgb = np.where(e <= 0.04045, e / 12.92, ((e + 0.055) / 1.055) ** 2.4).reshape(16, 16)
    assert np.abs(values - srgb).max() <= 6e-8
    linear = mipkit.resample(codes, scale=1, filter="point", colorspace="linear")[:, :, 0]
    assert np.array_equal(linear, (np.arange(256) / 255.0).astype(np.float32).reshape(16, 16))


def test_alpha_is_premultiplied_in_linear_light():
    straight = np.zeros((4, 4, 4), np.uint8)
    straight[..., :3] = 255
    straight[..., 3] = 51  # 0.2
    out = mipkit.resample(straight, scale=0.5, filter="box")
    np.testing.assert_allclose(out[..., 3], 0.2, rtol=1e-6)
    np.testing.assert_allclose(out[..., :3], 0.2, rtol=1e-6)
    # float16 arrays are read as premultiplied (as OpenEXR stores them).
    half = np.full((4, 4, 4), 0.25, np.float16)
    np.testing.assert_allclose(mipkit.resample(half, scale=0.5), 0.25, rtol=1e-6)


def test_results_own_libmip_memory():
    out = mipkit.resample(np.ones((8, 8, 3), np.float32), scale=0.5)
    assert not out.flags["OWNDATA"] and out.base is not None and out.flags["C_CONTIGUOUS"]
    out[0, 0, 0] = 7  # writable
    del out


def test_box_pyramid_is_block_means():
    rng = np.random.default_rng(5)
    level = rng.random((32, 16, 3)).astype(np.float32)
    levels = mipkit.pyramid(level)
    assert [l.shape[:2] for l in levels] == [(32, 16), (16, 8), (8, 4), (4, 2), (2, 1), (1, 1)]
    assert np.array_equal(levels[0], level)
    for a, b in zip(levels, levels[1:]):
        h, w = b.shape[:2]
        if a.shape[1] == 1:  # an axis at 1 is not filtered again
            want = a.astype(np.float64).reshape(h, 2, 1, 3).mean(axis=1)
        else:
            want = a.astype(np.float64).reshape(h, 2, w, 2, 3).mean(axis=(1, 3))
        np.testing.assert_allclose(b, want, rtol=2e-7, atol=1e-7)


@pytest.mark.parametrize("filter,wrap", [("box", "clamp"), ("lanczos3", "periodic"), ("kaiser", "mirror")])
def test_pyramid_is_mkmips_levels(tmp_path, images, filter, wrap):
    out = tmp_path / "t.tx"
    run_tool("mkmip", images["float"], "-o", out, "-d", "float", "--compression", "none", "--filter", filter,
             "--wrap", wrap)
    levels = mipkit.pyramid(images["float"], filter=filter, wrap=wrap)
    with tifffile.TiffFile(out) as tif:
        stored = [p.asarray() for p in tif.pages]
    assert len(stored) == len(levels)
    for ours, theirs in zip(levels, stored):
        assert np.array_equal(ours, theirs.reshape(ours.shape))


MEMORY = [
    ((4096, 4096), {}, []),
    ((1000, 333), {"channels": 3, "data_type": "half", "tile": (64, 64)},
     ["--channels", "3", "--data-type", "half", "--tile", "64", "64"]),
    ((2048, 1024), {"block": "bc7", "tile": (128, 128)}, ["--block", "bc7", "--tile", "128", "128"]),
    ((300, 200), {"ripmap": True, "levels": 4, "data_type": "float"},
     ["--ripmap", "--levels", "4", "--data-type", "float"]),
    ((65536, 1), {"channels": 1, "data_type": "uint16"}, ["--channels", "1", "--data-type", "uint16"]),
]


@pytest.mark.parametrize("size,keywords,args", MEMORY)
def test_memory_is_mipmem(size, keywords, args):
    assert mipkit.memory(*size, **keywords) == tool_json("mipmem", "--size", f"{size[0]}x{size[1]}", "--json",
                                                         *args)


def test_memory_of_a_square_pyramid_is_a_third_more():
    r = mipkit.memory(8192, 8192, channels=1)
    assert r["level0_bytes"] == 8192 * 8192
    assert r["total_bytes"] == sum(4 ** k for k in range(14))  # 8192^2 + 4096^2 + ... + 1
    assert abs(r["overhead"] - 1 / 3) < 1e-7


def peak_growth(setup, call):
    """How much a fresh process's peak resident memory grows during `call`, in MiB.

    The peak is /proc/self/status's VmHWM, the process's own: getrusage's
    ru_maxrss keeps the high-water mark of the image exec replaced, that is
    of the pytest process that forked it, which hides the call's growth once
    pytest itself has grown past it (late in a full run)."""
    import subprocess
    import sys
    code = f"""
import numpy as np, mipkit
def hwm():
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1])
{setup}
mipkit.resample(np.ones((8, 8, 4), np.float32), scale=0.5)  # libraries loaded, pools started
before = hwm()
{call}
print((hwm() - before) / 1024)
"""
    return float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                check=True).stdout)


def test_linear_float_arrays_are_read_in_place():
    # 256 MiB of float32 RGBA (premultiplied, as float arrays are read).
    setup = "a = np.full((4096, 4096, 4), 0.5, np.float32)"
    in_place = peak_growth(setup, "mipkit.resample(a, size=(16, 16), filter='box', threads=1)")
    assert in_place < 48, in_place
    # Values that need decoding are copied once, to float: the same image as sRGB codes.
    decoded = peak_growth(setup, "mipkit.resample(a, size=(16, 16), filter='box', threads=1, colorspace='srgb')")
    assert decoded > 200, decoded
