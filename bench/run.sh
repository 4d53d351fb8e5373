#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# Every benchmark in one run: installs the peers and the real inputs, times
# mkmip against maketx, resample against libvips, Pillow, ImageMagick and
# oiiotool, the limits (start-up, decode, compress) and the scaling, texstrip's
# lookups against OpenImageIO's TextureSystem, then prints
# the table of ratios against the targets (JSON in out/bench.json). About 40
# minutes on a 2-core machine. RUNS, BATCH_RUNS and BIG_RUNS as in the scripts.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-3} bench/mkmip_vs_maketx.sh
echo
RUNS=${RUNS:-3} bench/resample_vs_peers.sh
echo
RUNS=${RUNS:-3} bench/limits.sh
echo
RUNS=${RUNS:-3} bench/texstrip_vs_oiio.sh
echo
python3 bench/summary.py out
