# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""bench/block/bc6h_vs_ispc.py WORK IMAGE...: mipkit's BC6H encoder against
ispc-texcomp's profiles on the same HDR images (each photo in linear light
under an exposure ramp of 2^-4 to 2^8), one thread each: the RMS error in
half steps (the difference of the values' half-float bits, near a relative
error), the linear RMSE, both of the blocks decoded by imagecodecs, and
seconds per megapixel (median of RUNS). A table per image and one over all.
Run by bench/bc_vs_peers.sh, after bc_vs_peers.py."""

import sys
import time

import imagecodecs
import ispc_texcomp
import numpy as np

from peers import centre_crop, image_name, median_time, mipkit

WORK = sys.argv[1]


def load(path):
    s = centre_crop(path).astype(np.float64) / 255
    linear = np.where(s <= 0.04045, s / 12.92, ((s + 0.055) / 1.055) ** 2.4)
    ramp = np.exp2(-4 + 12 * np.arange(s.shape[1]) / s.shape[1])[None, :, None]
    return (linear * ramp).astype(np.float16)


def ispc(profile, img):
    h, w = img.shape[:2]
    rgba = np.concatenate([img, np.ones((h, w, 1), np.float16)], axis=-1)
    surface = ispc_texcomp.RGBASurface(rgba.tobytes(), w, h, w * 8)
    settings = ispc_texcomp.BC6HEncSettings.from_profile(profile)

    def run():
        t = time.perf_counter()
        out = ispc_texcomp.compress_blocks_bc6h(surface, settings)
        return time.perf_counter() - t, out
    return run


def measure(img):
    h, w = img.shape[:2]
    rows = [(f"mipkit effort {e}", mipkit(WORK, "bc6h", e, img)) for e in (0, 25, 50, 100)]
    rows += [(f"ispc {p}", ispc(p, img)) for p in ("veryfast", "fast", "basic", "slow", "veryslow")]
    bits = img.view(np.uint16).astype(np.float64)
    out = []
    for name, run in rows:
        seconds, blocks = median_time(run)
        decoded = imagecodecs.bcn_decode(blocks, 6, shape=(h, w, 3))
        steps = decoded.view(np.uint16).astype(np.float64) - bits
        linear = decoded.astype(np.float64) - img.astype(np.float64)
        out.append((name, float(np.sum(steps ** 2)), float(np.sum(linear ** 2)), seconds, w * h))
    return out


def table(title, rows):
    print(f"\n{title}")
    print(f"{'encoder':18} {'half steps RMS':>14} {'linear RMSE':>11} {'s/MP':>7}")
    for name, steps, linear, seconds, texels in rows:
        n = 3 * texels
        print(f"{name:18} {np.sqrt(steps / n):14.2f} {np.sqrt(linear / n):11.4f} {seconds / (texels / 1e6):7.3f}")


def main():
    total = None
    for path in sys.argv[2:]:
        rows = measure(load(path))
        table(image_name(path), rows)
        total = rows if total is None else [(a[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4])
                                            for a, b in zip(total, rows)]
    table(f"all {len(sys.argv) - 2}", total)


if __name__ == "__main__":
    main()
