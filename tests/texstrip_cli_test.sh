#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# texstrip's command line: both scenes, the outputs and their sizes, the
# done-when orderings, determinism across thread counts, a texture file through
# the tile cache and mipmem --touched, and the errors.
# Usage: texstrip_cli_test.sh TEXSTRIP MKMIP MIPMEM DATA_DIR SCRATCH_DIR
set -u
tool=$1 mkmip=$2 mipmem=$3 data=$4 dir=$5
. "$(dirname "$0")/cli_lib.sh"
rm -rf "$dir" && mkdir -p "$dir"
size_of() { python3 - "$1" <<'PY'
import struct, sys
b = open(sys.argv[1], 'rb').read(24)
print('%dx%d' % struct.unpack('>II', b[16:24]))
PY
}
# json_get FILE EXPR: a Python expression over the parsed report d.
json_get() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }

# The checkerboard: bands stacked with labels, the table, JSON and plot.
check checker 0 '' -- -o "$dir/c.png" --size 256x48 --methods point,trilinear,aniso2,aniso16 \
  --json "$dir/c.json" --plot "$dir/c.svg" --threads 1 --time-budget 0
[ "$(size_of "$dir/c.png")" = "$((176+256))x$((5*48))" ] && ok || bad "strip size $(size_of "$dir/c.png")"
stdout_has table '^aniso16 +[0-9.e+-]+ '
stdout_has table-reference 'reference exact'
[ "$(json_get "$dir/c.json" "d['reference'], [m['name'] for m in d['methods']]")" = \
  "exact ['point', 'trilinear', 'aniso2', 'aniso16']" ] && ok || bad "json methods"
[ "$(json_get "$dir/c.json" "d['tiles_read'], 'tile_cache' in d")" = "None False" ] && ok || bad "checker has no tiles"
# Done when: error falls point > trilinear > aniso16 and aniso2 > aniso16.
[ "$(json_get "$dir/c.json" "(lambda e: e['point'] > e['trilinear'] > e['aniso16'] and e['aniso2'] > e['aniso16'])({m['name']: m['rmse'] for m in d['methods']})")" = True ] \
  && ok || bad "checker error ordering"
grep -q '<polyline' "$dir/c.svg" && grep -q '>aniso16</text>' "$dir/c.svg" && ok || bad "plot"
# Same bands for any thread count (times differ, pixels do not).
check checker-2 0 '' -- -o "$dir/c2.png" --size 256x48 --methods point,trilinear,aniso2,aniso16 --threads 2 -q
cmp -s "$dir/c.png" "$dir/c2.png" && ok || bad "threads 1 vs 2 differ"
[ -s "$dir/out.txt" ] && bad "-q printed the table" || ok
check bare 0 '' -- -o "$dir/bare.png" --size 200x40 --methods trilinear --no-labels --error-bands -q
[ "$(size_of "$dir/bare.png")" = "200x120" ] && ok || bad "bare size $(size_of "$dir/bare.png")"
check json-stdout 0 '' -- --size 100x30 --methods ewa --json -
python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$dir/out.txt" && ok || bad "--json - is not JSON"

# Tiny bands: no room for labels, still a strip.
check tiny 0 '' -- --size 1x1 --pitch 0 -o "$dir/tiny.png" --methods point,ewa -q
[ "$(size_of "$dir/tiny.png")" = "177x3" ] && ok || bad "tiny size $(size_of "$dir/tiny.png")"
check lines-small 2 'too small for the lines scene \(at least 80x30\)' -- --scene lines --size 79x30

# Lines: supersampling error falls with N, Gupta-Sproull is placed.
check lines 0 '' -- --scene lines -o "$dir/l.png" --json "$dir/l.json" --time-budget 0
stdout_has lines-gs '^gupta-sproull '
[ "$(json_get "$dir/l.json" "(lambda e: e['point'] > e['ss4'] > e['ss16'] > e['ss64'])({m['name']: m['rmse'] for m in d['methods']})")" = True ] \
  && ok || bad "lines error ordering"
[ "$(json_get "$dir/l.json" "sorted(d['methods'][0]['rmse_thirds'])")" = "['0.5px', '1px', '2px']" ] && ok || bad "lines parts"

# Timings: each method once untimed, then in turn; --time-budget 0 is 5 timed
# runs each, and the median lies between the fastest and the slowest.
check timing 0 '' -- --scene lines --size 256x64 --time-budget 0 --json "$dir/tm.json" -q
[ "$(json_get "$dir/tm.json" "all(m['runs'] == 5 and 0 < m['ms_min'] <= m['ms'] <= m['ms_max'] for m in d['methods'])")" = True ] \
  && ok || bad "timing runs and spread"
# The cheapest method that is good enough: it meets the target, and no method
# with a lower median time does; per third, by that third's error.
for target in "--target-rmse 0.01" "--target-psnr 30"; do
  check "target $target" 0 '' -- --scene lines --size 256x64 --time-budget 0.2 $target --json "$dir/tg.json" -q
  if python3 - "$dir/tg.json" "$target" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1]))
kind, value = sys.argv[2].split()
limit = float(value) if kind == "--target-rmse" else 10 ** (-float(value) / 20)
ms = {m["name"]: m for m in d["methods"]}
c = d["choice"]
assert c["rmse"] <= limit and ms[c["name"]]["rmse"] == c["rmse"] and ms[c["name"]]["ms"] == c["ms"], c
assert not any(m["rmse"] <= limit and m["ms"] < c["ms"] for m in d["methods"]), c
for part, pc in c["regions"].items():
    fits = [m for m in d["methods"] if m["rmse_thirds"][part] <= limit]
    if not fits:
        assert pc is None, (part, pc)
        continue
    assert pc["rmse"] <= limit and not any(m["ms"] < pc["ms"] for m in fits), (part, pc)
PY
  then ok; else bad "choice for $target"; cat "$dir/tg.json"; fi
done
check target-none 1 '^texstrip: no method meets rmse <= 1e-09 \(the most accurate, ss64, has rmse' -- \
  --scene lines --size 256x64 --time-budget 0 --target-rmse 1e-9 -q
check target-bad 2 'target-rmse' -- --scene lines --target-rmse -1

# A texture file: fewer tiles than the file holds for trilinear; mipmem reads the report.
"$mkmip" "$data/photo_512.png" --wrap periodic -o "$dir/photo.tx" -q && ok || bad "mkmip"
check texture 0 '' -- "$dir/photo.tx" --size 256x48 --methods trilinear,aniso4 --reference-spp 16 \
  --json "$dir/t.json" -o "$dir/t.png"
stdout_has texture-tiles '^tiles: [0-9]+ of the file'"'"'s 91 read'
[ "$(json_get "$dir/t.json" "d['methods'][0]['tiles_read'] < d['tiles_total'] == d['tile_cache']['tiles_in_file'] == 91")" = True ] \
  && ok || bad "trilinear reads fewer tiles than the file holds"
"$mipmem" --touched "$dir/t.json" >"$dir/touched.txt" && grep -q 'tiles touched' "$dir/touched.txt" && ok || bad "mipmem --touched"
check texture-2 0 '' -- "$dir/photo.tx" --size 256x48 --methods trilinear,aniso4 --reference-spp 16 \
  -o "$dir/t2.png" --threads 1 --cache-mb 1 -q
cmp -s "$dir/t.png" "$dir/t2.png" && ok || bad "texture: threads or cache bound changed pixels"

# A lat-long environment (mkmip --envlatl) is read like any texture through
# footprints: its levels and tiles, its wrap modes periodic,clamp.
oiiotool --pattern noise 128x64 3 -d half -o "$dir/sky.exr"
"$mkmip" "$dir/sky.exr" -o "$dir/sky.tx" --envlatl --filter lanczos3
check envlatl-write 0 '' -- "$dir/sky.tx" --size 64x16 --methods point,trilinear --reference-spp 4 \
  --write-footprints "$dir/skyfp.exr" --time-budget 0 -q
check envlatl-footprints 0 '' -- "$dir/sky.tx" --footprints "$dir/skyfp.exr" --methods point,trilinear \
  --reference-spp 4 --json "$dir/sky.json" --time-budget 0
stdout_has envlatl-table 'footprints .*skyfp.exr'

# Footprints: the plane's written and fed back cost the same and read the same
# levels (errors: tests/strip/test_footprints.cpp, against the exact
# reference); the texture file's tiles per level, read back by mipmem --touched.
check write-footprints 0 '' -- "$dir/photo.tx" --size 256x48 --methods point,trilinear,aniso8 --reference-spp 256 \
  --write-footprints "$dir/fp.exr" --json "$dir/plane.json" --time-budget 0 -q
check footprints 0 '' -- "$dir/photo.tx" --footprints "$dir/fp.exr" --methods point,trilinear,aniso8 \
  --reference-spp 256 --json "$dir/fp.json" --time-budget 0
stdout_has footprints-table 'footprints .*fp.exr'
stdout_has footprints-needs '^needs: level 0 '
[ "$(python3 - "$dir/plane.json" "$dir/fp.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
ma = {m['name']: m for m in a['methods']}
ok = b['scene'] == 'footprints' and b['reference'] == 'footprint'
for m in b['methods']:
    p = ma[m['name']]
    ok &= abs(m['texels_per_pixel'] - p['texels_per_pixel']) <= 0.002 * p['texels_per_pixel']
    ok &= m['rmse'] > 0
    ok &= m['levels_read'] == p['levels_read']
t = {m['name']: m for m in b['methods']}
ok &= t['point']['levels_read'] == [0] and len(t['trilinear']['levels_read']) >= 2
levels = b['tile_cache']['levels']
ok &= sum(l['tiles_touched'] for l in levels) == b['tile_cache']['tiles_read']
ok &= [l['level'] for l in levels] == list(range(len(levels)))
print(ok)
PY
)" = True ] && ok || bad "footprints round trip"
"$mipmem" --touched "$dir/fp.json" >"$dir/touched.txt" 2>&1 && grep -qE '^  level 0 +[0-9]+ of [0-9]+ tiles' "$dir/touched.txt" \
  && ok || bad "mipmem --touched levels: $(cat "$dir/touched.txt")"
# A reference capped for more than 1% of the pixels names no method.
check capped-declines 1 '^texstrip: no method named for rmse <= 0.5: the reference was capped for [0-9.]+% of the pixels \(raise --reference-spp\)$' \
  -- "$dir/photo.tx" --footprints "$dir/fp.exr" --methods point --reference-spp 1 --time-budget 0 --target-rmse 0.5 -q
# A clamp texture on the plane is warned of; --wrap periodic tiles it instead.
"$mkmip" "$data/photo_512.png" -o "$dir/clamped.tx" -q
check clamp-warning 0 '^texstrip: warning: .*clamped.tx: wrap clamp,clamp: the plane runs far outside the texture' \
  -- "$dir/clamped.tx" --size 64x32 --methods point --reference-spp 4 --time-budget 0 -q
check clamp-overridden 0 '' -- "$dir/clamped.tx" --size 64x32 --methods point --reference-spp 4 --time-budget 0 -q \
  --wrap periodic --json "$dir/w.json"
grep -q warning "$dir/err.txt" && bad "--wrap periodic still warned" || ok
"$tool" "$dir/photo.tx" --size 64x32 --methods point --reference-spp 4 --time-budget 0 -q --wrap clamp --json "$dir/w2.json" 2>/dev/null
python3 -c "import json,sys; a=json.load(open(sys.argv[1])); b=json.load(open(sys.argv[2])); sys.exit(not (a['warnings']==[] and len(b['warnings'])==1 and a['methods'][0]['rmse']!=b['methods'][0]['rmse']))" "$dir/w.json" "$dir/w2.json" && ok || bad "--wrap: json warnings or errors"
check wrap-checker 2 'wrap goes with a texture file' -- --wrap periodic
# The default reference (ss1024 over 1024x192, about 20 s here) shrinks to fit
# the budget, and says so before it is rendered; an explicit one is kept.
start=$(date +%s)
check reference-fitted 0 '^texstrip: warning: reference ss[0-9]+ \(about [0-9.]+ s\) instead of ss1024, which would take about [0-9]+ s, over --time-budget 0 s' \
  -- "$dir/photo.tx" --methods point,ss4 --time-budget 0 -q --json "$dir/fit.json"
python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['reference']; sys.exit(not (r.startswith('ss') and 16 <= int(r[2:]) < 1024))" "$dir/fit.json" && ok || bad "reference-fitted: $(grep -o '"reference": "[^"]*"' "$dir/fit.json")"
[ $(( $(date +%s) - start )) -lt 15 ] && ok || bad "reference-fitted took $(( $(date +%s) - start )) s"
check reference-kept 0 '^texstrip: warning: the reference, ss256, will take about' -- "$dir/photo.tx" --methods point \
  --time-budget 0 -q --size 1024x192 --reference-spp 256 --json "$dir/kept.json"
check footprints-with-size 2 'size: the --footprints file sets the view' -- --footprints "$dir/fp.exr" --size 64x64
check footprints-lines 2 'footprints goes with the plane scene only' -- --scene lines --footprints "$dir/fp.exr"
echo text >"$dir/text.exr"
check footprints-not-image 1 'texstrip: .*text.exr: ' -- --footprints "$dir/text.exr"
check footprints-no-channel 1 "texstrip: .*photo.tx: no channel 's'" -- --footprints "$dir/photo.tx"

# Far off: a million repeats (about 2^17 checks under a far pixel, past the
# old cut at 2^22 near the horizon) give finite errors, no pixel cut, and the
# same table with the origin moved by whole periods.
for o in 0,0 1000000,5; do
  check "repeat-1e6-$o" 0 '' -- --size 512x96 --repeat 1e6 --methods point,trilinear,aniso8 --origin "$o" \
    --time-budget 0 --json "$dir/far-$o.json"
done
[ "$(json_get "$dir/far-0,0.json" "d['reference_capped_pixels'], all(0 <= m['rmse'] < 1 for m in d['methods'])")" = "0 True" ] \
  && ok || bad "repeat 1e6: capped or non-finite"
[ "$(json_get "$dir/far-0,0.json" "['%.4g' % m['rmse'] for m in d['methods']]")" = \
  "$(json_get "$dir/far-1000000,5.json" "['%.4g' % m['rmse'] for m in d['methods']]")" ] && ok || bad "repeat 1e6: origin moved the table"

# Whole periods of the origin leave the table as it is.
for o in 0,0 1000,-7 1000000,3; do
  check "origin-$o" 0 '' -- --size 256x48 --methods point,trilinear,aniso8,ss4 --origin "$o" --time-budget 0 \
    --json "$dir/origin-$o.json"
done
for o in 1000,-7 1000000,3; do
  [ "$(json_get "$dir/origin-0,0.json" "[('%.4g' % m['rmse'], ['%.4g' % v for v in m['rmse_thirds'].values()]) for m in d['methods']]")" = \
    "$(json_get "$dir/origin-$o.json" "[('%.4g' % m['rmse'], ['%.4g' % v for v in m['rmse_thirds'].values()]) for m in d['methods']]")" ] \
    && ok || bad "origin $o changed the table"
done

# Convergence: every pattern at every count, monotone counts, finite errors,
# a slope each, in the table and the JSON, and a chart that parses as SVG.
check convergence 0 '' -- --scene lines --size 240x60 --convergence --time-budget 0 --json "$dir/cv.json" \
  --plot "$dir/cv.svg"
stdout_has convergence-table '^  jitter: 1 [0-9.e+-]+ \([0-9.]+ ms\), 4 .* slope -[0-9.]+ \(N\)'
python3 - "$dir/cv.json" <<'PY' && ok || bad "convergence JSON"
import json, math, sys
c = json.load(open(sys.argv[1]))['convergence']
assert [s['pattern'] for s in c] == ['ss', 'jitter', 'random'], c
for s in c:
    n = [p['samples'] for p in s['points']]
    assert n == [1, 4, 9, 16, 64, 256], n
    assert all(math.isfinite(p['rmse']) and p['rmse'] > 0 for p in s['points'])
    assert s['slope'] < 0 and math.isfinite(s['time_slope'])
PY
python3 -c "import sys, xml.dom.minidom as m; d = m.parse(sys.argv[1]); sys.exit(len(d.getElementsByTagName('polyline')) < 4)" \
  "$dir/cv.svg" && ok || bad "convergence chart is not SVG with its lines"
check convergence-plane 0 '' -- --size 128x32 --methods trilinear,ss9,jitter9 --convergence --time-budget 0 \
  --json "$dir/cvp.json" -q
[ "$(json_get "$dir/cvp.json" "[m['name'] for m in d['methods']][:4], len(d['methods']), [len(s['points']) for s in d['convergence']]")" = \
  "['trilinear', 'ss9', 'jitter9', 'ss1'] 19 [6, 6, 6]" ] && ok || bad "convergence after --methods"
check pattern-count 2 "method 'ss5': ssN takes a square N" -- --methods ss5
check pattern-big 2 "method 'random70000': randomN takes an N from 1 to 65536" -- --scene lines --methods random70000
check oiio-no-texture 2 'oiio-trilinear: OpenImageIO.s methods read a texture file' -- --methods oiio-trilinear
check oiio-bad 2 "method 'oiio-fast': unknown MIP mode 'fast'" -- "$dir/photo.tx" --methods oiio-fast
check oiio-lines 2 "unknown method 'oiio-trilinear' for the lines scene" -- --scene lines --methods oiio-trilinear
check oiio-texture 0 '' -- "$dir/photo.tx" --size 128x32 --methods trilinear,oiio-trilinear --time-budget 0 \
  --json "$dir/oiio.json"
stdout_has oiio-row '^oiio-trilinear +[0-9.e+-]+ .* - +[0-9]+ -$'
[ "$(json_get "$dir/oiio.json" "[(m['engine'], m['texels_per_pixel'] is None) for m in d['methods']]")" = \
  "[('mipkit', False), ('OpenImageIO TextureSystem', True)]" ] && ok || bad "oiio JSON row"
# OpenImageIO's bands too are the same for any thread count, and take part in
# the choice for a target like mipkit's.
for t in 1 2; do
  check "oiio-threads-$t" 0 '' -- "$dir/photo.tx" --size 128x32 --methods oiio-aniso4,jitter4 --time-budget 0 --reference-spp 16 \
    --threads $t -o "$dir/oiio-$t.png" -q
done
cmp -s "$dir/oiio-1.png" "$dir/oiio-2.png" && ok || bad "oiio bands differ between 1 and 2 threads"
check oiio-target 0 '' -- "$dir/photo.tx" --size 128x32 --methods oiio-trilinear --time-budget 0 --target-rmse 1
stdout_has oiio-choice '^choice \(rmse <= 1\): oiio-trilinear'

# Errors: one line, the right status, no output left behind, nothing clobbered.
echo keep >"$dir/keep.png"
check missing-texture 1 'texstrip: .*nope.tx: no such file' -- "$dir/nope.tx" -o "$dir/keep.png"
[ "$(cat "$dir/keep.png")" = keep ] && ok || bad "existing output clobbered"
check untiled 1 'photo_512.png: not tiled' -- "$data/photo_512.png" -o "$dir/x.png"
check bad-method 2 "unknown method 'bicubic'" -- --methods trilinear,bicubic -o "$dir/x.png"
# More channels than the sampler holds: refused in one line, not overrun.
oiiotool --pattern black 64x64 20 --tile 32 32 -d half -o "$dir/many.exr" && ok || bad "oiiotool many.exr"
check many-channels 1 'many.exr: 20 channels; texstrip samples at most 16' -- "$dir/many.exr" --size 64x16 \
  --methods trilinear -o "$dir/x.png"
check lines-method 2 "unknown method 'ewa' for the lines scene" -- --scene lines --methods ewa
check bad-scene 2 "unknown scene" -- --scene sky
check horizon 2 'pitch 10: puts the horizon outside the band' -- --pitch 10
check bad-size 2 "size '12': expected WxH" -- --size 12
check bad-spp 2 'reference-spp 1000: must be a square' -- "$dir/photo.tx" --reference-spp 1000
check lines-texture 2 'lines scene takes no texture' -- --scene lines "$dir/photo.tx"
check bad-format 2 '' -- -o "$dir/x.unknownext"
[ -e "$dir/x.png" ] && bad "a failed job left x.png" || ok
ls -a "$dir" | grep -q '\.tmp$' && bad "temporary files left" || ok
finish
