# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""make_texture and make_textures write mkmip's bytes and report mkmip's JSON."""

import filecmp
import os

import numpy as np
import pytest

import mipkit
from conftest import run_tool, tool_json, without_timing

# (input, keywords, the same as mkmip options, output extension)
CASES = [
    ("photo", {}, [], ".tx"),
    ("photo", {"filter": "lanczos3", "wrap": "periodic"}, ["--filter", "lanczos3", "--wrap", "periodic"], ".tx"),
    ("rgba8", {"filter": "mitchell", "swrap": "mirror", "twrap": "black", "tile": (16, 32)},
     ["--filter", "mitchell", "--swrap", "mirror", "--twrap", "black", "--tile", "16", "32"], ".tx"),
    ("rgb16", {"filter": "kaiser", "data_type": "half", "compression": "piz"},
     ["--filter", "kaiser", "-d", "half", "--compression", "piz"], ".exr"),
    ("float", {"filter": "catmull-rom", "data_type": "float", "compression": "none"},
     ["--filter", "catmull-rom", "-d", "float", "--compression", "none"], ".tx"),
    ("gray", {"filter": "gaussian", "mipmap": False, "data_type": "uint16"},
     ["--filter", "gaussian", "--nomipmap", "-d", "uint16"], ".tx"),
    ("rgba8", {"alpha_coverage": 0.5, "opaque_detect": True, "colorspace": "linear"},
     ["--alpha-coverage", "0.5", "--opaque-detect", "--colorspace", "linear"], ".exr"),
    ("rgb8", {"normal_map": True, "colorspace": "raw", "filter": "triangle", "threads": 1},
     ["--normal-map", "--colorspace", "raw", "--filter", "triangle", "--threads", "1"], ".tx"),
    ("gray", {"bumpslopes": True, "uvslopes_scale": 256, "data_type": "half"},
     ["--bumpslopes", "--uvslopes_scale", "256", "-d", "half"], ".exr"),
    ("rgb16", {"envlatl": True, "filter": "lanczos3", "data_type": "float"},
     ["--envlatl", "--filter", "lanczos3", "-d", "float"], ".exr"),
    ("rgb8", {"lightprobe": True}, ["--lightprobe"], ".tx"),
    ("rgb16", {"hicomp": True, "filter": "lanczos3", "data_type": "half"},
     ["--hicomp", "--filter", "lanczos3", "-d", "half"], ".exr"),
    ("rgb16", {"sharpen": 0.5, "resize": True, "nchannels": 2, "chnames": "a,b", "data_type": "half"},
     ["--sharpen", "0.5", "--resize", "--nchannels", "2", "--chnames", "a,b", "-d", "half"], ".exr"),
    ("gray", {"shadow": True, "attributes": {"Artist": "a b", "Copyright": "c"}},
     ["--shadow", "--attrib", "Artist", "a b", "--sattrib", "Copyright", "c"], ".tx"),
    # --swrap overrides --wrap on its axis wherever it stands on the line.
    ("rgb8", {"swrap": "periodic", "wrap": "mirror", "update": True, "keep_mtime": True},
     ["--swrap", "periodic", "--wrap", "mirror", "-u", "--keep-mtime"], ".tx"),
]


@pytest.mark.parametrize("name,keywords,args,ext", CASES)
def test_same_bytes_and_report_as_mkmip(tmp_path, images, name, keywords, args, ext):
    ours, theirs = tmp_path / ("ours" + ext), tmp_path / ("theirs" + ext)
    entry = mipkit.make_texture(images[name], ours, **keywords)
    doc = tool_json("mkmip", images[name], "-o", theirs, "--json", *args)
    assert filecmp.cmp(ours, theirs, shallow=False)
    expected = without_timing(doc["files"][0])
    expected["output"] = str(ours)
    assert without_timing(entry) == expected
    assert entry["peak_memory_bytes"] > 0 and set(entry["seconds"]) == {"read", "filter", "write"}


def test_update_skips_an_up_to_date_output(tmp_path, images):
    out = tmp_path / "t.tx"
    assert not mipkit.make_texture(images["photo"], out, filter="lanczos3")["skipped"]
    before = os.stat(out).st_mtime_ns
    assert mipkit.make_texture(images["photo"], out, filter="lanczos3", update=True)["skipped"]
    assert os.stat(out).st_mtime_ns == before
    # Other options: another hash, so written again.
    assert not mipkit.make_texture(images["photo"], out, filter="box", update=True)["skipped"]


def test_wrap_then_one_axis(tmp_path, images):
    out = tmp_path / "w.tx"
    entry = mipkit.make_texture(images["rgb8"], out, swrap="periodic", wrap="mirror")
    assert "swrap=periodic,twrap=mirror" in entry["options"]
    run_tool("mkmip", images["rgb8"], "-o", tmp_path / "c.tx", "--twrap", "black", "--wrap", "periodic")
    assert filecmp.cmp(tmp_path / "c.tx", mipkit.make_texture(images["rgb8"], tmp_path / "p.tx", wrap="periodic",
                                                              twrap="black")["output"], shallow=False)


def test_keep_mtime_leaves_a_skipped_outputs_time(tmp_path, images):
    src, out = tmp_path / "in.tif", tmp_path / "t.tx"
    with open(images["rgb8"], "rb") as f, open(src, "wb") as g:
        g.write(f.read())
    mipkit.make_texture(src, out)
    os.utime(out, (1e9, 1e9))  # older than its input
    assert mipkit.make_texture(src, out, update=True, keep_mtime=True)["skipped"]
    assert os.stat(out).st_mtime == 1e9
    assert mipkit.make_texture(src, out, update=True)["skipped"]
    assert os.stat(out).st_mtime == os.stat(src).st_mtime


def test_depfile_as_mkmip_writes_it(tmp_path, images):
    mipkit.make_texture(images["photo"], tmp_path / "a.tx", depfile=tmp_path / "a.d")
    run_tool("mkmip", images["photo"], "-o", tmp_path / "b.tx", "--depfile", tmp_path / "b.d")
    ours = (tmp_path / "a.d").read_text().replace("a.tx", "X")
    theirs = (tmp_path / "b.d").read_text().replace("b.tx", "X")
    assert ours == theirs and images["photo"] in ours


def test_batch_is_mkmip_batch(tmp_path, images):
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n not really")
    inputs = [images["photo"], images["rgb8"], str(bad), images["rgb16"], images["gray"]]
    entries = mipkit.make_textures(inputs, tmp_path / "ours" / "deeper", filter="lanczos3", format="exr")
    status, out, err = run_tool("mkmip", *inputs, "-o", tmp_path / "theirs/", "--filter", "lanczos3",
                                "--format", "exr", "--json", check=False)
    assert status == 1
    import json
    files = json.loads(out)["files"]
    assert [e["input"] for e in entries] == inputs
    for ours, theirs in zip(entries, files):
        if "error" in theirs:
            assert ours["error"] == theirs["error"]
            assert f"mkmip: {ours['error']}" in err
            assert not os.path.exists(ours["output"])
            continue
        assert filecmp.cmp(ours["output"], theirs["output"], shallow=False)
        expected = without_timing(theirs)
        expected["output"] = ours["output"]
        assert without_timing(ours) == expected
    assert sum("error" in e for e in entries) == 1 and "error" in entries[2]


def test_a_udim_set_is_mkmips_set(tmp_path):
    """tex.<UDIM>.tif through make_textures and through mkmip: the same tiles,
    byte for byte, each depending on the tile beside it."""
    from conftest import write_tiff
    rng = np.random.default_rng(7)
    for udim in (1001, 1002, 1011):
        write_tiff(tmp_path / f"tex.{udim}.tif", rng.integers(0, 256, (32, 32, 3), dtype=np.uint8))
    pattern = str(tmp_path / "tex.<UDIM>.tif")
    entries = mipkit.make_textures([pattern], tmp_path / "ours", filter="lanczos3")
    run_tool("mkmip", pattern, "-o", tmp_path / "theirs/", "--filter", "lanczos3")
    assert [os.path.basename(e["output"]) for e in entries] == ["tex.1001.tx", "tex.1002.tx", "tex.1011.tx"]
    for e in entries:
        assert filecmp.cmp(e["output"], tmp_path / "theirs" / os.path.basename(e["output"]), shallow=False)
        assert "udim=" in e["options"]
    listed = mipkit.make_textures([tmp_path / "tex.1001.tif", tmp_path / "tex.1002.tif", tmp_path / "tex.1011.tif"],
                                  tmp_path / "listed", udim=True, filter="lanczos3")
    assert all(filecmp.cmp(a["output"], b["output"], shallow=False) for a, b in zip(entries, listed))


def test_mipimages_are_mkmips(tmp_path, images):
    """The caller's own level 1 (maketx --mipimage) through Python and mkmip:
    the same bytes."""
    from conftest import write_tiff
    level1 = write_tiff(tmp_path / "l1.tif", np.full((18, 26, 3), 200, dtype=np.uint8))
    mipkit.make_texture(images["rgb8"], tmp_path / "ours.tx", mipimages=[level1])
    run_tool("mkmip", images["rgb8"], "-o", tmp_path / "theirs.tx", "--mipimage", level1)
    assert filecmp.cmp(tmp_path / "ours.tx", tmp_path / "theirs.tx", shallow=False)
    with pytest.raises(mipkit.UsageError, match="mipimages: expected a list of strings"):
        mipkit.make_texture(images["rgb8"], tmp_path / "x.tx", mipimages=level1)


def test_formats_through_openimageio(tmp_path, images):
    # A PPM is read through mipkit's OpenImageIO module, found beside the extension
    # (JPEG, Targa, BMP and HDR are read directly).
    ppm = tmp_path / "noise.ppm"
    pixels = np.random.default_rng(3).integers(0, 256, (45, 67, 3), dtype=np.uint8)
    ppm.write_bytes(b"P6\n67 45\n255\n" + pixels.tobytes())
    mipkit.make_texture(ppm, tmp_path / "ours.tx", filter="lanczos3")
    run_tool("mkmip", ppm, "-o", tmp_path / "theirs.tx", "--filter", "lanczos3")
    assert filecmp.cmp(tmp_path / "ours.tx", tmp_path / "theirs.tx", shallow=False)


@pytest.mark.parametrize("threads", [1, 0])
def test_progress_is_reported_and_changes_nothing(tmp_path, images, threads):
    calls = []
    mipkit.make_texture(images["photo"], tmp_path / "ours.tx", filter="lanczos3", threads=threads,
                        progress=lambda fraction, phase: calls.append((fraction, phase)))
    run_tool("mkmip", images["photo"], "-o", tmp_path / "theirs.tx", "--filter", "lanczos3")
    assert filecmp.cmp(tmp_path / "ours.tx", tmp_path / "theirs.tx", shallow=False)
    assert len(calls) >= 3 and calls[-1] == (1.0, "write")
    assert {p for _, p in calls} <= {"read", "filter", "write"} and "filter" in {p for _, p in calls}
    assert all(0 <= f <= 1 for f, _ in calls)


def test_a_raising_progress_is_raised_and_cancels_the_job(tmp_path, images):
    calls = []

    def progress(fraction, phase):
        calls.append(fraction)
        raise KeyError("stop")

    with pytest.raises(KeyError, match="stop"):
        mipkit.make_texture(images["photo"], tmp_path / "a.tx", progress=progress)
    assert len(calls) == 1  # no calls after the first exception
    assert not os.path.exists(tmp_path / "a.tx")  # the job was cancelled
    with pytest.raises(TypeError, match="callable"):
        mipkit.make_texture(images["photo"], tmp_path / "b.tx", progress=3)


def test_batch_progress_names_each_input(tmp_path, images):
    inputs = [images["photo"], images["rgb8"], images["rgb16"]]
    calls = []
    mipkit.make_textures(inputs, tmp_path / "out", progress=lambda i, f, p: calls.append((i, f, p)))
    assert {i for i, _, _ in calls} == {0, 1, 2}
    for i in range(3):
        assert [c for c in calls if c[0] == i][-1][1:] == (1.0, "write")
