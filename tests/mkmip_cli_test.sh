#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# mkmip's command line as a user meets it: exit status, the one-line error on
# stderr, nothing on stdout for errors, no output file after a failure, an
# existing output left untouched, byte-identical output for any thread count.
# Usage: cli_test.sh MKMIP DATA_DIR SCRATCH_DIR
set -u
mkmip=$1 data=$2 dir=$3
tool=$mkmip
. "$(dirname "$0")/cli_lib.sh"
rm -rf "$dir" && mkdir -p "$dir"
absent() {  # absent NAME FILE: no output and no temporary left
  if [ -e "$2" ] || ls -a "$(dirname "$2")" | grep -q '\.mipkit-.*\.tmp$'; then
    bad "$1: $2 or a temporary file was left behind"
  else
    ok
  fi
}

good=$data/photo_500.png
out=$dir/t.tx

# Usage errors: exit 2.
check no-arguments 2 '^mkmip: ' --
check no-output 2 '^mkmip: .*output' -- "$good"
check unknown-option 2 '^mkmip: .*--bogus' -- "$good" -o "$out" --bogus
check unknown-filter 2 "^mkmip: .*unknown filter 'sinc'.*lanczos3" -- "$good" -o "$out" --filter sinc
check unknown-wrap 2 "^mkmip: .*unknown wrap mode 'repeat'" -- "$good" -o "$out" --wrap repeat
check unknown-type 2 "^mkmip: .*unknown data type 'int7'" -- "$good" -o "$out" -d int7
check bad-tile 2 '^mkmip: .*tile' -- "$good" -o "$out" --tile 60 64
check bad-threads 2 "^mkmip: --threads: '-3' is not 0 \(all cores\) or more \(see mkmip --help\)$" -- "$good" -o "$out" --threads -3
check bad-tile-zero 2 "^mkmip: --tile: '0' is not a positive number" -- "$good" -o "$out" --tile 0 64
check passwd-colorconfig 1 "^mkmip: /etc/passwd: not a usable OCIO config: not YAML with an ocio_profile_version$" -- "$good" -o "$out" --colorconfig /etc/passwd
check unknown-colorspace 2 "^mkmip: unknown colour space 'zz' \(srgb, linear, raw, or one of the built-in OCIO config's: .*ACEScg" -- "$good" -o "$out" --colorspace zz
check near-colorspace 2 "\(did you mean 'ACEScg'\?\)$" -- "$good" -o "$out" --colorspace ACEScgg
check near-option 2 "^mkmip: .*--normal-maps \(did you mean --normal-map\?\)" -- "$good" -o "$out" --normal-maps
check near-filter 2 "unknown filter 'lanczoz3'.*\(did you mean 'lanczos3'\?\)" -- "$good" -o "$out" --filter lanczoz3
check unknown-compression 2 "^mkmip: .*no compression 'piz'" -- "$good" -o "$out" --compression piz
check unknown-extension 2 '^mkmip: .*out.jpg: unknown output format' -- "$good" -o "$dir/out.jpg"
check exr-uint8 2 '^mkmip: .*cannot store uint8' -- "$good" -o "$dir/t.exr" -d uint8
# GPU blocks: options that do not apply are usage errors; a texture a format
# cannot hold fails the job, in one line, with nothing written.
check block-format-tx 2 "^mkmip: --block-format is for block-compressed outputs \(.dds, .ktx2\), not $dir/t.tx$" -- "$good" -o "$dir/t.tx" --block-format bc1
check block-format-unknown 2 "^mkmip: --block-format: unknown block format 'bc9'" -- "$good" -o "$dir/t.dds" --block-format bc9
check block-format-not-encoded 2 "^mkmip: --block-format: 'bc2' is not one mipkit encodes \(bc1, bc3, bc4, bc5, bc6h, bc7, astc4x4, astc8x8\)" -- "$good" -o "$dir/t.dds" --block-format bc2
check block-quality-bad 2 "^mkmip: --block-quality: '101' is neither 0 to 100 nor fastest, fast, normal or best" -- "$good" -o "$dir/t.dds" --block-quality 101
check dds-half 2 '^mkmip: .*t.dds: bc1 blocks cannot hold half values \(uint8; half for bc6h\)$' -- "$good" -o "$dir/t.dds" -d half --block-format bc1
check dds-float 2 "^mkmip: .*t.dds: dds's blocks cannot hold float values \(uint8; half for bc6h\)$" -- "$good" -o "$dir/t.dds" -d float
check bc6h-uint8 2 '^mkmip: .*t.dds: bc6h blocks cannot hold uint8 values \(uint8; half for bc6h\)$' -- "$good" -o "$dir/t.dds" -d uint8 --block-format bc6h
check bc6h-of-rgba 1 "^mkmip: $dir/t.dds: bc6h keeps no alpha, and this texture has one \(--opaque-detect drops an opaque one\)$" -- "$data/cutout_301x203.png" -o "$dir/t.dds" --block-format bc6h
check dds-zstd 2 "^mkmip: .*dds has no compression 'zstd' \(none\)$" -- "$good" -o "$dir/t.dds" --compression zstd
check dds-update 2 '^mkmip: --update: .*t.dds: DDS has no place to record the hash' -- "$good" -o "$dir/t.dds" -u
check bc4-of-rgb 1 "^mkmip: $dir/t.dds: bc4 stores one channel; this texture has 3$" -- "$good" -o "$dir/t.dds" --block-format bc4
[ -e "$dir/t.dds" ] && bad "a refused block texture left a file" || ok
check ktx2-default 0 '' -- "$good" -o "$dir/t.ktx2" --compression zstd
absent usage-errors "$out"

# Failed jobs: exit 1, "mkmip: FILE: what went wrong".
check missing-input 1 "^mkmip: $dir/nope.png: no such file" -- "$dir/nope.png" -o "$out"
check directory-input 1 "^mkmip: $dir: is a directory" -- "$dir" -o "$out"
: >"$dir/empty.png"
check empty-input 1 "^mkmip: $dir/empty.png: file is empty" -- "$dir/empty.png" -o "$out"
head -c 3000 "$good" >"$dir/truncated.png"
check truncated-input 1 "^mkmip: $dir/truncated.png: " -- "$dir/truncated.png" -o "$out"
head -c 20000 /dev/urandom >"$dir/noise.png"
check corrupt-input 1 "^mkmip: $dir/noise.png: " -- "$dir/noise.png" -o "$out"
# Root may read any file, so as root (CI) the job runs as nobody instead, from
# a directory of its own that nobody can reach wherever the build tree lives
# (a clone in a mode-0700 directory): the tool, its input and an output
# directory nobody may write to.
if [ "$(id -u)" = 0 ]; then
  box=$(mktemp -d /tmp/mkmip-nobody.XXXXXX) && chmod 755 "$box"
  trap 'rm -rf "$box"' EXIT
  cp "$mkmip" "$box/mkmip" && cp "$good" "$box/unreadable.png" && chmod 000 "$box/unreadable.png"
  cp "$good" "$box/good.png" && chmod 644 "$box/good.png"
  mkdir -m 700 "$box/private"
  printf '#!/bin/sh\nexec setpriv --reuid=65534 --regid=65534 --clear-groups "%s" "$@"\n' "$box/mkmip" >"$box/as_nobody"
  chmod 755 "$box/as_nobody"
  mkdir -m 777 "$box/out"
  tool=$box/as_nobody check unreadable-input 1 "^mkmip: $box/unreadable.png: cannot open" -- "$box/unreadable.png" -o "$box/out/t.tx"
  tool=$box/as_nobody check unwritable-dir 1 "^mkmip: $box/private/x.tx: cannot write: permission denied$" -- "$box/good.png" -o "$box/private/x.tx"
  tool=$box/as_nobody check unwritable-parent 1 "^mkmip: $box/new/x.tx: cannot create the directory $box/new: permission denied$" -- "$box/good.png" -o "$box/new/x.tx"
  tool=$box/as_nobody check unwritable-update 1 "^mkmip: $box/private/x.tx: cannot write: permission denied$" -- "$box/good.png" -o "$box/private/x.tx" -u
else
  cp "$good" "$dir/unreadable.png" && chmod 000 "$dir/unreadable.png"
  check unreadable-input 1 "^mkmip: $dir/unreadable.png: cannot open" -- "$dir/unreadable.png" -o "$out"
fi
# One output's directory is made as a batch's is, parents too; a file in the
# way is one line naming the output.
check new-output-dir 0 '' -- "$good" -o "$dir/deep/a/b/rock.tx"
[ -f "$dir/deep/a/b/rock.tx" ] && ok || bad "new-output-dir: no $dir/deep/a/b/rock.tx"
echo file >"$dir/plain"
check output-under-file 1 "^mkmip: $dir/plain/t.tx: cannot write: $dir/plain is not a directory$" -- "$good" -o "$dir/plain/t.tx"
check bad-colorconfig 1 "^mkmip: $dir/noise.png: not a usable OCIO config" -- "$good" -o "$out" --colorconfig "$dir/noise.png"
absent failed-jobs "$out"

# An existing output survives a failed job untouched.
echo precious >"$out"
check keeps-existing 1 "^mkmip: " -- "$dir/truncated.png" -o "$out"
if [ "$(cat "$out")" = precious ]; then ok; else bad "keeps-existing: output clobbered"; fi
rm -f "$out"

# Success, and what -v says.
check verbose 0 "^mkmip: wrote $out: 500x500, 9 levels, 3 channels, uint8, srgb, box filter" -- "$good" -o "$out" -v --threads 1
check help 0 '' -- --help
stdout_has help-filters 'lanczos3 \(radius 3\)' 
check version 0 '' -- --version
stdout_has version-text '^mkmip \(mipkit\) [0-9]+\.[0-9]+\.[0-9]+$' 

# Byte-identical for any thread count, for both formats.
for ext in tx exr; do
  "$mkmip" "$data/cutout_301x203.png" -o "$dir/a.$ext" --threads 1 --filter lanczos3 &&
  "$mkmip" "$data/cutout_301x203.png" -o "$dir/b.$ext" --threads 2 --filter lanczos3 &&
  "$mkmip" "$data/cutout_301x203.png" -o "$dir/c.$ext" --threads 0 --filter lanczos3
  if cmp -s "$dir/a.$ext" "$dir/b.$ext" && cmp -s "$dir/a.$ext" "$dir/c.$ext"; then
    ok
  else
    bad "deterministic-$ext: outputs differ between thread counts"
  fi
done

# Update mode: decided by the recorded hash, never by file times.
cp "$good" "$dir/u.png"
"$mkmip" "$dir/u.png" -o "$dir/u.tx" -u
check update-same 0 "^mkmip: $dir/u.tx: up to date$" -- "$dir/u.png" -o "$dir/u.tx" -u -v
touch "$dir/u.png"
check update-touched 0 "up to date" -- "$dir/u.png" -o "$dir/u.tx" -u -v
[ "$(stat -c %y "$dir/u.tx")" = "$(stat -c %y "$dir/u.png")" ] && ok || bad "update: a skipped output did not take its input's time"
touch -d '2001-01-01' "$dir/u.tx"; touch -d '2000-01-01' "$dir/u.png"
check update-keep-mtime 0 "up to date" -- "$dir/u.png" -o "$dir/u.tx" -u -v --keep-mtime
[ "$(stat -c %Y "$dir/u.tx")" = "$(date -d 2001-01-01 +%s)" ] && ok || bad "update: a newer output's time was changed"
touch "$dir/u.png"
check update-keep-mtime-older 0 "up to date" -- "$dir/u.png" -o "$dir/u.tx" -u -v --keep-mtime
[ "$(stat -c %Y "$dir/u.tx")" = "$(date -d 2001-01-01 +%s)" ] && ok || bad "update --keep-mtime: the time was changed"
check update-option 0 "^mkmip: wrote $dir/u.tx" -- "$dir/u.png" -o "$dir/u.tx" -u -v --filter mitchell
check update-option-same 0 "up to date" -- "$dir/u.png" -o "$dir/u.tx" -u -v --filter mitchell
# One pixel changed, the time stamp put back: rebuilt.
touch -r "$dir/u.png" "$dir/stamp"
oiiotool "$dir/u.png" --fill:color=1,0,0 1x1+7+7 -o "$dir/u2.png" && mv "$dir/u2.png" "$dir/u.png" && touch -r "$dir/stamp" "$dir/u.png"
check update-pixel 0 "^mkmip: wrote $dir/u.tx" -- "$dir/u.png" -o "$dir/u.tx" -u -v --filter mitchell
before=$(stat -c %Y.%N "$dir/u.tx" 2>/dev/null; md5sum <"$dir/u.tx")
"$mkmip" "$dir/u.png" -o "$dir/u.tx" -u --filter mitchell
[ "$before" = "$(stat -c %Y.%N "$dir/u.tx" 2>/dev/null; md5sum <"$dir/u.tx")" ] && ok || bad "update rewrote an up-to-date output"

# Build systems after a touch of an unchanged source: make runs mkmip once,
# which brings the output's time level with its input, then nothing; ninja
# with restat = 1 and --keep-mtime runs mkmip and prunes what depends on it.
if command -v make >/dev/null && command -v ninja >/dev/null; then
  b=$dir/build_systems && mkdir -p "$b/src" && cp "$good" "$b/src/a.png"
  printf 'all: build/a.tx\nbuild/%%.tx: src/%%.png\n\t%s $< -o $@ -u --depfile $@.d\n-include $(wildcard build/*.tx.d)\n' "$(readlink -f "$mkmip")" >"$b/Makefile"
  mkdir -p "$b/build" && make -s -C "$b" >/dev/null && sum=$(md5sum <"$b/build/a.tx")
  sleep 0.01; touch "$b/src/a.png"
  make -s -C "$b" >/dev/null
  if make -q -C "$b"; then ok; else bad "make: a second run after touch runs mkmip again"; fi
  [ "$sum" = "$(md5sum <"$b/build/a.tx")" ] && ok || bad "make: the up-to-date output's bytes changed"
  cat >"$b/build.ninja" <<NINJA
rule mkmip
  command = $(readlink -f "$mkmip") \$in -o \$out -u --keep-mtime --depfile \$out.d
  depfile = \$out.d
  deps = gcc
  restat = 1
rule copy
  command = cp \$in \$out
build nbuild/a.tx: mkmip src/a.png
build nbuild/a.copy: copy nbuild/a.tx
NINJA
  mkdir -p "$b/nbuild" && ninja -C "$b" >/dev/null
  sleep 0.01; touch "$b/src/a.png"
  ninja -C "$b" -v >"$b/ninja.txt"
  if grep -q -- '-u --keep-mtime' "$b/ninja.txt" && ! grep -q '^\[.*cp ' "$b/ninja.txt"; then ok; else bad "ninja: restat did not prune the copy"; cat "$b/ninja.txt"; fi
  ninja -C "$b" | grep -q 'no work to do' && ok || bad "ninja: a third run still had work"
fi

# Dependency file.
check depfile 0 '' -- "$good" -o "$dir/d.tx" --depfile "$dir/d.d"
[ "$(cat "$dir/d.d")" = "$dir/d.tx: $good" ] && ok || bad "depfile: $(cat "$dir/d.d")"

check depfile-ocio 0 '' -- "$good" -o "$dir/g.tx" --colorconfig "$data/ocio/config.ocio" --colorspace gamma22 --depfile "$dir/g.d"
[ "$(cat "$dir/g.d")" = "$dir/g.tx: $good $data/ocio/config.ocio" ] && ok || bad "depfile with OCIO config: $(cat "$dir/g.d")"

# Batch into a directory: a bad input fails the run, the others are written.
mkdir -p "$dir/out"
cp "$good" "$dir/b1.png"; cp "$data/cutout_301x203.png" "$dir/b2.png"
check batch 1 "^mkmip: $dir/nope.png: no such file" -- "$dir/b1.png" "$dir/nope.png" "$dir/b2.png" -o "$dir/out/"
[ -f "$dir/out/b1.tx" ] && [ -f "$dir/out/b2.tx" ] && [ ! -e "$dir/out/nope.tx" ] && ok || bad "batch outputs: $(ls "$dir/out")"
"$mkmip" "$dir/b1.png" -o "$dir/solo.tx" --threads 1
cmp -s "$dir/solo.tx" "$dir/out/b1.tx" && ok || bad "batch output differs from a single job's"
check batch-exr 0 '' -- "$dir/b1.png" "$dir/b2.png" -o "$dir/out" --format exr
[ -f "$dir/out/b1.exr" ] && [ -f "$dir/out/b2.exr" ] && ok || bad "batch --format exr"
# A batch's directory is made when it is missing, parents too, once every job
# is valid; a file in its place is a usage error.
check batch-new-dir 0 '' -- "$dir/b1.png" "$dir/b2.png" -o "$dir/made/sub/"
cmp -s "$dir/out/b1.tx" "$dir/made/sub/b1.tx" && [ -f "$dir/made/sub/b2.tx" ] && ok || bad "batch into a new directory"
check batch-new-dir-no-slash 0 '' -- "$dir/b1.png" "$dir/b2.png" -o "$dir/made2"
[ -f "$dir/made2/b1.tx" ] && ok || bad "several inputs into a new directory without a slash"
check batch-clash-no-dir 2 'two inputs would write the same output' -- "$dir/b1.png" "$dir/b1.png" -o "$dir/never/"
[ -e "$dir/never" ] && bad "a usage error made the directory" || ok
echo file >"$dir/afile"
check batch-not-dir 2 'afile: not a directory' -- "$dir/b1.png" "$dir/b2.png" -o "$dir/afile"
check batch-cannot-create 1 'afile/sub/: cannot create the directory' -- "$dir/b1.png" "$dir/b2.png" -o "$dir/afile/sub/"
check batch-clash 2 'two inputs would write the same output' -- "$dir/b1.png" "$dir/b1.png" -o "$dir/out/"
check format-single 2 '^mkmip: --format names batch outputs' -- "$good" -o "$dir/x.tx" --format exr
check relative-single 2 '^mkmip: --relative-to names batch outputs' -- "$good" -o "$dir/x.tx" --relative-to "$dir"
# A source tree mirrored: two inputs of one base name in different folders.
mkdir -p "$dir/tree/a" "$dir/tree/b/c" && cp "$good" "$dir/tree/a/same.png" && cp "$data/cutout_301x203.png" "$dir/tree/b/c/same.png"
check batch-clash-base-name 2 'two inputs would write the same output' -- "$dir/tree/a/same.png" "$dir/tree/b/c/same.png" -o "$dir/mirror/"
check relative-to 0 '' -- "$dir/tree/a/same.png" "$dir/tree/b/c/same.png" -o "$dir/mirror/" --relative-to "$dir/tree"
cmp -s "$dir/mirror/a/same.tx" "$dir/solo.tx" && [ -f "$dir/mirror/b/c/same.tx" ] && ok || bad "relative-to: $(find "$dir/mirror")"
check relative-outside 2 "^mkmip: $good: not under --relative-to $dir/tree$" -- "$good" "$dir/tree/a/same.png" -o "$dir/mirror2/" --relative-to "$dir/tree"

# JSON on stdout, messages on stderr.
"$mkmip" "$dir/b1.png" "$dir/nope.png" -o "$dir/out/" --json >"$dir/j.json" 2>"$dir/j.err"
if python3 - "$dir/j.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["failed"] == 1
good, badf = j["files"]
for k in ["input", "output", "levels", "data_type", "colorspace", "filter", "hash", "skipped", "seconds",
          "peak_memory_bytes", "clamped", "nonfinite"]:
    assert k in good, k
assert good["levels"][0] == [500, 500] and good["levels"][-1] == [1, 1]
assert set(good["seconds"]) == {"read", "filter", "write"}
assert len(good["hash"]) == 32 and good["skipped"] is False
assert "error" in badf
PY
then ok; else bad "json document"; cat "$dir/j.json"; fi
grep -q 'no such file' "$dir/j.err" && ok || bad "json run: error not on stderr"

# NaN policy from the command line; no progress line when stderr is not a terminal.
oiiotool --pattern constant:color=0.5,0.5,0.5 8x8 3 -d float -o "$dir/f.exr"
check nan-none 0 '' -- "$dir/f.exr" -o "$dir/f.tx" --nan error
grep -q $'\r' "$dir/err.txt" && bad "progress line written to a non-terminal" || ok
check bad-nan 2 "unknown NaN policy 'zero'" -- "$dir/f.exr" -o "$dir/f.tx" --nan zero
check bad-coverage 2 "^mkmip: --alpha-coverage: '2' is not a threshold in \(0, 1\]" -- "$dir/f.exr" -o "$dir/f.tx" --alpha-coverage 2
check zero-coverage 2 "^mkmip: --alpha-coverage: '0' is not a threshold in \(0, 1\]" -- "$dir/f.exr" -o "$dir/f.tx" --alpha-coverage 0
check normal-colorspace 2 'normal-map' -- "$good" -o "$dir/f.tx" --normal-map --colorspace srgb
# Bump slopes with maketx's spellings; an integer type cannot hold slopes.
check bumpslopes 0 '' -- "$good" -o "$dir/b.exr" --bumpslopes --bumpformat height --uvslopes_scale 256
[ "$(iinfo -v "$dir/b.exr" | grep -c 'b0_h, b1_dhds, b2_dhdt, b3_dhds2, b4_dhdt2, b5_dh2dsdt')" -ge 1 ] && ok || bad "bumpslopes: not the six channels by name"
check bumpslopes-uint8 2 '^mkmip: --bumpslopes makes six channels of its own: not with --data-type$' -- "$good" -o "$dir/b.tx" --bumpslopes -d uint8
check envlatl 0 '' -- "$good" -o "$dir/env.exr" --envlatl --filter lanczos3
[ "$(iinfo -v "$dir/env.exr" | grep -c 'textureformat: "LatLong Environment"\|wrapmodes: "periodic,clamp"')" = 2 ] && ok || bad "envlatl: not a LatLong Environment wrapping periodic,clamp"
check envlatl-wrap 2 '^mkmip: --envlatl wraps periodic,clamp \(longitude goes round, latitude ends at the poles\): t cannot wrap mirror$' -- "$good" -o "$dir/env.tx" --envlatl --twrap mirror
check hicomp 0 '' -- "$good" -o "$dir/hicomp.tx" --hicomp --filter lanczos3
mkdir -p "$dir/udim"
oiiotool "$good" --resize 64x32 --cut 32x32+0+0 -o "$dir/udim/t.1001.png" && oiiotool "$good" --resize 64x32 --cut 32x32+32+0 -o "$dir/udim/t.1002.png"
check udim-pattern 0 '' -- "$dir/udim/t.<UDIM>.png" -o "$dir/udim/out/" --filter lanczos3
[ -f "$dir/udim/out/t.1001.tx" ] && [ -f "$dir/udim/out/t.1002.tx" ] && ok || bad "udim: not NAME.1001.tx and NAME.1002.tx"
check udim-list 0 '' -- --udim "$dir/udim/t.1001.png" "$dir/udim/t.1002.png" -o "$dir/udim/o2/u.<UDIM>.exr" --filter lanczos3
[ -f "$dir/udim/o2/u.1001.exr" ] && [ -f "$dir/udim/o2/u.1002.exr" ] && ok || bad "udim: -o u.<UDIM>.exr not substituted"
check udim-no-number 2 '^mkmip: .*photo_500.png: no UDIM number \(1001..9999 between dots, dashes or underscores\) in its name$' -- --udim "$good" -o "$dir/udim/o3/"
check udim-envlatl 2 '^mkmip: a UDIM set is filtered as one surface, its tiles alike: not with --envlatl$' -- "$dir/udim/t.<UDIM>.png" -o "$dir/udim/o3/" --envlatl
check udim-none 1 '^mkmip: .*/none.<UDIM>.png: no file matches \(the tiles. names have 1001..9999 in place of <UDIM>\)$' -- "$dir/udim/none.<UDIM>.png" -o "$dir/udim/o3/"
oiiotool "$good" --resize 16x32 -o "$dir/udim/t.1003.png"
check udim-sizes 1 '^mkmip: .*t.1003.png: the tiles of a UDIM set must have one size and channel layout: 16x32x3, where .*t.1001.png is 32x32x3$' -- "$dir/udim/t.<UDIM>.png" -o "$dir/udim/o4/"
[ ! -e "$dir/udim/o4/t.1001.tx" ] && ok || bad "udim: a failed set wrote a tile"
check maketx-spellings 0 '' -- "$good" -o "$dir/mx.tx" --constant-color-detect --checknan --fixnan box3 --oiio --noresize --uvslopes_scale 0
check maketx-not-taken 2 '^mkmip: --separate: mkmip writes contiguous tiles only \(every reader takes them\) \(see mkmip --help\)$' -- "$good" -o "$dir/mx.tx" --separate
check maketx-not-taken-values 2 '^mkmip: --fovcot: mkmip writes no fovcot' -- "$good" -o "$dir/mx.tx" --fovcot 1.5
check attrib-tiff 2 'TIFF has no place for .studio' -- "$good" -o "$dir/mx.tx" --attrib studio x
check sharpen-resize 0 '' -- "$good" -o "$dir/sr.exr" --sharpen 0.5 --resize --nchannels 2 --chnames a,b --attrib Artist me --sattrib note "two words"
iinfo -v "$dir/sr.exr" | grep -q 'note: "two words"' && iinfo "$dir/sr.exr" | grep -q '512 x  512, 2 channel' && ok || bad "sharpen-resize: not 512x512 with 2 channels and the note"
oiiotool "$good" --resize 250x250 -o "$dir/level1.png"
check mipimage 0 '' -- "$good" -o "$dir/mi.tx" --mipimage "$dir/level1.png"
check mipimage-size 1 "^mkmip: $dir/level1.png: level 2 must be 125x125 with 3 channels, it is 250x250 with 3$" -- "$good" -o "$dir/mi2.tx" --mipimage "$dir/level1.png" --mipimage "$dir/level1.png"
check lightprobe-normals 2 '^mkmip: --lightprobe makes an environment of colour: not with --normal-map$' -- "$good" -o "$dir/env.tx" --lightprobe --normal-map

# Names in any case: the same bytes as the canonical spelling.
"$mkmip" "$good" -o "$dir/n1.tx" --filter lanczos3 --wrap periodic --colorspace srgb
check names-any-case 0 '' -- "$good" -o "$dir/n2.tx" --filter Lanczos3 --wrap Periodic --colorspace sRGB
cmp -s "$dir/n1.tx" "$dir/n2.tx" && ok || bad "names-any-case: Lanczos3/Periodic/sRGB gave other bytes"
check linear-name 0 '' -- "$dir/f.exr" -o "$dir/n3.exr" --colorspace Linear

# What a renderer reads: oiio:SHA-1 (40 hex digits, the same for the same
# pixels and options from another path, another for another filter), the
# colour space in every format (ACEScg too), Software with the version.
if command -v iinfo >/dev/null; then
  sha() { iinfo -v "$1" | sed -n 's/^ *oiio:SHA-1: "\([0-9A-F]*\)"$/\1/p'; }
  cp "$good" "$dir/elsewhere.png"
  "$mkmip" "$dir/elsewhere.png" -o "$dir/n4.tx" --filter lanczos3 --wrap periodic
  "$mkmip" "$good" -o "$dir/n5.tx" --filter mitchell --wrap periodic
  s1=$(sha "$dir/n1.tx") s4=$(sha "$dir/n4.tx") s5=$(sha "$dir/n5.tx")
  [[ $s1 =~ ^[0-9A-F]{40}$ ]] && [ "$s1" = "$s4" ] && [ "$s1" != "$s5" ] && ok || bad "oiio:SHA-1: '$s1' '$s4' '$s5'"
  "$mkmip" "$good" -o "$dir/n6.exr" --filter lanczos3 --wrap periodic
  [[ $(sha "$dir/n6.exr") =~ ^[0-9A-F]{40}$ ]] && [ "$(sha "$dir/n6.exr")" != "$s1" ] && ok || bad "oiio:SHA-1 in OpenEXR"
  iinfo -v "$dir/n1.tx" | grep -q '^ *Software: "maketx-compatible mipkit [0-9.]*"$' && ok || bad "Software tag"
  iinfo -v "$dir/n6.exr" | grep -q '^ *Software: "maketx-compatible mipkit [0-9.]*"$' && ok || bad "Software in OpenEXR"
  "$mkmip" "$good" -o "$dir/n7.tx" --colorspace acescg
  iinfo -v "$dir/n7.tx" | grep -q 'oiio:ColorSpace=ACEScg' && ok || bad "oiio:ColorSpace ACEScg in TIFF"
  "$mkmip" "$good" -o "$dir/n7.exr" --colorspace acescg
  iinfo -v "$dir/n7.exr" | grep -q 'oiio:ColorSpace: "ACEScg"' && ok || bad "oiio:ColorSpace ACEScg in OpenEXR"
  oiiotool --pattern constant:color=0.5,0.25,0.5 8x8 3 -d uint8 -o "$dir/k.png"
  "$mkmip" "$dir/k.png" -o "$dir/k.tx" --constant-detect
  iinfo -v "$dir/k.tx" | grep -q 'oiio:ConstantColor: ' && ok || bad "OpenImageIO drops oiio:ConstantColor"
fi

# Time stamps: none by default, SOURCE_DATE_EPOCH when set; no paths recorded.
if command -v iinfo >/dev/null; then
  iinfo -v "$dir/d.tx" | grep -q DateTime && bad "a DateTime was written" || ok
  SOURCE_DATE_EPOCH=86400 "$mkmip" "$good" -o "$dir/e.tx"
  iinfo -v "$dir/e.tx" | grep -q 'DateTime: "1970:01:02 00:00:00"' && ok || bad "SOURCE_DATE_EPOCH not used"
  iinfo -v "$dir/d.tx" | tail -n +2 | grep -qF "$dir" && bad "a path was recorded in the file" || ok
  iinfo -v "$dir/d.tx" | grep -q 'mipkit:hash=[0-9a-f]\{32\}' && ok || bad "mipkit:hash not recorded"
fi

# A progress line on a terminal for work over a second (script gives a terminal):
# about 2 s of work on one thread here (the 4096^2 input used before now takes
# barely more than the one second the line waits for).
if command -v script >/dev/null && command -v oiiotool >/dev/null; then
  oiiotool --pattern noise:type=uniform 6144x6144 3 -d uint8 -o "$dir/slow.tif"
  script -qec "$mkmip $dir/slow.tif -o $dir/slow.tx --filter kaiser --threads 1" /dev/null >"$dir/tty.txt" 2>&1
  grep -q 'mkmip: .*%' "$dir/tty.txt" && ok || bad "no progress line on a terminal"
  script -qec "$mkmip $dir/slow.tif -o $dir/slow.tx --filter kaiser --threads 1 -q" /dev/null >"$dir/tty.txt" 2>&1
  grep -q 'mkmip: .*%' "$dir/tty.txt" && bad "progress line despite -q" || ok
  # The same input, large enough to stream, is read as the pass needs its
  # strips: with its middle strips damaged, the job fails there, in one line,
  # leaving no output and an existing one as it was.
  cp "$dir/slow.tif" "$dir/damaged.tif"
  head -c 200000 /dev/zero | dd of="$dir/damaged.tif" bs=4096 seek=$(( $(stat -c %s "$dir/slow.tif") / 8192 )) conv=notrunc status=none
  check damaged-strip 1 "^mkmip: $dir/damaged.tif: strip [0-9]+ \\(rows [0-9]+-[0-9]+\\) does not decode" -- "$dir/damaged.tif" -o "$dir/damaged.tx"
  absent damaged-strip "$dir/damaged.tx"
  echo keep >"$dir/keep.tx"
  check damaged-keeps-existing 1 '' -- "$dir/damaged.tif" -o "$dir/keep.tx"
  [ "$(cat "$dir/keep.tx")" = keep ] && ok || bad "existing output clobbered by a damaged input"
fi

# OpenImageIO's own tools read the result as a MIP-mapped texture (when installed).
if command -v iinfo >/dev/null; then
  if iinfo -v "$out" | grep -q 'MIP-map levels: 500x500 250x250 125x125 62x62 31x31 15x15 7x7 3x3 1x1'; then
    ok
  else
    bad "iinfo levels"; iinfo -v "$out"
  fi
fi

# The memory cap: a 1.2 MB PNG claiming 20000x20000 RGB (4.5 GiB at float) is
# refused from its header, naming both sizes and how to raise the cap; a file
# exactly at the cap (500x500x3x4 bytes) passes and one byte less refuses it.
make_bomb "$dir/bomb.png" 20000 20000
raise='\(raise it with --max-memory or MIPKIT_MAX_MEMORY\)$'
echo keep >"$dir/keep-bomb.tx"
check bomb-capped 1 "^mkmip: $dir/bomb.png: 20000x20000 with 3 channels is 4\.5 GiB at float, more than the memory cap of 1 GiB $raise" -- "$dir/bomb.png" -o "$dir/keep-bomb.tx" --max-memory 1G
[ "$(cat "$dir/keep-bomb.tx")" = keep ] && ok || bad "existing output clobbered by a capped input"
MIPKIT_MAX_MEMORY=2GiB check bomb-capped-env 1 "more than the memory cap of 2 GiB $raise" -- "$dir/bomb.png" -o "$dir/bomb.tx"
[ -e "$dir/bomb.tx" ] && bad "output written by a capped input" || ok
MIPKIT_MAX_MEMORY=lots check cap-env-not-a-size 2 "^mkmip: MIPKIT_MAX_MEMORY: not a size: 'lots'" -- "$good" -o "$dir/cap.tx"
check cap-not-a-size 2 "not a size: '12x'" -- "$good" -o "$dir/cap.tx" --max-memory 12x
check cap-exact 0 '' -- "$good" -o "$dir/cap.tx" --max-memory 3000000
check cap-one-less 1 "is 3000000 bytes at float, more than the memory cap of 2999999 bytes $raise" -- "$good" -o "$dir/cap2.tx" --max-memory 2999999

finish
