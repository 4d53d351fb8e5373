#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# resample's command line: pipes, sizes, compare mode, and the errors.
# Usage: resample_cli_test.sh RESAMPLE DATA_DIR SCRATCH_DIR
set -u
tool=$1 data=$2 dir=$3
. "$(dirname "$0")/cli_lib.sh"
rm -rf "$dir" && mkdir -p "$dir"
good=$data/photo_500.png
size_of() { python3 - "$1" <<'PY'
import struct, sys
b = open(sys.argv[1], 'rb').read(24)
print('%dx%d' % struct.unpack('>II', b[16:24]))
PY
}

# Sizes.
check scale 0 '' -- "$good" -o "$dir/a.png" --scale 0.5
[ "$(size_of "$dir/a.png")" = 250x250 ] && ok || bad "scale size $(size_of "$dir/a.png")"
check scale-xy 0 '' -- "$good" -o "$dir/b.png" --scale 0.5x2
[ "$(size_of "$dir/b.png")" = 250x1000 ] && ok || bad "scale-xy size"
check width 0 '' -- "$data/cutout_301x203.png" -o "$dir/c.png" --width 100
[ "$(size_of "$dir/c.png")" = 100x67 ] && ok || bad "width keeps aspect: $(size_of "$dir/c.png")"
check size-up 0 'wrote .*500x500 -> 777x333' -- "$good" -o "$dir/d.png" --size 777x333 -v
check supersample 0 'supersample 4' -- "$good" -o "$dir/e.png" --scale 0.25 --supersample 4 -v
check point 0 '' -- "$good" -o "$dir/f.png" --scale 0.3 --filter point
check quiet 0 '' -- "$good" -o "$dir/g.png" --scale 0.3 -q
[ -s "$dir/err.txt" ] && bad "quiet printed" || ok

# Pipes: stdin in, stdout out, same bytes as files.
if cat "$good" | "$tool" - -o - --format png --scale 0.5 >"$dir/pipe.png" 2>"$dir/err.txt" && cmp -s "$dir/pipe.png" "$dir/a.png"; then ok; else bad "pipe png"; cat "$dir/err.txt"; fi
if cat "$good" | "$tool" - -o - --format exr --scale 0.5 | "$tool" - -o "$dir/back.png" --scale 2 -d uint8 2>"$dir/err.txt"; then
  [ "$(size_of "$dir/back.png")" = 500x500 ] && ok || bad "pipe chain size"
else
  bad "pipe chain"; cat "$dir/err.txt"
fi
# Formats other than TIFF, PNG and OpenEXR go through the OpenImageIO module.
check jpeg-out 0 '' -- "$good" -o "$dir/j.jpg" --scale 0.5
check jpeg-in 0 '' -- "$dir/j.jpg" -o "$dir/j.png" --scale 0.5
[ "$(size_of "$dir/j.png")" = 125x125 ] && ok || bad "jpeg round trip size $(size_of "$dir/j.png")"
# Without the module, TIFF, PNG, OpenEXR and JPEG inputs and TIFF, OpenEXR and
# sRGB PNG outputs still work; a PPM is a one-line error.
oiiotool "$good" -o "$dir/j.ppm"
export MIPKIT_OIIO_MODULE=$dir/no-such-module.so
check no-module-png 0 '' -- "$good" -o "$dir/nm.tif" --scale 0.5
check no-module-tif 0 '' -- "$dir/nm.tif" -o "$dir/nm.exr" --scale 0.5
check no-module-exr 0 '' -- "$dir/nm.exr" -o "$dir/nm2.tif" --scale 0.5 -d uint8
check no-module-png-out 0 '' -- "$dir/nm2.tif" -o "$dir/nm3.png" --scale 0.5
check no-module-jpeg 0 '' -- "$dir/j.jpg" -o "$dir/nmj.png" --scale 0.5
check no-module-ppm 1 "^resample: .*needs OpenImageIO.*no-such-module.so: no such file" -- "$dir/j.ppm" -o "$dir/nm2.png" --scale 0.5
[ -e "$dir/nm2.png" ] && bad "no-module left an output" || ok
unset MIPKIT_OIIO_MODULE
# Deterministic for any thread count.
"$tool" "$good" -o "$dir/t1.exr" --scale 0.37 --threads 1 && "$tool" "$good" -o "$dir/t2.exr" --scale 0.37 --threads 2
cmp -s "$dir/t1.exr" "$dir/t2.exr" && ok || bad "thread counts differ"

# Compare mode.
check compare 0 '' -- "$good" --compare --scale 0.25 --time-budget 0
stdout_has compare-table '^lanczos3 +[0-9.]+ +[0-9.]+ +[0-9.]+ +5 +[0-9.e+-]+ +[0-9.]+$'
stdout_has compare-supersample '^supersample 8 '
check compare-json 0 '' -- "$good" --compare --size 64x64 --json --time-budget 0.2
if python3 - "$dir/out.txt" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
names = [f["filter"] for f in j["filters"]]
want = ["box", "triangle", "gaussian", "bspline", "mitchell", "catmull-rom", "lanczos2", "lanczos3", "kaiser",
        "point", "supersample 1", "supersample 2", "supersample 4", "supersample 8"]
assert names == want, names
for f in j["filters"]:
    assert set(f) == {"filter", "ms", "ms_min", "ms_max", "runs", "rmse", "psnr"}, f
    assert 0 < f["ms_min"] <= f["ms"] <= f["ms_max"] and f["runs"] >= 5 and f["rmse"] >= 0
    assert abs(f["psnr"] + 20 * math.log10(f["rmse"])) < 1e-6
assert len({f["runs"] for f in j["filters"]}) == 1  # whole rounds
PY
then ok; else bad "compare json"; cat "$dir/out.txt"; fi

# Errors: exit 2 for usage, 1 for a failed job; nothing written, nothing on stdout.
check no-size 2 '^resample: no output size' -- "$good" -o "$dir/x.png"
check zero-size 2 "^resample: --size: width is zero" -- "$good" -o "$dir/x.png" --size 0x10
check negative-width 2 '^resample: --width and --height must be positive' -- "$good" -o "$dir/x.png" --width -3
check scale-to-zero 2 '^resample: scale .* round to zero' -- "$good" -o "$dir/x.png" --scale 0.0001
check bad-scale 2 "^resample: --scale 'abc'" -- "$good" -o "$dir/x.png" --scale abc
check two-sizes 2 '^resample: give one of' -- "$good" -o "$dir/x.png" --scale 0.5 --size 4x4
check bad-filter 2 "unknown filter 'sinc'" -- "$good" -o "$dir/x.png" --scale 0.5 --filter sinc
check bad-format 2 'unknown output format' -- "$good" -o "$dir/x.bmpx" --scale 0.5
check stdout-no-format 2 'give the format of standard output' -- "$good" -o - --scale 0.5
check png-float 2 'cannot store float' -- "$good" -o "$dir/x.png" --scale 0.5 -d float
check bad-compression 2 "compression 'piz'" -- "$good" -o "$dir/x.tif" --scale 0.5 --compression piz
check png-compression 2 "only tif and exr" -- "$good" -o "$dir/x.png" --scale 0.5 --compression zip
check compression-none 0 '' -- "$good" -o "$dir/n.tif" --scale 0.5 --compression none
command -v iinfo >/dev/null && { iinfo -v "$dir/n.tif" | grep -q 'compression: "none"' && ok || bad "compression none not written"; }
check bad-colorspace 2 "unknown colour space 'zz'" -- "$good" -o "$dir/x.png" --scale 0.5 --colorspace zz
# The cheapest method that meets the target, and no method with a lower median does.
check compare-target 0 '' -- "$good" --compare --size 64x64 --json --time-budget 0.2 --target-psnr 45
if python3 - "$dir/out.txt" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
c, limit = j["choice"], 10 ** (-45 / 20)
assert c["target"] == "psnr >= 45 dB" and c["rmse"] <= limit, c
assert not any(f["rmse"] <= limit and f["ms"] < c["ms"] for f in j["filters"]), c
PY
then ok; else bad "compare choice"; cat "$dir/out.txt"; fi
# Unmet: the report still on stdout, one line on stderr, exit 1.
"$tool" "$good" --compare --size 64x64 --time-budget 0 --target-rmse 1e-12 --json >"$dir/out.txt" 2>"$dir/err.txt"
status=$?
if [ $status = 1 ] && [ "$(wc -l <"$dir/err.txt")" = 1 ] &&
   grep -q '^resample: no method meets rmse <= 1e-12 (the most accurate, ' "$dir/err.txt" &&
   python3 -c "import json,sys; assert json.load(open(sys.argv[1]))['choice']['name'] is None" "$dir/out.txt"; then
  ok
else
  bad "compare-target-none: exit $status"; cat "$dir/err.txt"
fi
check target-alone 2 'go with --compare' -- "$good" -o "$dir/x.png" --scale 0.5 --target-rmse 0.1
check json-alone 2 '^resample: --json goes with --compare' -- "$good" -o "$dir/x.png" --scale 0.5 --json
check missing 1 "^resample: $dir/nope.png: no such file" -- "$dir/nope.png" -o "$dir/x.png" --scale 0.5
head -c 2000 "$good" >"$dir/trunc.png"
check truncated 1 "^resample: $dir/trunc.png: " -- "$dir/trunc.png" -o "$dir/x.png" --scale 0.5
# A strip TIFF is read as the rows are needed: with its middle strips damaged,
# it fails at the first of them, in one line, with no output; an existing
# output is kept.
"$tool" "$good" -o "$dir/whole.tif" --scale 1 --compression zip -d uint8 && ok || bad "whole.tif"
cp "$dir/whole.tif" "$dir/trunc.tif"
head -c 20000 /dev/zero | dd of="$dir/trunc.tif" bs=1 seek=$(( $(stat -c %s "$dir/whole.tif") / 3 )) conv=notrunc status=none
check truncated-tiff 1 "^resample: $dir/trunc.tif: strip [0-9]+ \(rows [0-9]+-[0-9]+\) does not decode" -- "$dir/trunc.tif" -o "$dir/t.tif" --scale 0.5
[ -e "$dir/t.tif" ] && bad "t.tif written by a failed job" || ok
# The output is written while the rows arrive: every writer gives up when the
# reading fails, the reading's error is the one reported, and nothing is left.
for ext in png exr; do
  check truncated-tiff-$ext 1 "^resample: $dir/trunc.tif: strip [0-9]+ \(rows [0-9]+-[0-9]+\) does not decode" -- "$dir/trunc.tif" -o "$dir/t.$ext" --scale 0.5
  [ -e "$dir/t.$ext" ] && bad "t.$ext written by a failed job" || ok
done
echo keep >"$dir/keep.tif"
check keeps-existing-tiff 1 '' -- "$dir/trunc.tif" -o "$dir/keep.tif" --scale 0.5
[ "$(cat "$dir/keep.tif")" = keep ] && ok || bad "existing output clobbered (tif)"
printf 'not an image' >"$dir/junk"
if "$tool" - -o - --format png --scale 0.5 <"$dir/junk" >"$dir/out.txt" 2>"$dir/err.txt"; then bad "junk on stdin accepted"
else
  [ $? = 1 ] && [ ! -s "$dir/out.txt" ] && grep -q '^resample: -: ' "$dir/err.txt" && ok || { bad "junk on stdin"; cat "$dir/err.txt"; }
fi
# Standard input that is empty, not an image, or cut short: one line naming
# "-" and the reason (never the temporary copy's name), and no copy left.
mkdir -p "$dir/tmp"
head -c 3000 "$good" >"$dir/trunc-stdin.png"
TMPDIR=$dir/tmp check stdin-empty 1 '^resample: -: standard input is empty$' -- - -o "$dir/s.png" --scale 0.5 </dev/null
TMPDIR=$dir/tmp check stdin-garbage 1 '^resample: -: not an image in a format mipkit or OpenImageIO reads$' -- - -o "$dir/s.png" --scale 0.5 <"$dir/junk"
TMPDIR=$dir/tmp check stdin-truncated 1 '^resample: -: ' -- - -o "$dir/s.png" --scale 0.5 <"$dir/trunc-stdin.png"
grep -q mipkit- "$dir/err.txt" && bad "stdin-truncated: the temporary's name in the message" || ok
[ -z "$(ls -A "$dir/tmp")" ] && [ ! -e "$dir/s.png" ] && ok || bad "stdin: left $(ls -A "$dir/tmp") or s.png"
check compare-output 2 '^resample: --compare measures the methods and writes no image: drop -o' -- "$good" -o "$dir/compare-out.png" --compare --scale 0.5
[ -e "$dir/compare-out.png" ] && bad "compare-output wrote a file" || ok
check threads-negative 2 "^resample: --threads: '-1' is not 0 \(all cores\) or more \(see resample --help\)$" -- "$good" -o "$dir/c.png" --scale 0.5 --threads -1
check unwritable 1 "^resample: $dir/no/dir/x.png: " -- "$good" -o "$dir/no/dir/x.png" --scale 0.5
[ -e "$dir/x.png" ] && bad "x.png written by a failed job" || ok
ls -a "$dir" | grep -q '\.mipkit-.*\.tmp$' && bad "temporary left" || ok
echo keep >"$dir/keep.png"
check keeps-existing 1 '' -- "$dir/trunc.png" -o "$dir/keep.png" --scale 0.5
[ "$(cat "$dir/keep.png")" = keep ] && ok || bad "existing output clobbered"
# The memory cap: a 1.2 MB PNG claiming 20000x20000 RGB (4.5 GiB at float) is
# refused from its header, naming both sizes and how to raise the cap; a file
# exactly at the cap (500x500x3x4 bytes) passes and one byte less refuses it.
make_bomb "$dir/bomb.png" 20000 20000
raise='\(raise it with --max-memory or MIPKIT_MAX_MEMORY\)$'
echo keep >"$dir/keep-bomb.png"
check bomb-capped 1 "^resample: $dir/bomb.png: 20000x20000 with 3 channels is 4\.5 GiB at float, more than the memory cap of 1 GiB $raise" -- "$dir/bomb.png" -o "$dir/keep-bomb.png" --max-memory 1G --scale 0.01
[ "$(cat "$dir/keep-bomb.png")" = keep ] && ok || bad "existing output clobbered by a capped input"
MIPKIT_MAX_MEMORY=2GiB check bomb-capped-env 1 "more than the memory cap of 2 GiB $raise" -- "$dir/bomb.png" -o "$dir/bomb-out.png" --scale 0.01
[ -e "$dir/bomb-out.png" ] && bad "output written by a capped input" || ok
MIPKIT_MAX_MEMORY=lots check cap-env-not-a-size 2 "^resample: MIPKIT_MAX_MEMORY: not a size: 'lots'" -- "$good" -o "$dir/cap.png" --scale 0.5
check cap-not-a-size 2 "not a size: '12x'" -- "$good" -o "$dir/cap.png" --max-memory 12x --scale 0.5
check cap-exact 0 '' -- "$good" -o "$dir/cap.png" --max-memory 3000000 --scale 0.5
check cap-one-less 1 "is 3000000 bytes at float, more than the memory cap of 2999999 bytes $raise" -- "$good" -o "$dir/cap2.png" --max-memory 2999999 --scale 0.5
check output-capped 1 "^resample: $dir/huge.png: 100000x100000 with 3 channels is 112 GiB at float, more than the memory cap of 1 GiB $raise" -- "$good" -o "$dir/huge.png" --size 100000x100000 --max-memory 1G
[ -e "$dir/huge.png" ] && bad "huge.png written" || ok

finish
