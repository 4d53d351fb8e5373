# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple

from . import BlockFormat, BumpFormat, DataType, Filter, NanPolicy, PathLike, Size, Wrap

def make_textures(client: Any, inputs: Sequence[PathLike], output_dir: PathLike, *,
                  format: Literal["tx", "exr", "dds", "ktx2"] = "tx", progress: bool = True, filter: Filter = "box",
                  wrap: Wrap = "clamp", swrap: Optional[Wrap] = None, twrap: Optional[Wrap] = None,
                  tile: Tuple[int, int] = (64, 64), data_type: Optional[DataType] = None, compression: Optional[str] = None, block_format: Optional[BlockFormat] = None,
                  block_quality: Optional[str] = None, target_psnr: Optional[float] = None,
                  colorspace: Optional[str] = None, colorconfig: Optional[PathLike] = None, mipmap: bool = True,
                  nan: NanPolicy = "error", alpha_coverage: Optional[float] = None, normal_map: bool = False, bumpslopes: bool = False, bumpformat: BumpFormat = "auto",
                 uvslopes_scale: Optional[float] = None, envlatl: bool = False, lightprobe: bool = False, hicomp: bool = False, sharpen: Optional[float] = None, resize: bool = False,
                 nchannels: Optional[int] = None, chnames: Optional[str] = None, shadow: bool = False, attributes: Optional[Mapping[str, str]] = None,
                 mipimages: Optional[Sequence[PathLike]] = None,
                  constant_detect: bool = False, opaque_detect: bool = False, monochrome_detect: bool = False,
                  update: bool = False, keep_mtime: bool = False, threads: int = 0,
                  max_memory: Optional[Size] = None) -> list[dict[str, Any]]: ...
