# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""mkmip's DDS and KTX2 files checked by readers mipkit did not write:
texture2ddecoder and imagecodecs decode every level's blocks as mipkit's
decoder does, imagecodecs reads the legacy DDS files whole, and every KTX2
file passes the KTX 2.0 specification's rules as this file states them. A
1-pixel black/white checkerboard's level 1 decodes to sRGB 188 in every
format, and the files are the same bytes for 1, 2 and 3 threads."""

import json
import os
import struct

import imagecodecs
import numpy as np
import pytest
import texture2ddecoder
import tifffile

import mipkit

from conftest import REPO, run_tool, tool_json

PHOTO = os.path.join(REPO, "data", "photo_512.png")
CUTOUT = os.path.join(REPO, "data", "cutout_301x203.png")

# (format, input, extra options): each format from an input it takes.
CASES = [
    ("bc1", PHOTO, {}),
    ("bc3", CUTOUT, {}),
    ("bc4", PHOTO, {"nchannels": 1}),
    ("bc5", PHOTO, {"nchannels": 2}),
    ("bc7", PHOTO, {"block_quality": "fast"}),
    ("bc7", CUTOUT, {"block_quality": "fast"}),
]
CHANNELS = {"bc1": 4, "bc3": 4, "bc4": 1, "bc5": 2, "bc7": 4}


def make(tmp_path, fmt, src, extra, container, **more):
    out = tmp_path / f"{fmt}_{len(more)}.{container}"
    entry = mipkit.make_texture(src, out, block_format=fmt, **extra, **more)
    return out, entry


def t2d_decode(fmt, data, w, h):
    """texture2ddecoder's decode, BGRA, back to the format's channels."""
    bgra = np.frombuffer(getattr(texture2ddecoder, "decode_" + fmt)(data, w, h), np.uint8).reshape(h, w, 4)
    rgba = bgra[..., [2, 1, 0, 3]]
    return rgba[..., :CHANNELS[fmt]]


def ic_decode(fmt, data, w, h):
    """imagecodecs' decode (whole blocks only: cropped to the level)."""
    n = CHANNELS[fmt]
    bh, bw = (h + 3) // 4 * 4, (w + 3) // 4 * 4
    out = imagecodecs.bcn_decode(data, int(fmt[2]), shape=(bh, bw, n) if n > 1 else (bh, bw))
    return out.reshape(bh, bw, n)[:h, :w]


def within(a, b, codes):
    return int(np.abs(a.astype(int) - b.astype(int)).max()) <= codes


@pytest.mark.parametrize("container", ["dds", "ktx2"])
@pytest.mark.parametrize("fmt,src,extra", CASES)
def test_independent_decoders_agree_with_mipkits_levels(tmp_path, container, fmt, src, extra):
    out, entry = make(tmp_path, fmt, src, extra, container)
    t = mipkit.read_blocks(out)
    assert t["container"] == container and t["format"] == fmt
    assert [list(l.shape[:2])[::-1] for l in t["levels"]] == entry["levels"]
    # BC7's decoding is integer arithmetic the format fixes: bit-exact. The
    # others' interpolated entries round the decoder's own way: mipkit as
    # OpenImageIO does ((w0 a + w1 b + 1) / 7 for BC4), imagecodecs and
    # texture2ddecoder by truncating ((w0 a + w1 b) / 7), so BC4 and BC5 agree
    # with both within a code, and the two exactly with each other; BC1's
    # colours within a code of either.
    for level, blocks in zip(t["levels"], t["blocks"]):
        h, w = level.shape[:2]
        ic, t2d = ic_decode(fmt, blocks, w, h), t2d_decode(fmt, blocks, w, h)
        codes = 0 if fmt == "bc7" else 1
        assert within(ic, level, codes) and within(t2d, level, codes), (fmt, w, h)
        if fmt in ("bc4", "bc5"):
            assert np.array_equal(ic, t2d), (fmt, w, h)


def rgba_image(tmp_path):
    """A 256x128 RGBA image: smooth colour, alpha a soft disc."""
    y, x = np.mgrid[0:128, 0:256] / 128.0
    rgb = np.stack([0.5 + 0.5 * np.sin(7 * x), 0.5 + 0.5 * np.cos(5 * y + x), x * y / 2], axis=-1)
    alpha = np.clip(1.5 - 2 * np.hypot(x - 1, y - 0.5), 0, 1)[..., None]
    path = tmp_path / "rgba.tif"
    tifffile.imwrite(path, np.round(np.concatenate([rgb, alpha], axis=-1) * 255).astype(np.uint8),
                     photometric="rgb", extrasamples=[2])
    return path


@pytest.mark.parametrize("fmt,src,extra", [c for c in CASES if c[0] != "bc7"])
def test_imagecodecs_reads_the_legacy_dds_files_whole(tmp_path, fmt, src, extra):
    # Linear colour: the legacy FourCCs (sRGB formats need DX10, which
    # imagecodecs' DDS reader does not take for BC1/BC3). Sizes in whole
    # blocks: imagecodecs' DDS reader misplaces the rows of a 301-wide level.
    if src == CUTOUT:
        src = rgba_image(tmp_path)
    out, _ = make(tmp_path, fmt, src, extra, "dds", colorspace="linear")
    data = out.read_bytes()
    assert data[84:88] == {"bc1": b"DXT1", "bc3": b"DXT5", "bc4": b"ATI1", "bc5": b"ATI2"}[fmt]
    level0 = mipkit.read_blocks(out)["levels"][0]
    whole = imagecodecs.dds_decode(data)
    h, w = level0.shape[:2]
    got = whole.reshape(h, w, -1)[..., :CHANNELS[fmt]]
    assert within(got, level0, 1)


def test_srgb_colour_gets_the_dx10_header_and_srgb_formats(tmp_path):
    out, _ = make(tmp_path, "bc1", PHOTO, {}, "dds")
    data = out.read_bytes()
    assert data[84:88] == b"DX10"
    dxgi, dimension, _, array_size, alpha_mode = struct.unpack("<5I", data[128:148])
    assert (dxgi, dimension, array_size, alpha_mode) == (72, 3, 1, 3)  # BC1_UNORM_SRGB, 2D, opaque
    out, _ = make(tmp_path, "bc3", CUTOUT, {}, "dds")
    dxgi, _, _, _, alpha_mode = struct.unpack("<5I", out.read_bytes()[128:148])
    assert (dxgi, alpha_mode) == (78, 2)  # BC3_UNORM_SRGB, premultiplied
    out, _ = make(tmp_path, "bc7", PHOTO, {"block_quality": "fastest"}, "dds", colorspace="linear")
    data = out.read_bytes()
    assert data[84:88] == b"DX10" and struct.unpack("<I", data[128:132])[0] == 98  # BC7_UNORM: DX10 only
    out, _ = make(tmp_path, "bc3", CUTOUT, {}, "ktx2")
    assert struct.unpack("<I", out.read_bytes()[12:16])[0] == 138  # VK_FORMAT_BC3_SRGB_BLOCK


# --- KTX 2.0, section by section -------------------------------------------

KTX2_ID = b"\xabKTX 20\xbb\r\n\x1a\n"
VK = {131: ("bc1", 8, False), 132: ("bc1", 8, True), 137: ("bc3", 16, False), 138: ("bc3", 16, True),
      139: ("bc4", 8, False), 141: ("bc5", 16, False), 143: ("bc6h", 16, False), 145: ("bc7", 16, False),
      146: ("bc7", 16, True),
      157: ("astc4x4", 16, False), 158: ("astc4x4", 16, True), 171: ("astc8x8", 16, False),
      172: ("astc8x8", 16, True)}
DF_MODEL = {"bc1": 128, "bc3": 130, "bc4": 131, "bc5": 132, "bc6h": 133, "bc7": 134, "astc4x4": 162,
            "astc8x8": 162}
BLOCK_SIZE = {"astc8x8": 8}


def check_ktx2(data):
    """Every rule of the KTX 2.0 specification a 2D block-compressed file
    must keep; an AssertionError names the first broken."""
    assert data[:12] == KTX2_ID, "identifier"
    (vk, type_size, width, height, depth, layers, faces, levels, scheme) = struct.unpack("<9I", data[12:48])
    dfd_off, dfd_len, kvd_off, kvd_len = struct.unpack("<4I", data[48:64])
    sgd_off, sgd_len = struct.unpack("<2Q", data[64:80])
    assert vk in VK, f"vkFormat {vk}"
    fmt, block_bytes, srgb = VK[vk]
    assert type_size == 1, "typeSize is 1 for block-compressed formats"
    assert width > 0 and height > 0 and depth == 0, "a 2D texture: pixelDepth 0"
    assert layers == 0 and faces == 1, "not an array, not a cube map"
    assert 1 <= levels <= max(width, height).bit_length(), "levelCount"
    assert scheme in (0, 2), "supercompression none or zstd"
    assert sgd_off == 0 and sgd_len == 0, "zstd has no global data"
    index_end = 80 + 24 * levels
    assert dfd_off == index_end and dfd_off % 4 == 0, "the DFD follows the level index"
    # Data format descriptor: one basic block.
    total, = struct.unpack("<I", data[dfd_off:dfd_off + 4])
    assert total == dfd_len, "dfdTotalSize is dfdByteLength"
    words = struct.unpack(f"<{(dfd_len - 4) // 4}I", data[dfd_off + 4:dfd_off + dfd_len])
    assert words[0] == 0, "Khronos vendor, basic descriptor type"
    version, block_size = words[1] & 0xFFFF, words[1] >> 16
    assert version == 2 and block_size == dfd_len - 4, "version 1.3, descriptorBlockSize"
    model, primaries, transfer, flags = (words[2] >> s & 0xFF for s in (0, 8, 16, 24))
    assert model == DF_MODEL[fmt], "colour model of the vkFormat"
    assert transfer == (2 if srgb else 1), "sRGB transfer exactly for the _SRGB formats"
    assert primaries in (0, 1) and flags in (0, 1)
    side = BLOCK_SIZE.get(fmt, 4)
    assert words[3] == (side - 1) * 0x0101, "the texel block's width and height"
    assert words[4] == block_bytes and words[5] == 0, "bytesPlane0 is the block size"
    samples = [words[6 + 4 * i:10 + 4 * i] for i in range((block_size - 24) // 16)]
    assert len(samples) == (2 if fmt in ("bc3", "bc5") else 1), "samples"
    bits = block_bytes * 8 // len(samples)
    for i, (s0, position, lower, upper) in enumerate(samples):
        offset, length, channel = s0 & 0xFFFF, (s0 >> 16 & 0xFF) + 1, s0 >> 24
        assert offset == i * bits and length == bits, "each sample covers its half of the block"
        floats = fmt == "bc6h"  # BC6H_UFLOAT: a FLOAT sample from 0.0f to 1.0f
        assert position == 0 and lower == 0 and upper == (0x3F800000 if floats else 0xFFFFFFFF), "sample range"
        assert (channel & 0x80 != 0) == floats and channel & 0x40 == 0, "FLOAT exactly for float formats; unsigned"
        channel_id = channel & 0xF
        assert channel_id == {"bc3": [15, 0], "bc5": [0, 1]}.get(fmt, [0])[i], "channel ids"
        assert (channel & 0x10 != 0) == (srgb and channel_id == 15), "alpha is linear in sRGB formats"
    # Key/value data: right after the DFD, sorted, NUL-terminated, padded.
    assert kvd_off == dfd_off + dfd_len, "the key/value data follows the DFD"
    keys, at = [], kvd_off
    while at < kvd_off + kvd_len:
        n, = struct.unpack("<I", data[at:at + 4])
        entry = data[at + 4:at + 4 + n]
        key, _, value = entry.partition(b"\0")
        assert value.endswith(b"\0"), f"{key!r}'s value ends in NUL"
        keys.append(key)
        at += 4 + (n + 3) // 4 * 4
    assert at == kvd_off + kvd_len, "entries fill the key/value data exactly"
    assert keys == sorted(keys) and len(set(keys)) == len(keys), "keys sorted, once each"
    assert b"KTXwriter" in keys
    # Levels: smallest first in the file, aligned, no overlap, nothing after.
    align = 1 if scheme else block_bytes  # lcm(block bytes, 4)
    entries = [struct.unpack("<3Q", data[80 + 24 * i:104 + 24 * i]) for i in range(levels)]
    end = kvd_off + kvd_len
    w, h = width, height
    for i in reversed(range(levels)):
        offset, length, raw = entries[i]
        lw, lh = max(1, width >> i), max(1, height >> i)
        assert raw == ((lw + side - 1) // side) * ((lh + side - 1) // side) * block_bytes, f"level {i}'s size"
        assert scheme or length == raw, "byteLength is the level's size when not supercompressed"
        assert offset % align == 0 and offset >= end and offset - end < max(align, 1), f"level {i} aligned, packed"
        assert all(b == 0 for b in data[end:offset]), "padding is zeros"
        end = offset + length
    assert end == len(data), "the file ends with level 0"
    return fmt, scheme


@pytest.mark.parametrize("compression", [None, "zstd"])
@pytest.mark.parametrize("fmt,src,extra", CASES)
def test_every_ktx2_keeps_the_specifications_rules(tmp_path, fmt, src, extra, compression):
    for colorspace in (None, "linear"):
        more = {"colorspace": colorspace} if colorspace else {}
        if compression:
            more["compression"] = compression
        out, _ = make(tmp_path, fmt, src, extra, "ktx2", **more)
        assert check_ktx2(out.read_bytes()) == (fmt, 2 if compression else 0)
    nomip, _ = make(tmp_path, fmt, src, extra, "ktx2", mipmap=False)
    check_ktx2(nomip.read_bytes())


@pytest.mark.parametrize("fmt,container", [("bc3", "dds"), ("bc7", "ktx2"), ("astc8x8", "ktx2")])
def test_mipmem_accounts_for_every_block_in_the_file(tmp_path, fmt, container):
    out = tmp_path / f"m.{container}"
    mipkit.make_texture(CUTOUT, out, block_format=fmt, block_quality="fastest")
    entry, = tool_json("mipmem", out, "--json")
    blocks = mipkit.read_blocks(out)["blocks"]
    assert entry["data_type"] == fmt and len(entry["levels"]) == len(blocks)
    assert [l["padded_bytes"] for l in entry["levels"]] == [len(b) for b in blocks]
    assert entry["file_bytes"] == out.stat().st_size > entry["total_padded_bytes"]


def test_texstrip_samples_the_decoded_levels(tmp_path):
    # The same pyramid as a .tx and as BC7 blocks: texstrip reads both, and
    # the point lookups (level 0 only) differ by the blocks' error alone.
    rows = {}
    for name, more in (("t.tx", {}), ("t.ktx2", {"block_format": "bc7", "block_quality": "fast"}),
                       ("t.dds", {"block_format": "bc1"})):
        out = tmp_path / name
        mipkit.make_texture(PHOTO, out, wrap="periodic", **more)
        report = tmp_path / (name + ".json")
        run_tool("texstrip", out, "--methods", "point,trilinear", "--reference-spp", "16", "--json", report)
        rows[name] = {m["name"]: m["rmse"] for m in json.loads(report.read_text())["methods"]}
    for name in ("t.ktx2", "t.dds"):
        assert rows[name]["point"] == pytest.approx(rows["t.tx"]["point"], rel=0.02), name
        assert rows["t.tx"]["trilinear"] <= rows[name]["trilinear"] < 1.3 * rows["t.tx"]["trilinear"], name


def test_zstd_levels_hold_the_same_blocks(tmp_path):
    plain, _ = make(tmp_path, "bc1", PHOTO, {}, "ktx2")
    packed, _ = make(tmp_path, "bc1", PHOTO, {}, "ktx2", compression="zstd")
    a, b = mipkit.read_blocks(plain), mipkit.read_blocks(packed)
    assert a["blocks"] == b["blocks"]
    assert packed.stat().st_size < plain.stat().st_size


def test_dds_and_ktx2_hold_the_same_blocks(tmp_path):
    for fmt, src, extra in CASES:
        d, _ = make(tmp_path, fmt, src, extra, "dds")
        k, _ = make(tmp_path, fmt, src, extra, "ktx2")
        assert mipkit.read_blocks(d)["blocks"] == mipkit.read_blocks(k)["blocks"], fmt


# --- what the blocks hold ---------------------------------------------------

def checkerboard(channels):
    board = np.where(np.indices((64, 64)).sum(axis=0) % 2 == 0, 255, 0).astype(np.uint8)
    return np.repeat(board[..., None], channels, axis=2) if channels > 1 else board


def srgb_code(linear_code):
    v = linear_code / 255.0
    s = np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1 / 2.4) - 0.055)
    return s * 255.0


@pytest.mark.parametrize("container", ["dds", "ktx2"])
@pytest.mark.parametrize("fmt,channels", [("bc1", 3), ("bc3", 4), ("bc4", 1), ("bc5", 2), ("bc7", 3), ("bc7", 4)])
def test_checkerboard_level1_is_188_in_every_format(tmp_path, container, fmt, channels):
    image = checkerboard(channels)
    if channels == 4:
        image[..., 3] = 255
    src = tmp_path / "board.tif"
    tifffile.imwrite(src, image, photometric="minisblack" if channels < 3 else "rgb", planarconfig="contig",
                     extrasamples=[2] if channels == 4 else [0] if channels == 2 else None)
    out = tmp_path / f"board.{container}"
    mipkit.make_texture(src, out, block_format=fmt, colorspace="srgb")
    t = mipkit.read_blocks(out)
    level1 = t["levels"][1].astype(float)
    colour = level1[..., :min(3, level1.shape[2])]
    # sRGB formats store sRGB codes; bc4 and bc5 have no sRGB variant, so
    # mkmip stores linear values there, whose sRGB code is the same 188.
    codes = colour if t["srgb"] else srgb_code(colour)
    assert t["srgb"] == (fmt in ("bc1", "bc3", "bc7"))
    assert np.all(np.abs(codes - 188) <= 2), (fmt, codes.min(), codes.max())


def test_the_json_error_is_the_decoded_blocks_against_the_8_bit_levels(tmp_path):
    # The same job to a .tx stores the 8-bit levels the blocks encode.
    out, entry = make(tmp_path, "bc1", PHOTO, {}, "ktx2")
    tx = tmp_path / "same.tx"
    mipkit.make_texture(PHOTO, tx)
    decoded = mipkit.read_blocks(out)["levels"]
    with tifffile.TiffFile(tx) as f:
        stored = [page.asarray() for page in f.pages]
    assert len(stored) == len(decoded) == len(entry["block_levels"])
    for level, (s, d, j) in enumerate(zip(stored, decoded, entry["block_levels"])):
        diff = d[..., :3].astype(float) - s[..., :3].astype(float)
        mse = np.mean(diff ** 2)
        if mse == 0:
            assert j["psnr"] is None
            continue
        assert j["psnr"] == pytest.approx(10 * np.log10(255 ** 2 / mse), abs=1e-9), level
        lin = lambda c: np.where(c / 255 <= 0.04045, c / 255 / 12.92, ((c / 255 + 0.055) / 1.055) ** 2.4)
        rmse = np.sqrt(np.mean((lin(d[..., :3].astype(float)) - lin(s[..., :3].astype(float))) ** 2))
        assert j["rmse_linear"] == pytest.approx(rmse, rel=1e-4), level
        assert j["encode_seconds"] >= 0 and j["size"] == list(s.shape[1::-1])


@pytest.mark.parametrize("container", ["dds", "ktx2"])
def test_the_same_bytes_for_1_2_and_3_threads(tmp_path, container):
    outs = []
    for threads in (1, 2, 3):
        out = tmp_path / f"t{threads}.{container}"
        more = {"compression": "zstd"} if container == "ktx2" else {}
        mipkit.make_texture(CUTOUT, out, block_format="bc3", threads=threads, tile=(16, 16), **more)
        outs.append(out.read_bytes())
    assert outs[0] == outs[1] == outs[2]


def test_bc7_keeps_an_opaque_texture_opaque(tmp_path):
    # ispc-texcomp and bc7enc leave alpha 254 in opaque textures (mode 6's
    # p-bit); mipkit's BC7 decodes 255 everywhere, at every effort.
    for quality in ("fastest", "normal"):
        out = tmp_path / f"opaque_{quality}.ktx2"
        mipkit.make_texture(PHOTO, out, block_format="bc7", block_quality=quality)
        for level, blocks in zip(mipkit.read_blocks(out)["levels"], mipkit.read_blocks(out)["blocks"]):
            h, w = level.shape[:2]
            assert level[..., 3].min() == 255
            assert ic_decode("bc7", blocks, w, h)[..., 3].min() == 255


@pytest.mark.parametrize("fmt,size", [("astc4x4", 4), ("astc8x8", 8)])
@pytest.mark.parametrize("colorspace", ["linear", "srgb"])
def test_astc_levels_decode_alike_in_texture2ddecoder(tmp_path, fmt, size, colorspace):
    # libastcenc encodes and decodes mipkit's ASTC; texture2ddecoder (its own
    # decoder) reads the same levels. ASTC's sRGB profile interpolates the
    # top 8 bits, its linear one 16-bit values, so the two agree within a code.
    out = tmp_path / f"{fmt}.ktx2"
    entry = mipkit.make_texture(CUTOUT, out, block_format=fmt, block_quality="fast", colorspace=colorspace)
    data = out.read_bytes()
    fmt_read, _ = check_ktx2(data)
    assert fmt_read == fmt
    t = mipkit.read_blocks(out)
    assert t["srgb"] == (colorspace == "srgb") and len(t["levels"]) == len(entry["levels"])
    for level, blocks in zip(t["levels"], t["blocks"]):
        h, w = level.shape[:2]
        assert len(blocks) == ((w + size - 1) // size) * ((h + size - 1) // size) * 16
        bgra = np.frombuffer(texture2ddecoder.decode_astc(blocks, w, h, size, size), np.uint8).reshape(h, w, 4)
        assert within(bgra[..., [2, 1, 0, 3]], level, 1), (fmt, w, h)


def test_astc_is_ktx2_only(tmp_path):
    with pytest.raises(mipkit.UsageError, match="DDS has no standard ASTC format"):
        mipkit.make_texture(PHOTO, tmp_path / "a.dds", block_format="astc4x4")
    assert not (tmp_path / "a.dds").exists()


def test_target_psnr_is_met_wherever_the_format_can(tmp_path):
    # Each level reaches the target, unless a tile needed the highest effort
    # and still fell short; the recorded effort is the highest a tile took.
    for target in (40.0, 48.0):
        out = tmp_path / f"t{target}.ktx2"
        entry = mipkit.make_texture(PHOTO, out, block_format="bc1", target_psnr=target)
        assert f"target_psnr={target:g}" in entry["options"]
        for level in entry["block_levels"]:
            assert level["psnr"] is None or level["psnr"] >= target or level["effort"] == 100, level
        if target == 40.0:
            assert all(level["effort"] == 0 for level in entry["block_levels"][:3])  # bc1 at 0 is 45 dB here
    with pytest.raises(mipkit.UsageError, match="not with block_quality"):
        mipkit.make_texture(PHOTO, tmp_path / "x.ktx2", target_psnr=40, block_quality="fast")


@pytest.mark.parametrize("fmt", ["bc3", "bc7"])
def test_alpha_coverage_is_measured_after_the_blocks(tmp_path, fmt):
    # --alpha-coverage scales each level's alpha before encoding; --json
    # counts the texels passing the threshold in the 8-bit level and in its
    # decoded blocks, which the test counts again from the file.
    out = tmp_path / f"c.{'ktx2' if fmt == 'bc7' else 'dds'}"
    entry = mipkit.make_texture(CUTOUT, out, block_format=fmt, alpha_coverage=0.5)
    levels = mipkit.read_blocks(out)["levels"]
    for level, measured in zip(levels, entry["block_levels"]):
        after = float(np.mean(level[..., 3] >= 128))
        assert measured["coverage"]["after"] == pytest.approx(after, abs=1e-12)
        if level.size >= 64 * 4:
            assert abs(measured["coverage"]["before"] - 0.4988) < 0.01
            assert abs(after - measured["coverage"]["before"]) < 0.02, (level.shape, measured["coverage"])


def test_more_effort_is_never_worse_overall(tmp_path):
    errors = []
    for quality in ("fastest", "normal", "best"):
        out = tmp_path / f"q_{quality}.ktx2"
        entry = mipkit.make_texture(PHOTO, out, block_format="bc1", block_quality=quality)
        errors.append(entry["block_levels"][0]["psnr"])
    assert errors[0] < errors[1] <= errors[2]


# --- BC6H: HDR --------------------------------------------------------------

def hdr_exr(tmp_path, w=200, h=120):
    """Half RGB from 2^-4 to 2^8 across, with texture in every channel."""
    y, x = np.mgrid[0:h, 0:w]
    x, y = x[..., None], y[..., None]
    img = np.exp2(-4 + 12 * x / w) * (0.2 + 0.8 * ((x * 7 + y * 3 * np.arange(1, 4)) % 17) / 16)
    path = tmp_path / "hdr.exr"
    mipkit.write_image(img.astype(np.float32), path, colorspace="linear", data_type="half")
    return path


def dds_dx10(blocks, width, height, dxgi):
    """A one-level DDS with DX10's header around `blocks`."""
    header = struct.pack("<4s7I44x", b"DDS ", 124, 0x1 | 0x2 | 0x4 | 0x1000 | 0x80000, height, width, len(blocks),
                         0, 1)
    pixelformat = struct.pack("<2I4s5I", 32, 0x4, b"DX10", 0, 0, 0, 0, 0)
    caps = struct.pack("<5I", 0x1000, 0, 0, 0, 0)
    return header + pixelformat + caps + struct.pack("<5I", dxgi, 3, 0, 1, 0) + blocks


def test_bc6h_decodes_random_blocks_of_every_mode_as_imagecodecs_does(tmp_path):
    # Random bits under each of the fourteen modes' mode bits (and the four
    # reserved ones): mipkit's decoder and bcdec's agree bit for bit.
    rng = np.random.default_rng(6)
    modes = [0, 1, 2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11, 15, 19, 23, 27, 31]
    blocks = rng.integers(0, 256, size=(64 * 64 // 16, 16), dtype=np.uint8)
    for i in range(len(blocks)):
        m = modes[i % len(modes)]
        bits = 2 if m < 2 else 5
        blocks[i, 0] = (int(blocks[i, 0]) & ~((1 << bits) - 1) & 0xFF) | m
    path = tmp_path / "random.dds"
    path.write_bytes(dds_dx10(blocks.tobytes(), 64, 64, 95))
    t = mipkit.read_blocks(path)
    assert t["format"] == "bc6h" and t["levels"][0].dtype == np.float16
    theirs = imagecodecs.bcn_decode(blocks.tobytes(), 6, shape=(64, 64, 3))
    assert np.array_equal(theirs.view(np.uint16), t["levels"][0].view(np.uint16))


@pytest.mark.parametrize("container", ["dds", "ktx2"])
def test_hdr_goes_to_bc6h_and_independent_decoders_agree(tmp_path, container):
    src = hdr_exr(tmp_path)
    out = tmp_path / f"hdr.{container}"
    entry = mipkit.make_texture(src, out)
    assert entry["block_format"] == "bc6h" and entry["data_type"] == "half"
    t = mipkit.read_blocks(out)
    assert t["format"] == "bc6h" and not t["srgb"]
    if container == "dds":
        data = out.read_bytes()
        assert data[84:88] == b"DX10" and struct.unpack("<I", data[128:132])[0] == 95  # BC6H_UF16
    else:
        check_ktx2(out.read_bytes())
    for level, blocks in zip(t["levels"], t["blocks"]):
        h, w = level.shape[:2]
        bh, bw = (h + 3) // 4 * 4, (w + 3) // 4 * 4
        ic = imagecodecs.bcn_decode(blocks, 6, shape=(bh, bw, 3))[:h, :w]
        assert np.array_equal(ic.view(np.uint16), level.view(np.uint16)), (w, h)
    # (OpenImageIO's DX10 reader is the second decoder: test_block_containers.cpp.
    # texture2ddecoder's decode_bc6 gives 8-bit texels, some of them wrong
    # near 1.0, so it is not one.)


def test_the_bc6h_json_error_is_in_linear_light_against_the_half_levels(tmp_path):
    # The same job to a .tx stores the half levels the blocks encode.
    src = hdr_exr(tmp_path)
    out, tx = tmp_path / "hdr.ktx2", tmp_path / "same.tx"
    entry = mipkit.make_texture(src, out)
    mipkit.make_texture(src, tx)
    decoded = mipkit.read_blocks(out)["levels"]
    with tifffile.TiffFile(tx) as f:
        stored = [page.asarray() for page in f.pages]
    assert stored[0].dtype == np.float16 and len(stored) == len(decoded) == len(entry["block_levels"])
    for level, (s, d, j) in enumerate(zip(stored, decoded, entry["block_levels"])):
        mse = np.mean((d.astype(float) - s.astype(float)) ** 2)
        assert j["rmse_linear"] == pytest.approx(np.sqrt(mse), rel=1e-4), level
        if mse == 0:
            assert j["psnr"] is None, level  # JSON has no infinity
            continue
        assert j["psnr"] == pytest.approx(10 * np.log10(1 / mse), abs=1e-6), level


def test_bc6h_is_the_same_for_1_2_and_3_threads_and_mipmem_and_texstrip_read_it(tmp_path):
    src = hdr_exr(tmp_path, 300, 200)
    outs = []
    for threads in (1, 2, 3):
        out = tmp_path / f"t{threads}.ktx2"
        mipkit.make_texture(src, out, threads=threads, tile=(16, 16), compression="zstd", block_quality="fastest")
        outs.append(out.read_bytes())
    assert outs[0] == outs[1] == outs[2]
    entry, = tool_json("mipmem", tmp_path / "t1.ktx2", "--json")
    assert entry["data_type"] == "bc6h"
    assert [l["padded_bytes"] for l in entry["levels"]] == [len(b) for b in mipkit.read_blocks(tmp_path / "t1.ktx2")["blocks"]]
    # texstrip samples the decoded half levels: its errors are the .exr's
    # within 15% (BC6H's palettes smooth the 17-texel pattern, which point
    # lookups alias).
    rows = {}
    for name in ("t1.ktx2", "same.exr"):
        if name == "same.exr":
            mipkit.make_texture(src, tmp_path / name, wrap="periodic")
        else:
            mipkit.make_texture(src, tmp_path / "p.ktx2", wrap="periodic")
            name = "p.ktx2"
        report = tmp_path / (name + ".json")
        run_tool("texstrip", tmp_path / name, "--methods", "point,trilinear", "--reference-spp", "16", "--json", report)
        rows[name] = {m["name"]: m["rmse"] for m in json.loads(report.read_text())["methods"]}
    for method in ("point", "trilinear"):
        assert rows["p.ktx2"][method] == pytest.approx(rows["same.exr"][method], rel=0.15), method
