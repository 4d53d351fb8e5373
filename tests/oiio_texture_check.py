#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# texstrip's oiio-* rows, reproduced without texstrip: OpenImageIO's own Python
# TextureSystem.texture() at the footprints texstrip wrote (--write-footprints),
# with the TextureOpt settings man/texstrip.1 states, decoded from sRGB by the
# IEC 61966-2-1 formula, against texstrip's reference band (read from its
# OpenEXR strip). Each row's error and thirds must be within 1e-4 of
# texstrip's, its pixels within the strip's half-float rounding of the
# script's, and the footprints mode (--footprints of the same file) must give
# the same bands.
# Usage: oiio_texture_check.py TEXSTRIP MKMIP DATA_DIR SCRATCH_DIR
import json
import math
import os
import shutil
import subprocess
import sys

import OpenImageIO as oiio

texstrip, mkmip, data, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
W, H = 160, 40
SKY = (0.35, 0.55, 0.85)  # texstrip's sky (man page, THE PLANE SCENE)
# name: (mipmode, interpmode, anisotropic), as man/texstrip.1 defines them.
M = oiio.MipMode
I = oiio.InterpMode
METHODS = {
    'oiio-closest': (M.NoMIP, I.Closest, 32),
    'oiio-bilinear': (M.NoMIP, I.Bilinear, 32),
    'oiio-nearest-mip': (M.OneLevel, I.Closest, 32),
    'oiio-trilinear': (M.Trilinear, I.Bilinear, 32),
    'oiio-aniso': (M.Aniso, I.Bilinear, 32),
    'oiio-aniso4': (M.Aniso, I.Bilinear, 4),
    'oiio-default': (M.Default, I.SmartBicubic, 32),
    'oiio-trilinear-bicubic': (M.Trilinear, I.Bicubic, 32),
}
failures = []


def check(ok, what):
    print(('ok   ' if ok else 'FAIL ') + what)
    if not ok:
        failures.append(what)


def run(*args):
    subprocess.run([str(a) for a in args], check=True, stdout=subprocess.DEVNULL)


tex = os.path.join(work, 't.tx')
run(mkmip, os.path.join(data, 'photo_500.png'), '-o', tex, '--wrap', 'periodic')
names = ','.join(METHODS)
common = ['--methods', names, '--time-budget', '0', '--no-labels', '--reference-spp', '64']
run(texstrip, tex, '--size', '%dx%d' % (W, H), '--write-footprints', os.path.join(work, 'fp.exr'),
    '--json', os.path.join(work, 'plane.json'), '-o', os.path.join(work, 'plane.exr'), '-q', *common)
run(texstrip, tex, '--footprints', os.path.join(work, 'fp.exr'), '--json', os.path.join(work, 'fpmode.json'),
    '-o', os.path.join(work, 'fpmode.exr'), '-q', *common)


def pixels(path):
    buf = oiio.ImageBuf(path)
    spec = buf.spec()
    return spec, buf.get_pixels(oiio.FLOAT)


fspec, fp = pixels(os.path.join(work, 'fp.exr'))
chan = {n: i for i, n in enumerate(fspec.channelnames)}
sspec, strip = pixels(os.path.join(work, 'plane.exr'))
check(sspec.width == W and sspec.height == (len(METHODS) + 1) * H, 'strip holds every band and the reference')


def band(image, k, x, y):
    return tuple(float(v) for v in image[k * H + y][x][:3])


def srgb_to_linear(v):
    return v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4


ts = oiio.TextureSystem(False)
plane = json.load(open(os.path.join(work, 'plane.json')))
fpmode = json.load(open(os.path.join(work, 'fpmode.json')))
first = min(max(int(math.floor(plane['horizon'])), 0), H - 1)
count = H - first
thirds = ['near', 'middle', 'far']
ref = len(METHODS)
for k, (name, (mip, interp, aniso)) in enumerate(METHODS.items()):
    opt = oiio.TextureOpt()
    opt.mipmode, opt.interpmode, opt.anisotropic = mip, interp, aniso
    opt.swrap = opt.twrap = oiio.Wrap.Periodic  # the file's wrapmodes
    sums, counts, worst = [0.0] * 3, [0] * 3, 0.0
    for y in range(H):
        for x in range(W):
            f = fp[y][x]
            s = float(f[chan['s']])
            if math.isnan(s):
                value = SKY
            else:
                d = [float(f[chan[c]]) for c in ('t', 'dsdx', 'dtdx', 'dsdy', 'dtdy')]
                value = tuple(srgb_to_linear(v) for v in ts.texture(tex, opt, s, *d, 3))
            got = band(strip, k, x, y)
            worst = max(worst, max(abs(a - b) for a, b in zip(value, got)))
            if y >= first:
                part = 2 - (y - first) * 3 // count
                r = band(strip, ref, x, y)
                sums[part] += sum((a - b) ** 2 for a, b in zip(value, r))
                counts[part] += 3
    row = next(m for m in plane['methods'] if m['name'] == name)
    rmse = math.sqrt(sum(sums) / sum(counts))
    check(abs(rmse - row['rmse']) <= 1e-4, '%s: rmse %.6f, texstrip %.6f' % (name, rmse, row['rmse']))
    check(all(abs(math.sqrt(sums[i] / counts[i]) - row['rmse_thirds'][thirds[i]]) <= 1e-4 for i in range(3)),
          '%s: thirds within 1e-4' % name)
    # The strip is half floats: 2^-11 relative, and a little over 1 for HDR.
    check(worst <= 1e-3, '%s: pixels within %.2g of the script\'s' % (name, worst))
    check(row['engine'] == 'OpenImageIO TextureSystem' and row['tiles_read'] > 0, '%s: engine and tiles' % name)

# The footprints mode reads the same footprints: the same bands, bit for bit.
fpspec, fpstrip = pixels(os.path.join(work, 'fpmode.exr'))
same = all(band(fpstrip, k, x, y) == band(strip, k, x, y)
           for k in range(len(METHODS)) for y in range(H) for x in range(W))
check(same, 'the footprints mode gives the plane mode\'s bands')
check([m['name'] for m in fpmode['methods']] == list(METHODS), 'the footprints mode has every row')
sys.exit(1 if failures else 0)
