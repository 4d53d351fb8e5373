#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# mipkit's BC6H encoder against ispc-texcomp's (Intel's ISPC kernels, from
# PyPI), one thread each, in one run, on 1024² centre crops of the five
# photographs bench/bc_vs_peers.sh uses, made HDR: decoded to linear light
# and multiplied by an exposure ramp from 2^-4 to 2^8 across each (Debian
# ships no real HDR photographs). bench/block/bc6h_vs_ispc.py measures.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
bench_setup python3-venv
g++ -O2 -std=c++20 -Ilibmip/include -Ibuild/libmip/include bench/block/encode_image.cpp -o "$work/encode_image" \
  build/libmip/libmip.a -lastcenc -lzstd -lpthread
venv=$work/peers-venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q numpy imagecodecs ispc-texcomp
w=/usr/share/wallpapers
RUNS=${RUNS:-3} "$venv/bin/python" bench/block/bc6h_vs_ispc.py "$work" \
  "$w/BytheWater/contents/images/2560x1440.jpg" "$w/ColdRipple/contents/images/2560x1440.jpg" \
  "$w/FallenLeaf/contents/images/2560x1440.jpg" "$w/Path/contents/images/2560x1440.jpg" \
  "$w/Altai/contents/images/5120x2880.png"
