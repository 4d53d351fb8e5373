# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""bench/block/bc_vs_peers.py WORK IMAGE...: mipkit's BC7 and BC1 encoders
against ispc-texcomp's and bc7enc's on the same images, one thread each:
PSNR over RGB of the blocks decoded by imagecodecs (one decoder for all),
seconds per megapixel (median of RUNS), and for BC7 the fraction of an
opaque image's texels each leaves below alpha 255. Prints a table per image
and one over all of them (PSNR of the summed squared error; seconds summed),
and draws the BC7 Pareto chart to out/bc7_pareto.svg. Run by
bench/bc_vs_peers.sh."""

import ctypes
import os
import sys

import bc7enc
import imagecodecs
import ispc_texcomp
import numpy as np

from peers import centre_crop, image_name, median_time, mipkit as mipkit_run, wall

WORK = sys.argv[1]


def load(path):
    rgb = centre_crop(path)
    side = rgb.shape[0]
    return np.ascontiguousarray(np.concatenate([rgb, np.full((side, side, 1), 255, np.uint8)], axis=-1))


def mipkit(fmt, effort, img):
    return mipkit_run(WORK, fmt, effort, img)


def ispc(fmt, profile, img):
    h, w = img.shape[:2]
    surface = ispc_texcomp.RGBASurface(img.tobytes(), w, h)
    if fmt == "bc7":
        settings = ispc_texcomp.BC7EncSettings.from_profile(profile)
        return wall(lambda: ispc_texcomp.compress_blocks_bc7(surface, settings))
    return wall(lambda: ispc_texcomp.compress_blocks_bc1(surface))


def bc7enc_bc7(uber, img):
    h, w = img.shape[:2]
    p = bc7enc.bc7enc_compress_block_params_init()
    p.m_uber_level = uber
    p.m_perceptual = False  # RGB weighed alike, as PSNR does
    p.m_weights = (ctypes.c_uint * 4)(1, 1, 1, 1)
    src = img.tobytes()

    def f():
        out = ctypes.create_string_buffer(w * h)
        bc7enc.bc7.compress_image(src, w, h, out, ctypes.byref(p))
        return out.raw
    return wall(f)


def encoders(img):
    rows = [("bc7", f"mipkit effort {e}", mipkit("bc7", e, img)) for e in (0, 10, 15, 20, 25, 50, 75)]
    rows += [("bc7", f"ispc {p}", ispc("bc7", p, img)) for p in ("ultrafast", "veryfast", "fast", "basic")]
    rows += [("bc7", f"bc7enc uber {u}", bc7enc_bc7(u, img)) for u in (0, 1)]
    rows += [("bc1", f"mipkit effort {e}", mipkit("bc1", e, img)) for e in (0, 50, 100)]
    rows += [("bc1", "ispc", ispc("bc1", None, img))]
    return rows


def measure(img):
    h, w = img.shape[:2]
    out = []
    for fmt, name, run in encoders(img):
        seconds, blocks = median_time(run)
        decoded = imagecodecs.bcn_decode(blocks, int(fmt[2]), shape=(h, w, 4))
        d = decoded[..., :3].astype(np.float64) - img[..., :3]
        out.append((fmt, name, float(np.sum(d * d)), seconds, float(np.mean(decoded[..., 3] < 255)), w * h))
    return out


def psnr(sse, texels):
    return 10 * np.log10(255.0 ** 2 / (sse / (3 * texels))) if sse > 0 else float("inf")


def table(title, rows):
    print(f"\n{title}")
    print(f"{'format':6} {'encoder':22} {'PSNR dB':>8} {'s/MP':>7} {'alpha<255':>9}")
    for fmt, name, sse, seconds, below, texels in rows:
        print(f"{fmt:6} {name:22} {psnr(sse, texels):8.2f} {seconds / (texels / 1e6):7.3f} {below:9.3f}")


def pareto_svg(rows, path):
    """PSNR against seconds per megapixel (log), one colour per encoder."""
    pts = [(name, seconds / (texels / 1e6), psnr(sse, texels)) for fmt, name, sse, seconds, _, texels in rows
           if fmt == "bc7"]
    xs = [np.log10(p[1]) for p in pts]
    ys = [p[2] for p in pts]
    x0, x1, y0, y1 = min(xs) - 0.1, max(xs) + 0.1, min(ys) - 0.2, max(ys) + 0.2
    W, H, m = 640, 420, 60
    sx = lambda x: m + (x - x0) / (x1 - x0) * (W - 2 * m)
    sy = lambda y: H - m - (y - y0) / (y1 - y0) * (H - 2 * m)
    colours = {"mipkit": "#1b7837", "ispc": "#2166ac", "bc7enc": "#b2182b"}
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="11">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{W / 2}" y="20" text-anchor="middle" font-size="14">BC7, one thread: PSNR (RGB) against '
           f'seconds per megapixel</text>',
           f'<line x1="{m}" y1="{H - m}" x2="{W - m}" y2="{H - m}" stroke="black"/>',
           f'<line x1="{m}" y1="{m}" x2="{m}" y2="{H - m}" stroke="black"/>',
           f'<text x="{W / 2}" y="{H - 20}" text-anchor="middle">seconds per megapixel (log)</text>',
           f'<text x="15" y="{H / 2}" transform="rotate(-90 15 {H / 2})" text-anchor="middle">PSNR dB</text>']
    for k in range(int(np.floor(x0)), int(np.ceil(x1)) + 1):
        for v in (1, 2, 5):
            x = k + np.log10(v)
            if x0 <= x <= x1:
                svg.append(f'<text x="{sx(x):.1f}" y="{H - m + 15}" text-anchor="middle">{10 ** x:g}</text>')
    for y in np.arange(np.ceil(y0), y1, 1.0):
        svg.append(f'<text x="{m - 6}" y="{sy(y) + 4:.1f}" text-anchor="end">{y:.0f}</text>')
    for family, colour in colours.items():
        mine = sorted((x, y, n) for (n, _, _), x, y in zip(pts, xs, ys) if n.startswith(family))
        if not mine:
            continue
        svg.append('<polyline fill="none" stroke="%s" points="%s"/>' %
                   (colour, " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y, _ in mine)))
        for x, y, n in mine:
            svg.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="3" fill="{colour}"/>')
            svg.append(f'<text x="{sx(x) + 5:.1f}" y="{sy(y) - 5:.1f}" fill="{colour}">{n}</text>')
    svg.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(svg) + "\n")


def main():
    total = {}
    for path in sys.argv[2:]:
        img = load(path)
        rows = measure(img)
        table(f"{image_name(path)} ({img.shape[1]}x{img.shape[0]} centre crop)", rows)
        for fmt, name, sse, seconds, below, texels in rows:
            t = total.setdefault((fmt, name), [0.0, 0.0, 0.0, 0])
            t[0] += sse
            t[1] += seconds
            t[2] += below * texels
            t[3] += texels
    rows = [(f, n, t[0], t[1], t[2] / t[3], t[3]) for (f, n), t in total.items()]
    table(f"all {len(sys.argv) - 2} images", rows)
    os.makedirs("out", exist_ok=True)
    pareto_svg(rows, "out/bc7_pareto.svg")
    print("\nout/bc7_pareto.svg")


main()
