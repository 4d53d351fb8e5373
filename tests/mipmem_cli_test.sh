#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# mipmem's command line: closed forms, hand counts, files written by mkmip, the
# man page's table, JSON, --touched, and the errors.
# Usage: mipmem_cli_test.sh MIPMEM MKMIP DATA_DIR MAN_DIR FIXTURES_DIR SCRATCH_DIR
set -u
mipmem=$1 mkmip=$2 data=$3 man=$4 fixtures=$5 dir=$6
tool=$mipmem
. "$(dirname "$0")/cli_lib.sh"
rm -rf "$dir" && mkdir -p "$dir"

json_get() {  # json_get KEY: integer value of a top-level key in out.txt
  python3 -c "import json,sys; print(json.load(open('$dir/out.txt'))$1)"
}

# Closed forms: (4^13-1)/3 texels for 4096^2; (2^13-1)^2 for its ripmap.
check plain 0 '' -- --size 4096x4096 --channels 1 --data-type uint8
stdout_has plain-total '^total +22369621 +22369621 +0 +22369621$'
check ripmap 0 '' -- --size 4096x4096 --channels 1 --ripmap
stdout_has ripmap-total '^total +67092481 '
# Hand counts: 65x65 in 64x64 tiles is four tiles; BC1 2x2 costs a block.
check tiles 0 '' -- --size 65x65 --channels 1 --tile 64 64 --levels 1
stdout_has tiles-row '^0 +65x65 +4225 +4225 +4 +16384 '
check block 0 '' -- --size 2x2 --block bc1 --levels 1
stdout_has block-row '^0 +2x2 +4 +2 +0 +8 '
check json 0 '' -- --size 6x3 --channels 2 --data-type half --json
if [ "$(json_get "['total_bytes']")" = $(( (18 + 3 + 1) * 4 )) ] && [ "$(json_get "['levels'][1]['width']")" = 3 ]; then ok; else bad "json totals"; fi

# The man page's example table is mipmem's own output.
row() {  # row LABEL ARGS...
  local label=$1; shift
  "$mipmem" --size 4096x4096 --channels 4 --data-type uint8 "$@" --json >"$dir/out.txt"
  local want
  want=$(python3 -c "
import json; j = json.load(open('$dir/out.txt'))
print('%s\t%d\t%d\t%d\t%.4f%%' % ('$label', j['level0_bytes'], j['total_bytes'], j['total_padded_bytes'], 100 * (j['total_padded_bytes'] / j['level0_bytes'] - 1)))")
  if grep -qF -- "$want" "$man/mipmem.1"; then ok; else bad "man page row: $want"; fi
}
row plain
row tiles-64 --tile 64 64
row bc7 --block bc7
row ripmap --ripmap

# Files written by mkmip: the levels, tiles and bytes on disk.
"$mkmip" "$data/photo_500.png" -o "$dir/t.tx" --tile 64 32
check file 0 '' -- "$dir/t.tx"
stdout_has file-header "^$dir/t.tx: tiff, 3 channels uint8, 9 levels, 64x32 tiles; $(stat -c %s "$dir/t.tx") bytes on disk"
stdout_has file-total '^total +333214 +999642 +175 +1075200$'
check file-json 0 '' -- "$dir/t.tx" "$dir/t.tx" --json
if [ "$(json_get "[1]['total_tiles']")" = 175 ] && [ "$(json_get "[0]['file_bytes']")" = "$(stat -c %s "$dir/t.tx")" ]; then ok; else bad "file json"; fi

# The kinds mkmip makes beside plain textures. Bump slopes: six float channels,
# (4^7-1)/3 = 5461 texels of 24 bytes for 64x64.
oiiotool --pattern noise 64x64 1 -d float -o "$dir/height.exr"
"$mkmip" "$dir/height.exr" -o "$dir/bump.exr" --bumpslopes
check bump 0 '' -- "$dir/bump.exr"
stdout_has bump-header "^$dir/bump.exr: openexr, 6 channels float, 7 levels, 64x64 tiles"
stdout_has bump-total '^total +5461 +131064 '
# A lat-long environment is a pyramid like any other: 64x32 RGB half, 2731 texels of 6 bytes.
oiiotool --pattern noise 64x32 3 -d half -o "$dir/sky.exr"
"$mkmip" "$dir/sky.exr" -o "$dir/sky.tx" --envlatl
check envlatl 0 '' -- "$dir/sky.tx"
stdout_has envlatl-total '^total +2731 +16386 '
# A UDIM set's tiles by their pattern, and their totals: two 32x32 RGB tiles of
# 1365 texels, 4095 bytes each.
oiiotool --pattern noise 32x32 3 -d uint8 -o "$dir/skin.1001.png"
oiiotool --pattern noise 32x32 3 -d uint8 -o "$dir/skin.1002.png"
"$mkmip" "$dir/skin.<UDIM>.png" -o "$dir/udim/"
check udim 0 '' -- "$dir/udim/skin.<UDIM>.tx"
stdout_has udim-tiles "^$dir/udim/skin.1002.tx: tiff, 3 channels uint8, 6 levels"
stdout_has udim-sum '^all 2 files: 8190 bytes, '
check udim-none 1 "^mipmem: $dir/udim/none.<UDIM>.tx: no file matches" -- "$dir/udim/none.<UDIM>.tx"

# --touched: a texstrip report (fixture in the documented shape).
sed "s|@TEXTURE@|$dir/t.tx|" "$fixtures/strip_report.json" >"$dir/strip.json"
check touched 0 '' -- --touched "$dir/strip.json"
stdout_has touched-tiles 'tiles touched +37 of 175 \(21.14%\)'
stdout_has touched-set "working set +$((37 * 64 * 32 * 3)) bytes"
check touched-json 0 '' -- --touched "$dir/strip.json" --json
if [ "$(json_get "['resident_bytes']")" = $((37 * 64 * 32 * 3)) ] && [ "$(json_get "['full_pyramid_bytes']")" = 1075200 ]; then ok; else bad "touched json"; fi

# Errors.
check overflow 1 '^mipmem: 4294967296x4294967296: .*overflows 64 bits' -- --size 4294967296x4294967296 --data-type float
check zero 2 "^mipmem: width '0' is zero" -- --size 0x16
check negative 2 '^mipmem: ' -- --size -4x16
check malformed 2 "^mipmem: --size '4096': expected WxH" -- --size 4096
check huge-number 1 '^mipmem: .*overflows 64 bits' -- --size 99999999999999999999x2
check bad-type 2 "^mipmem: unknown data type 'double'" -- --size 8x8 --data-type double
check bad-block 2 "^mipmem: unknown block format 'bc9'" -- --size 8x8 --block bc9
check no-mode 2 '^mipmem: give exactly one of' --
check two-modes 2 '^mipmem: give exactly one of' -- --size 8x8 "$dir/t.tx"
check ripmap-file 2 '^mipmem: --ripmap goes with --size' -- "$dir/t.tx" --ripmap
check block-tiles 2 'do not hold whole 4x4 blocks' -- --size 8x8 --block bc1 --tile 6 8
check missing-file 1 "^mipmem: $dir/nope.tx: no such file" -- "$dir/nope.tx"
check not-a-texture 1 "^mipmem: $data/README.md: not an image" -- "$data/README.md"
# A PNG with a chunk type libpng rejects: libpng's own complaint must not come
# before mipmem's line.
python3 -c "import sys; d = bytearray(open(sys.argv[1], 'rb').read()); d[37:41] = b'\xff' * 4; open(sys.argv[2], 'wb').write(d)" \
  "$data/photo_500.png" "$dir/badchunk.png"
check bad-png-chunk 1 "^mipmem: $dir/badchunk.png: .*invalid chunk type" -- "$dir/badchunk.png"
echo '{"tile_cache": 3}' >"$dir/bad.json"
check touched-bad 1 "^mipmem: $dir/bad.json: not a texstrip" -- --touched "$dir/bad.json"
echo '{"tile_cache": ' >"$dir/broken.json"
check touched-broken 1 "^mipmem: $dir/broken.json: JSON: " -- --touched "$dir/broken.json"
check version 0 '' -- --version
stdout_has version-text '^mipmem \(mipkit\) [0-9]+\.[0-9]+\.[0-9]+$'
finish
