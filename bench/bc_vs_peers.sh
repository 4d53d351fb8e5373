#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# mipkit's BC7 and BC1 encoders against ispc-texcomp (Intel's ISPC kernels)
# and bc7enc-py (bc7enc's BC7) from PyPI, on 1024² centre crops of five
# photographs from plasma-workspace-wallpapers, one thread each, in one run:
# PSNR against seconds per megapixel, and the Pareto chart
# (out/bc7_pareto.svg); bench/block/bc_vs_peers.py measures. Then BC6H
# against ispc-texcomp's on the same crops made HDR (linear light under an
# exposure ramp of 2^-4 to 2^8: Debian ships no real HDR photographs);
# bench/block/bc6h_vs_ispc.py measures. ONLY=bc6h (or bc7) runs one.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
bench_setup python3-venv
g++ -O2 -std=c++20 -Ilibmip/include -Ibuild/libmip/include bench/block/encode_image.cpp -o "$work/encode_image" \
  build/libmip/libmip.a -lastcenc -lzstd -lpthread
venv=$work/peers-venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q numpy imagecodecs ispc-texcomp bc7enc-py
w=/usr/share/wallpapers
images=("$w/BytheWater/contents/images/2560x1440.jpg" "$w/ColdRipple/contents/images/2560x1440.jpg"
  "$w/FallenLeaf/contents/images/2560x1440.jpg" "$w/Path/contents/images/2560x1440.jpg"
  "$w/Altai/contents/images/5120x2880.png")
for part in bc_vs_peers bc6h_vs_ispc; do
  case "${ONLY:-}:$part" in
    bc6h:bc_vs_peers | bc7:bc6h_vs_ispc) continue ;;
  esac
  RUNS=${RUNS:-3} PYTHONPATH=bench/block "$venv/bin/python" "bench/block/$part.py" "$work" "${images[@]}"
done
