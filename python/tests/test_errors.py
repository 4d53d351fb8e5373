# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""Bad files raise mipkit.Error and bad options mipkit.UsageError, with the
tools' messages, and leave nothing behind."""

import os

import numpy as np
import pytest

import mipkit
from conftest import run_tool


def tool_message(tool, *args):
    status, _, err = run_tool(tool, *args, check=False)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(tool + ": ")
    return status, lines[0][len(tool) + 2:]


def test_missing_input(tmp_path):
    status, message = tool_message("mkmip", tmp_path / "none.png", "-o", tmp_path / "a.tx")
    with pytest.raises(mipkit.Error) as e:
        mipkit.make_texture(tmp_path / "none.png", tmp_path / "b.tx")
    assert status == 1 and type(e.value) is mipkit.Error and str(e.value) == message
    assert os.listdir(tmp_path) == []


def test_corrupt_input_leaves_an_existing_output_alone(tmp_path, images):
    bad = tmp_path / "bad.tif"
    bad.write_bytes(open(images["rgb8"], "rb").read()[:300])
    out = tmp_path / "out.tx"
    out.write_bytes(b"keep me")
    status, message = tool_message("mkmip", bad, "-o", out)
    with pytest.raises(mipkit.Error) as e:
        mipkit.make_texture(bad, out)
    assert status == 1 and str(e.value) == message
    assert out.read_bytes() == b"keep me"
    assert sorted(os.listdir(tmp_path)) == ["bad.tif", "out.tx"]


@pytest.mark.parametrize("keywords,args", [
    ({"filter": "bogus"}, ["--filter", "bogus"]),
    ({"wrap": "tile"}, ["--wrap", "tile"]),
    ({"data_type": "int8"}, ["-d", "int8"]),
    ({"nan": "zero"}, ["--nan", "zero"]),
    ({"compression": "jpeg"}, ["--compression", "jpeg"]),
    ({"colorspace": "no such space"}, ["--colorspace", "no such space"]),
])
def test_bad_options_are_usage_errors(tmp_path, images, keywords, args):
    status, message = tool_message("mkmip", images["rgb8"], "-o", tmp_path / "a.tx", *args)
    with pytest.raises(mipkit.UsageError) as e:
        mipkit.make_texture(images["rgb8"], tmp_path / "a.tx", **keywords)
    assert status == 2
    # Both name the option as their caller spells it ("--data-type: ...",
    # "data_type: ..."); the words after the name are the same.
    (keyword,) = keywords
    flag = next(o["flag"] for o in mipkit._OPTIONS if o["name"] == keyword)
    text = str(e.value)
    if text.startswith(keyword + ": "):
        text = flag + text[len(keyword):]
    assert text in message
    assert isinstance(e.value, mipkit.Error) and isinstance(e.value, ValueError)
    assert os.listdir(tmp_path) == []


def test_errors_name_options_as_python_spells_them(tmp_path, images):
    # The same check as mkmip's, worded with the keywords, not the flags.
    status, message = tool_message("mkmip", images["rgb8"], "-o", tmp_path / "a.tx", "--normal-map",
                                   "--colorspace", "srgb")
    assert status == 2 and "--normal-map" in message and "--colorspace" in message
    with pytest.raises(mipkit.UsageError) as e:
        mipkit.make_texture(images["rgb8"], tmp_path / "a.tx", normal_map=True, colorspace="srgb")
    assert "normal_map" in str(e.value) and "colorspace" in str(e.value) and "--" not in str(e.value)
    with pytest.raises(mipkit.UsageError) as e:
        mipkit.make_textures([images["rgb8"]], tmp_path / "d", normal_map=True, colorspace="srgb")
    assert "normal_map" in str(e.value) and "--" not in str(e.value)
    assert os.listdir(tmp_path) == []


def test_bad_values_and_unknown_keywords(tmp_path, images):
    with pytest.raises(mipkit.UsageError, match="tile"):
        mipkit.make_texture(images["rgb8"], tmp_path / "a.tx", tile=(0, 64))
    with pytest.raises(mipkit.UsageError, match="threads"):
        mipkit.make_texture(images["rgb8"], tmp_path / "a.tx", threads=-1)
    with pytest.raises(mipkit.UsageError, match="max_memory"):
        mipkit.make_texture(images["rgb8"], tmp_path / "a.tx", max_memory="lots")
    with pytest.raises(TypeError):
        mipkit.make_texture(images["rgb8"], tmp_path / "a.tx", filtr="box")
    with pytest.raises(mipkit.UsageError, match="two inputs"):
        mipkit.make_textures([images["rgb8"], images["rgb8"]], tmp_path / "d")
    assert not os.path.exists(tmp_path / "d")


def test_memory_cap_is_the_tools(tmp_path, images):
    status, message = tool_message("resample", images["photo"], "-o", tmp_path / "a.png", "--scale", "0.5",
                                   "--max-memory", "1M")
    with pytest.raises(mipkit.Error) as e:
        mipkit.resample(images["photo"], scale=0.5, max_memory="1M")
    assert status == 1 and str(e.value) == message
    with pytest.raises(mipkit.Error, match="more than the memory cap of 1 MiB"):
        mipkit.resample(np.zeros((1024, 1024, 4), np.uint8), scale=0.5, max_memory="1M")


def test_resample_and_memory_usage_errors(images):
    with pytest.raises(mipkit.UsageError, match="uint8, uint16, float16 or float32"):
        mipkit.resample(np.zeros((4, 4), np.int32), scale=1)
    with pytest.raises(mipkit.UsageError, match="dimensional"):
        mipkit.resample(np.zeros((4, 4, 3, 2), np.uint8), scale=1)
    with pytest.raises(mipkit.UsageError, match="no output size"):
        mipkit.resample(images["rgb8"])
    with pytest.raises(mipkit.UsageError, match="unknown filter 'sinc'"):
        mipkit.resample(images["rgb8"], scale=0.5, filter="sinc")
    with pytest.raises(mipkit.UsageError, match="empty"):
        mipkit.memory(0, 4)
    status, message = tool_message("mipmem", "--size", "4294967296x4294967296", "--data-type", "float")
    with pytest.raises(mipkit.Error) as e:
        mipkit.memory(4294967296, 4294967296, data_type="float")
    assert status == 1 and type(e.value) is mipkit.Error and str(e.value) == message
    with pytest.raises(mipkit.UsageError, match="unknown block format 'bc9'"):
        mipkit.memory(64, 64, block="bc9")
