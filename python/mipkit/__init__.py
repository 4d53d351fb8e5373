# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""mipkit: tiled MIP-mapped textures, exact resampling in linear light, and
texture memory accounting, from Python.

The functions here are libmip's jobs, the same ones the command-line tools run:
``make_texture`` writes the bytes ``mkmip`` writes, ``resample`` gives the values
``resample -d float`` computes, ``memory`` the dict ``mipmem --json`` prints.
Errors raise :class:`Error` (``str(e)`` is the tool's line, ``FILE: what went
wrong``) or :class:`UsageError` (a bad option). The GIL is released while libmip
works, so threads convert in parallel. For batches over a Dask cluster, see
:mod:`mipkit.distributed`.
"""

import json as _json
import os as _os
import tempfile as _tempfile

from . import _core
from ._core import Error, UsageError, __version__

__all__ = ["Error", "UsageError", "make_texture", "make_textures", "resample", "pyramid", "memory", "encode",
           "write_image", "__version__"]

_TABLES = _core.tables()


def _path(p, what):
    try:
        return _os.fspath(p)
    except TypeError:
        raise UsageError(f"{what}: expected a path, not {type(p).__name__}") from None


def _tile(tile):
    if tile is None:
        return None
    try:
        width, height = tile
    except (TypeError, ValueError):
        raise UsageError(f"tile: expected (width, height), not {type(tile).__name__}") from None
    return (width, height)


def _texture_options(filter, wrap, swrap, twrap, tile, data_type, compression, colorspace, colorconfig,
                     mipmap, nan, alpha_coverage, normal_map, constant_detect, opaque_detect,
                     monochrome_detect, update, threads, max_memory):
    return dict(filter=filter, wrap=wrap, swrap=swrap, twrap=twrap, tile=_tile(tile), data_type=data_type,
                compression=compression, colorspace=colorspace, colorconfig=colorconfig, mipmap=mipmap,
                nan=nan, alpha_coverage=alpha_coverage, normal_map=normal_map,
                constant_detect=constant_detect, opaque_detect=opaque_detect,
                monochrome_detect=monochrome_detect, update=update, threads=threads, max_memory=max_memory)


def _is_array(image):
    return hasattr(image, "__array_interface__") or hasattr(image, "__dlpack__")


def _float32(image):
    """float64 arrays as float32 (libmip's float); others as they are."""
    dtype = getattr(image, "dtype", None)
    if dtype is not None and str(dtype) == "float64":
        return image.astype("float32")
    return image


def make_texture(input, output, *, filter="box", wrap="clamp", swrap=None, twrap=None, tile=(64, 64),
                 data_type=None, compression="zip", colorspace=None, colorconfig=None, mipmap=True,
                 nan="error", alpha_coverage=None, normal_map=False, constant_detect=False,
                 opaque_detect=False, monochrome_detect=False, update=False, depfile=None, threads=0,
                 max_memory=None, progress=None, alpha=None, premultiplied=None):
    options = _texture_options(filter, wrap, swrap, twrap, tile, data_type, compression, colorspace,
                               colorconfig, mipmap, nan, alpha_coverage, normal_map, constant_detect,
                               opaque_detect, monochrome_detect, update, threads, max_memory)
    output = _path(output, "output")
    depfile = "" if depfile is None else _path(depfile, "depfile")
    if not _is_array(input):
        if alpha is not None or premultiplied is not None:
            raise UsageError("alpha and premultiplied describe an array input, not a file")
        return _json.loads(_core.make_texture(_path(input, "input"), output, depfile, options, progress))
    if depfile:
        raise UsageError("depfile: an array input has no file to depend on")
    # The array's own values in a TIFF (bit for bit), made into a texture as a file is.
    array = _float32(input)
    integer = str(array.dtype) in ("uint8", "uint16")
    options["colorspace"] = colorspace or ("srgb" if integer else "linear")
    fd, temp = _tempfile.mkstemp(suffix=".tif", prefix="mipkit-array-")
    _os.close(fd)
    try:
        _core.write_array(array, temp, alpha, premultiplied)
        entry = _json.loads(_core.make_texture(temp, output, "", options, progress))
    finally:
        _os.unlink(temp)
    entry["input"] = "<array>"
    return entry


def make_textures(inputs, output_dir, *, format="tx", filter="box", wrap="clamp", swrap=None, twrap=None,
                  tile=(64, 64), data_type=None, compression="zip", colorspace=None, colorconfig=None,
                  mipmap=True, nan="error", alpha_coverage=None, normal_map=False, constant_detect=False,
                  opaque_detect=False, monochrome_detect=False, update=False, depfile=None, threads=0,
                  max_memory=None, progress=None):
    options = _texture_options(filter, wrap, swrap, twrap, tile, data_type, compression, colorspace,
                               colorconfig, mipmap, nan, alpha_coverage, normal_map, constant_detect,
                               opaque_detect, monochrome_detect, update, threads, max_memory)
    inputs = [_path(p, "input") for p in inputs]
    text = _core.make_textures(inputs, _path(output_dir, "output_dir"), format or "",
                               "" if depfile is None else _path(depfile, "depfile"), options, progress)
    return _json.loads(text)


def _size(size, scale):
    if size is not None and scale is not None:
        raise UsageError("give size or scale, not both")
    if size is not None:
        if isinstance(size, int):
            raise UsageError("size: (width, height), either of them None to keep the aspect")
        width, height = size
        return (width or 0, height or 0, 0.0, 0.0)
    if scale is not None:
        sx, sy = (scale, scale) if isinstance(scale, (int, float)) else scale
        return (0, 0, float(sx), float(sy))
    raise UsageError("no output size (size or scale)")


def _image(image):
    if isinstance(image, (str, bytes, _os.PathLike)):
        return _os.fsdecode(image)
    return _float32(image)


def resample(image, *, size=None, scale=None, filter="lanczos3", wrap="clamp", supersample=None,
             colorspace=None, colorconfig=None, threads=0, max_memory=None):
    width, height, sx, sy = _size(size, scale)
    return _core.resample(_image(image), width, height, sx, sy, filter, wrap, supersample or 0,
                          colorspace or "", colorconfig or "", threads, max_memory or 0)


def pyramid(image, *, filter="box", wrap="clamp", swrap=None, twrap=None, colorspace=None, colorconfig=None,
            threads=0, max_memory=None):
    return _core.pyramid(_image(image), filter, swrap or wrap, twrap or wrap, colorspace or "",
                         colorconfig or "", threads, max_memory or 0)


def encode(image, *, colorspace="srgb", data_type="uint8", colorconfig=None, threads=0):
    return _core.encode(_float32(image), colorspace, data_type, colorconfig or "", threads)


def write_image(image, path, *, colorspace="srgb", data_type=None, colorconfig=None, threads=0):
    _core.write_image(_float32(image), _path(path, "path"), colorspace, data_type or "", colorconfig or "",
                      threads)


def memory(width, height, *, channels=4, data_type="uint8", tile=None, block=None, ripmap=False, levels=None):
    return _json.loads(_core.memory(width, height, channels, data_type, None if tile is None else tuple(tile),
                                    block or "none", ripmap, levels or 0))


make_texture.__doc__ = f"""Make a tiled, MIP-mapped texture: what ``mkmip INPUT -o OUTPUT`` does.

Returns the dict ``mkmip --json`` gives the file in its "files" list (levels,
channels, data_type, colorspace, filter, hash, options, skipped, seconds,
clamped, nonfinite, replaced, detected, peak_memory_bytes). The file is byte for
byte the one mkmip writes with the same options. Raises mipkit.Error for a bad
input or an output that cannot be written (nothing is left behind), and
mipkit.UsageError for a bad option.

input: the image, any format OpenImageIO reads; or a NumPy array (height, width)
    or (height, width, channels) of uint8, uint16, float16, float32 or float64,
    made into the texture a file of the same values would give (its entry's
    "input" is "<array>"). colorspace says how its values are encoded (default
    srgb for integers, linear for floats); alpha (default: the 2nd of 2 or 4th
    of 4 channels) and premultiplied (default: straight in integer arrays,
    premultiplied in float ones) describe its alpha.
output: .tx, .tif or .tiff (tiled TIFF) or .exr (tiled OpenEXR).
filter: the downsampling filter (default box):{_TABLES["filters"]}
wrap, swrap, twrap: wrap mode of both axes / of s / of t, used when filtering and
    recorded in the file: {_TABLES["wraps"]} (default clamp).
tile: (width, height) of the tiles (default (64, 64)).
data_type: {_TABLES["data_types"]} (default: the input's; half for .exr from 8/16-bit input).
compression: the tiles' compression (default zip):{_TABLES["compressions"]}
colorspace: the input's: srgb, linear, raw, or a name in the OCIO config (default:
    the file's tag; else srgb for 8/16-bit, linear for half/float).
colorconfig: an OpenColorIO config file (default: $OCIO, else mipkit's own).
mipmap: False writes level 0 only (mkmip --nomipmap).
nan: NaN and Inf in the input (default error):{_TABLES["nans"]}
alpha_coverage: a threshold T: each level's alpha is scaled so the share of texels
    with alpha >= T matches level 0's.
normal_map: RGB are unit vectors, filtered as vectors and renormalised per level.
constant_detect, opaque_detect, monochrome_detect: as mkmip's --*-detect flags.
update: skip the job when the output records the same hash (mkmip -u).
depfile: write a make-syntax dependency file for the output.
threads: worker threads, 0 for all cores. The bytes do not depend on it.
max_memory: refuse an input larger than this at float: "8G", "512M" or bytes
    (default: $MIPKIT_MAX_MEMORY, else a quarter of physical memory).
progress: called as progress(fraction, phase) while the job runs (phase "read",
    "filter" or "write"; 1.0 last), from libmip's threads with the GIL taken,
    one call at a time. An exception it raises cancels the job, which leaves no
    output, and is raised. Ctrl-C (KeyboardInterrupt) cancels it the same way,
    with or without a progress callable.
"""

encode.__doc__ = """Linear float values as a colour space encodes them: what a file would store.

image: float32 or float64 (height, width[, channels]) in linear light, colour
    premultiplied by alpha (the 2nd of 2 or 4th of 4 channels), as resample
    and pyramid return it. colorspace: srgb (default), linear, raw or an OCIO
    name. data_type: uint8 (default), uint16, half or float.
Returns an array of that type: integers rounded to the nearest code with
straight alpha (as PNG stores it), floats premultiplied.
"""

write_image.__doc__ = """Write linear float values to an image file (PNG, TIFF, OpenEXR, JPEG...).

image: as for encode. data_type: default uint8 where the format stores it,
else half. The file is written under a temporary name and renamed into place.
"""

make_textures.__doc__ = f"""Make one texture per input in output_dir: ``mkmip A B C -o DIR/``.

The outputs are DIR/NAME.tx (format="exr": DIR/NAME.exr); DIR is created if it
is missing. Every option is checked before any work (mipkit.UsageError); then up
to ``threads`` jobs run at once (0: all cores). Returns one dict per input, in
order: make_texture's dict, or {{"input", "output", "error"}} for an input that
failed, which fails only its own entry. progress, if given, is called as
progress(index, fraction, phase) for input `index`. The other keywords are
make_texture's:
filters:{_TABLES["filters"]}
wraps: {_TABLES["wraps"]}
"""

resample.__doc__ = f"""Resize an image with an exact filter in linear light: ``resample``.

image: a path, or a NumPy array (height, width) or (height, width, channels) of
    uint8, uint16, float16 or float32, read in place: float32 values in linear
    light are resampled where they are, others decoded once to float (a strided
    array is first made contiguous). Integers are sRGB and
    float values linear unless colorspace says otherwise; the 4th of 4 channels
    (2nd of 2) is alpha, straight in integer arrays and premultiplied in float
    ones, as PNG and OpenEXR store them.
size: (width, height), either one None to keep the aspect; or
scale: a factor, or (x, y) factors (output = round(input x factor)).
filter: {_TABLES["filter_names"]}, or point:{_TABLES["filters"]}
wrap: the edges: {_TABLES["wraps"]} (default clamp).
supersample: instead of a filter, the mean of N x N bilinear samples per pixel.
colorspace, colorconfig, threads, max_memory: as for make_texture.

Returns a float32 array (height, width, channels) of linear-light values, colour
premultiplied by alpha where there is alpha (raw data is neither): the values
``resample -d float`` computes before encoding them into the file's colour
space, so equal to its output for a linear input.
"""

pyramid.__doc__ = f"""The MIP levels of an image, as mkmip filters them, level 0 first.

Each level is max(1, floor(n/2)) of the one before on each axis, down to 1x1,
filtered from the previous level's float values. image and colorspace are as
for resample. Returns float32 arrays (height, width, channels) in linear light,
premultiplied, before any clamping or quantisation to the file's type.
filter (default box):{_TABLES["filters"]}
wrap, swrap, twrap: {_TABLES["wraps"]} (default clamp).
"""

memory.__doc__ = """The exact memory of a width x height texture: ``mipmem --size WxH --json``.

channels, data_type: per texel (default 4 uint8). tile: (width, height), or None
untiled. block: a block compression (bc1 ... bc7) or None. ripmap: every pair of
per-axis levels. levels: at most this many levels (per axis for a ripmap).
Returns mipmem's dict: levels (texels, bytes, tiles, padded bytes each),
level0_bytes, total_bytes, total_padded_bytes, overhead.
"""
