# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""Arrays in (make_texture) and out (encode, write_image), option types, and
cancelling: a raising progress callback or Ctrl-C stops the jobs and leaves
no partial output."""

import _thread
import filecmp
import os
import signal
import threading
import time

import numpy as np
import pytest
import tifffile

import mipkit

from conftest import without_timing


@pytest.mark.parametrize("name", ["rgb8", "rgba8", "rgb16", "float", "gray"])
def test_an_array_makes_the_texture_its_file_makes(tmp_path, images, name):
    values = tifffile.imread(images[name])
    from_file = mipkit.make_texture(images[name], tmp_path / "file.tx", filter="lanczos3")
    from_array = mipkit.make_texture(values, tmp_path / "array.tx", filter="lanczos3")
    assert filecmp.cmp(tmp_path / "file.tx", tmp_path / "array.tx", shallow=False)
    assert from_array["input"] == "<array>"
    for k in ("input", "output"):
        del from_file[k], from_array[k]
    assert without_timing(from_file) == without_timing(from_array)
    assert not [f for f in os.listdir(tmp_path) if f.startswith(".")]


def test_float64_arrays_are_float32_ones(tmp_path, images):
    values = tifffile.imread(images["float"])
    mipkit.make_texture(values, tmp_path / "a.exr")
    mipkit.make_texture(values.astype(np.float64), tmp_path / "b.exr")
    assert filecmp.cmp(tmp_path / "a.exr", tmp_path / "b.exr", shallow=False)
    np.testing.assert_array_equal(mipkit.resample(values.astype(np.float64), scale=0.5),
                                  mipkit.resample(values, scale=0.5))


def test_array_alpha_and_colour_space_by_keyword(tmp_path, images):
    values = tifffile.imread(images["rgba8"])
    # The 4th channel as colour, not alpha: the same texture as a 4-channel raw file.
    entry = mipkit.make_texture(values, tmp_path / "a.tx", alpha=False, colorspace="raw")
    assert entry["colorspace"] == "raw" and entry["channels"] == 4
    with pytest.raises(mipkit.UsageError, match="array input"):
        mipkit.make_texture(images["rgba8"], tmp_path / "b.tx", alpha=False)
    with pytest.raises(mipkit.UsageError, match="depfile"):
        mipkit.make_texture(values, tmp_path / "b.tx", depfile=tmp_path / "b.d")


def srgb(linear):
    """IEC 61966-2-1, in double."""
    x = np.asarray(linear, dtype=np.float64)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(np.maximum(x, 0), 1 / 2.4) - 0.055)


def test_encode_is_the_srgb_formula_and_undoes_decoding(images):
    codes = tifffile.imread(images["rgb8"])
    linear = mipkit.pyramid(codes)[0]
    np.testing.assert_array_equal(mipkit.encode(linear), codes)  # every code round-trips
    ramp = np.linspace(-0.1, 1.2, 4096, dtype=np.float32).reshape(64, 64)
    want = np.clip(np.floor(255 * srgb(ramp) + 0.5), 0, 255).astype(np.uint8)
    np.testing.assert_array_equal(mipkit.encode(ramp), want)
    assert mipkit.encode(ramp, data_type="uint16").dtype == np.uint16
    np.testing.assert_array_equal(mipkit.encode(ramp, colorspace="linear", data_type="float"), ramp)
    # Premultiplied in, straight alpha out, as PNG stores it.
    rgba = tifffile.imread(images["rgba8"])
    out = mipkit.encode(mipkit.pyramid(rgba)[0])
    opaque = rgba[..., 3] == 255
    np.testing.assert_array_equal(out[..., 3], rgba[..., 3])
    np.testing.assert_array_equal(out[opaque], rgba[opaque])
    with pytest.raises(mipkit.UsageError, match="linear float"):
        mipkit.encode(codes)


def test_write_image_writes_what_encode_gives(tmp_path, images):
    linear = mipkit.resample(images["photo"], scale=0.25)
    mipkit.write_image(linear, tmp_path / "small.png")
    back = mipkit.pyramid(tmp_path / "small.png")[0]
    np.testing.assert_array_equal(mipkit.encode(back), mipkit.encode(linear))
    mipkit.write_image(linear, tmp_path / "small.exr", colorspace="linear", data_type="float")
    np.testing.assert_array_equal(mipkit.pyramid(tmp_path / "small.exr")[0], linear)


@pytest.mark.parametrize("tile", [32, "64"])
def test_an_option_of_the_wrong_type_is_a_usage_error_naming_it(tmp_path, images, tile):
    with pytest.raises(mipkit.UsageError, match="^tile: "):
        mipkit.make_texture(images["rgb8"], tmp_path / "a.tx", tile=tile)
    with pytest.raises(mipkit.UsageError, match="^filter: "):
        mipkit.make_texture(images["rgb8"], tmp_path / "a.tx", filter=3)


def test_a_raising_progress_cancels_the_job(tmp_path, images):
    def progress(fraction, phase):
        if phase == "filter":
            raise KeyError("stop")

    with pytest.raises(KeyError, match="stop"):
        mipkit.make_texture(images["photo"], tmp_path / "a.tx", filter="kaiser", progress=progress)
    assert os.listdir(tmp_path) == []  # no output, no temporary


def big_inputs(tmp_path, n):
    rng = np.random.default_rng(7)
    paths = []
    for i in range(n):
        p = tmp_path / f"in{i}.tif"
        tifffile.imwrite(str(p), rng.integers(0, 256, (1024, 1024, 3), dtype=np.uint8), photometric="rgb")
        paths.append(str(p))
    return paths


def test_ctrl_c_stops_a_batch_within_a_second(tmp_path):
    # A shell that starts the suite in the background (`... &`) starts Python
    # with SIGINT ignored, and then interrupt_main() does nothing: the test
    # installs Python's own handler for its run.
    inputs = big_inputs(tmp_path, 48)
    out = tmp_path / "out"
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    start = time.monotonic()
    try:
        mipkit.make_textures(inputs, out, filter="kaiser", threads=1)
    except KeyboardInterrupt:
        pass
    else:
        pytest.fail(f"the batch ran to its end in {time.monotonic() - start:.2f} s, not interrupted at 0.5 s")
    finally:
        signal.signal(signal.SIGINT, previous)
    stopped = time.monotonic() - start
    timer.join()
    assert stopped < 0.5 + 1.0, f"stopped {stopped:.2f} s after starting"
    written = os.listdir(out)
    assert len(written) < len(inputs)  # it did not run to the end
    assert not [f for f in written if f.startswith(".")]  # no temporaries
    for f in written:  # what is there is whole
        assert mipkit.make_texture(os.path.join(tmp_path, f[:-3] + ".tif"), tmp_path / "check.tx",
                                   filter="kaiser")["levels"]
        assert filecmp.cmp(out / f, tmp_path / "check.tx", shallow=False)
