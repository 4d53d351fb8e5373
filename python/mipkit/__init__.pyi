# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
import os
from typing import Any, Callable, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike[str]]
Filter = Literal["box", "triangle", "gaussian", "bspline", "mitchell", "catmull-rom", "lanczos2", "lanczos3",
                 "kaiser"]
Wrap = Literal["black", "clamp", "periodic", "mirror"]
DataType = Literal["uint8", "uint16", "half", "float"]
NanPolicy = Literal["error", "black", "fill"]
BumpFormat = Literal["height", "normal", "auto"]
BlockFormat = Literal["bc1", "bc3", "bc4", "bc5", "bc6h", "bc7", "astc4x4", "astc8x8"]
Size = Union[str, int]
ImageIn = Union[PathLike, npt.NDArray[np.uint8], npt.NDArray[np.uint16], npt.NDArray[np.float16],
                npt.NDArray[np.float32], npt.NDArray[np.float64]]
FloatIn = Union[npt.NDArray[np.float32], npt.NDArray[np.float64]]

class Error(Exception): ...
class UsageError(Error, ValueError): ...

def make_texture(input: ImageIn, output: PathLike, *, filter: Filter = "box", wrap: Wrap = "clamp",
                 swrap: Optional[Wrap] = None, twrap: Optional[Wrap] = None, tile: Tuple[int, int] = (64, 64),
                 data_type: Optional[DataType] = None, compression: Optional[str] = None, block_format: Optional[BlockFormat] = None,
                  block_quality: Optional[str] = None, target_psnr: Optional[float] = None, colorspace: Optional[str] = None,
                 colorconfig: Optional[PathLike] = None, mipmap: bool = True, nan: NanPolicy = "error",
                 alpha_coverage: Optional[float] = None, normal_map: bool = False, bumpslopes: bool = False, bumpformat: BumpFormat = "auto",
                 uvslopes_scale: Optional[float] = None, envlatl: bool = False, lightprobe: bool = False, hicomp: bool = False, sharpen: Optional[float] = None, resize: bool = False,
                 nchannels: Optional[int] = None, chnames: Optional[str] = None, shadow: bool = False, attributes: Optional[Mapping[str, str]] = None,
                 mipimages: Optional[Sequence[PathLike]] = None, constant_detect: bool = False,
                 opaque_detect: bool = False, monochrome_detect: bool = False, update: bool = False, keep_mtime: bool = False,
                 depfile: Optional[PathLike] = None, threads: int = 0, max_memory: Optional[Size] = None,
                 progress: Optional[Callable[[float, str], object]] = None, alpha: Optional[bool] = None,
                 premultiplied: Optional[bool] = None) -> dict[str, Any]: ...
def make_textures(inputs: Sequence[PathLike], output_dir: PathLike, *, format: Literal["tx", "exr", "dds", "ktx2"] = "tx", udim: bool = False,
                  filter: Filter = "box", wrap: Wrap = "clamp", swrap: Optional[Wrap] = None,
                  twrap: Optional[Wrap] = None, tile: Tuple[int, int] = (64, 64),
                  data_type: Optional[DataType] = None, compression: Optional[str] = None, block_format: Optional[BlockFormat] = None,
                  block_quality: Optional[str] = None, target_psnr: Optional[float] = None,
                  colorspace: Optional[str] = None, colorconfig: Optional[PathLike] = None, mipmap: bool = True,
                  nan: NanPolicy = "error", alpha_coverage: Optional[float] = None, normal_map: bool = False, bumpslopes: bool = False, bumpformat: BumpFormat = "auto",
                 uvslopes_scale: Optional[float] = None, envlatl: bool = False, lightprobe: bool = False, hicomp: bool = False, sharpen: Optional[float] = None, resize: bool = False,
                 nchannels: Optional[int] = None, chnames: Optional[str] = None, shadow: bool = False, attributes: Optional[Mapping[str, str]] = None,
                 mipimages: Optional[Sequence[PathLike]] = None,
                  constant_detect: bool = False, opaque_detect: bool = False, monochrome_detect: bool = False,
                  update: bool = False, keep_mtime: bool = False, depfile: Optional[PathLike] = None, threads: int = 0,
                  max_memory: Optional[Size] = None,
                  progress: Optional[Callable[[int, float, str], object]] = None) -> list[dict[str, Any]]: ...
def resample(image: ImageIn, *, size: Optional[Tuple[Optional[int], Optional[int]]] = None,
             scale: Union[None, float, Tuple[float, float]] = None,
             filter: Union[Filter, Literal["point"]] = "lanczos3", supersample: Optional[int] = None,
             wrap: Wrap = "clamp", colorspace: Optional[str] = None,
             colorconfig: Optional[PathLike] = None, threads: int = 0,
             max_memory: Optional[Size] = None) -> npt.NDArray[np.float32]: ...
def pyramid(image: ImageIn, *, filter: Filter = "box", wrap: Wrap = "clamp", swrap: Optional[Wrap] = None,
            twrap: Optional[Wrap] = None, colorspace: Optional[str] = None, colorconfig: Optional[PathLike] = None,
            threads: int = 0, max_memory: Optional[Size] = None) -> list[npt.NDArray[np.float32]]: ...
def encode(image: FloatIn, *, colorspace: str = "srgb", data_type: DataType = "uint8",
           colorconfig: Optional[PathLike] = None, threads: int = 0) -> npt.NDArray[Any]: ...
def write_image(image: FloatIn, path: PathLike, *, colorspace: str = "srgb", data_type: Optional[DataType] = None,
                colorconfig: Optional[PathLike] = None, threads: int = 0) -> None: ...
def read_blocks(path: PathLike) -> dict[str, Any]: ...
def memory(width: int, height: int, *, channels: int = 4, data_type: DataType = "uint8",
           tile: Optional[Tuple[int, int]] = None, block: Optional[str] = None, ripmap: bool = False,
           levels: Optional[int] = None) -> dict[str, Any]: ...
