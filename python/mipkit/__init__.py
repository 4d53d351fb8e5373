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

import difflib as _difflib
import functools as _functools
import inspect as _inspect
import json as _json
import os as _os
import tempfile as _tempfile
import textwrap as _textwrap

from . import _core
from ._core import Error, UsageError, __version__

__all__ = ["Error", "UsageError", "make_texture", "make_textures", "resample", "pyramid", "memory", "encode",
           "write_image", "read_blocks", "__version__"]

_TABLES = _core.tables()


def _path(p, what):
    try:
        return _os.fspath(p)
    except TypeError:
        raise UsageError(f"{what}: expected a path, not {type(p).__name__}") from None


# mkmip's and resample's options, one row each (libmip's
# mip/jobs/texture_options.h and resize_options.h): the keywords, their
# defaults and their docstring lines are built from them.
_OPTIONS = _core.texture_option_table()
_RESIZE_OPTIONS = _core.resize_option_table()
# The rows of mkmip's that shape the levels pyramid() returns.
_PYRAMID_OPTIONS = [o for o in _OPTIONS if o["name"] in
                    ("filter", "wrap", "swrap", "twrap", "colorspace", "colorconfig", "threads", "max_memory")]


def _signature(rows, positional, before=(), after=()):
    P = _inspect.Parameter
    return _inspect.Signature([P(n, P.POSITIONAL_OR_KEYWORD) for n in positional] +
                              [P(n, P.KEYWORD_ONLY, default=d) for n, d in before] +
                              [P(o["name"], P.KEYWORD_ONLY, default=o["default"]) for o in rows] +
                              [P(n, P.KEYWORD_ONLY, default=d) for n, d in after])


def _takes_options(rows, positional, before=(), after=()):
    """Gives fn the signature positional, *, before, the rows' options, after;
    fn is called with the options given (a dict, for libmip) as `options` and
    every other argument by name, defaults applied."""
    signature = _signature(rows, positional, before, after)
    names = frozenset(o["name"] for o in rows)

    def wrap(fn):
        @_functools.wraps(fn)
        def call(*args, **kwargs):
            try:
                bound = signature.bind(*args, **kwargs)
            except TypeError as e:
                near = [_difflib.get_close_matches(k, list(signature.parameters), 1) for k in kwargs
                        if k not in signature.parameters]
                hint = f" (did you mean '{near[0][0]}'?)" if near and near[0] else ""
                raise TypeError(f"{fn.__name__}() {e}{hint}") from None
            options = {k: v for k, v in bound.arguments.items() if k in names}
            bound.apply_defaults()
            rest = {k: v for k, v in bound.arguments.items() if k not in names}
            return fn(options=options, **rest)

        call.__signature__ = signature
        return call

    return wrap


def _takes_texture_options(positional, before=(), after=()):
    return _takes_options(_OPTIONS, positional, before, after)


def _option_docs(rows=_OPTIONS):
    """The docstring's lines for the rows' options, from the same text as --help."""
    lines = []
    for o in rows:
        first, *rest = o["help"].split("\n")
        if o["negates"]:
            first = f"False: {first[0].lower()}{first[1:]} (mkmip {o['flag']})"
        text = _textwrap.fill(f"{o['name']}: {first}", 80, subsequent_indent="    ")
        lines.append("\n".join([text] + ["  " + r for r in rest]))
    return "\n".join(lines)


def _is_array(image):
    return hasattr(image, "__array_interface__") or hasattr(image, "__dlpack__")


def _float32(image):
    """float64 arrays as float32 (libmip's float); others as they are."""
    dtype = getattr(image, "dtype", None)
    if dtype is not None and str(dtype) == "float64":
        return image.astype("float32")
    return image


@_takes_texture_options(["input", "output"],
                        after=[("depfile", None), ("progress", None), ("alpha", None), ("premultiplied", None)])
def make_texture(input, output, *, options, depfile, progress, alpha, premultiplied):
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
    options["colorspace"] = options.get("colorspace") or ("srgb" if integer else "linear")
    fd, temp = _tempfile.mkstemp(suffix=".tif", prefix="mipkit-array-")
    _os.close(fd)
    try:
        _core.write_array(array, temp, alpha, premultiplied)
        entry = _json.loads(_core.make_texture(temp, output, "", options, progress))
    finally:
        _os.unlink(temp)
    entry["input"] = "<array>"
    return entry


@_takes_texture_options(["inputs", "output_dir"], before=[("format", "tx"), ("udim", False)],
                        after=[("depfile", None), ("progress", None)])
def make_textures(inputs, output_dir, *, options, format, udim, depfile, progress):
    inputs = [_path(p, "input") for p in inputs]
    text = _core.make_textures(inputs, _path(output_dir, "output_dir"), format or "", bool(udim),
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


@_takes_options(_RESIZE_OPTIONS, ["image"], before=[("size", None), ("scale", None)])
def resample(image, *, options, size, scale):
    width, height, sx, sy = _size(size, scale)
    return _core.resample(_image(image), width, height, sx, sy, options)


@_takes_options(_PYRAMID_OPTIONS, ["image"])
def pyramid(image, *, options):
    return _core.pyramid(_image(image), options)


def encode(image, *, colorspace="srgb", data_type="uint8", colorconfig=None, threads=0):
    return _core.encode(_float32(image), colorspace, data_type, colorconfig or "", threads)


def write_image(image, path, *, colorspace="srgb", data_type=None, colorconfig=None, threads=0):
    _core.write_image(_float32(image), _path(path, "path"), colorspace, data_type or "", colorconfig or "",
                      threads)


def read_blocks(path):
    """A DDS or KTX2 file of GPU blocks read back (mkmip's, or another tool's).

    Returns a dict: container ("dds" or "ktx2"), format ("bc1", ...), srgb,
    premultiplied (the file says so), metadata (KTX2's key/value data), blocks
    (each level's bytes, level 0 first) and levels (each decoded by mipkit's
    decoder: uint8 arrays of height x width x 4 for bc1 and bc3, 2 for bc5, 1
    for bc4, codes as stored). Raises mipkit.Error for a file it cannot read.
    """
    return _core.read_blocks(_path(path, "path"))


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
output: .tx, .tif or .tiff (tiled TIFF), .exr (tiled OpenEXR), or .dds or .ktx2
    (GPU blocks: the dict then has block_format and block_levels, each level's
    size, rmse_linear, psnr and encode_seconds).
{_option_docs()}
depfile: write a make-syntax dependency file for the output.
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

The outputs are DIR/NAME.tx (format="exr", "dds", "ktx2": DIR/NAME.exr, ...); DIR is created if it
is missing. Every option is checked before any work (mipkit.UsageError); then up
to ``threads`` jobs run at once (0: all cores). Returns one dict per input, in
order: make_texture's dict, or {{"input", "output", "error"}} for an input that
failed, which fails only its own entry. With udim=True, or an input with
<UDIM> in its name (tex.<UDIM>.png: every tex.1001.png ... beside it), the
inputs are the tiles of one UDIM set, filtered as one surface: each tile's levels
read its neighbours' texels across the shared edges (``mkmip --udim``; a set
that cannot be read fails every entry). progress, if given, is called as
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
{_option_docs(_RESIZE_OPTIONS)}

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
{_option_docs(_PYRAMID_OPTIONS)}
"""

memory.__doc__ = """The exact memory of a width x height texture: ``mipmem --size WxH --json``.

channels, data_type: per texel (default 4 uint8). tile: (width, height), or None
untiled. block: a block compression (bc1 ... bc7) or None. ripmap: every pair of
per-axis levels. levels: at most this many levels (per axis for a ripmap).
Returns mipmem's dict: levels (texels, bytes, tiles, padded bytes each),
level0_bytes, total_bytes, total_padded_bytes, overhead.
"""
