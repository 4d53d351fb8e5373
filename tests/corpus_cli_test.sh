#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# The error contract on hostile files: every committed fuzz corpus and
# regression file (tests/fuzz/) through every tool that reads such a file
# (mkmip and resample convert it, mipmem reads its header, texstrip renders
# it; the JSON corpus goes to mipmem --touched). Each run either succeeds or
# exits 1 with exactly one line "tool: FILE: ..." on stderr and nothing on
# stdout, leaves an existing output as it was and no temporary file behind;
# no run exits 2 (a file is never a usage error), crashes or is killed.
# Usage: corpus_cli_test.sh FUZZ_DIR SCRATCH_DIR MKMIP RESAMPLE MIPMEM TEXSTRIP
set -u
fuzz=$1 dir=$2
export MKMIP=$3 RESAMPLE=$4 MIPMEM=$5 TEXSTRIP=$6
rm -rf "$dir" && mkdir -p "$dir"

# one TOOL FILE N: run one tool on one file in its own directory, print
# nothing when the contract holds, else one FAIL line.
one() {
  local tool=$1 f=$2 d="$dir/$3" exe out args status lines
  mkdir -p "$d"
  case $tool in
    mkmip) exe=$MKMIP out=$d/out.tx; args=("$f" -o "$out" --threads 1) ;;
    resample) exe=$RESAMPLE out=$d/out.png; args=("$f" -o "$out" --size 16x16 --threads 1) ;;
    texstrip) exe=$TEXSTRIP out=$d/out.png
      args=("$f" -o "$out" --size 32x8 --methods point,trilinear --reference-spp 1 -q --threads 1) ;;
    mipmem) exe=$MIPMEM out=; args=("$f") ;;
    touched) exe=$MIPMEM out=; args=(--touched "$f"); tool=mipmem ;;
  esac
  [ -n "$out" ] && echo keep >"$out"
  timeout 60 "$exe" "${args[@]}" >"$d/stdout" 2>"$d/stderr"
  status=$?
  lines=$(wc -l <"$d/stderr")
  case $status in
    0) ;;
    1)
      if [ "$lines" != 1 ] || ! grep -q "^$tool: $f: ." "$d/stderr"; then
        echo "FAIL $tool $f: exit 1 with $lines line(s): $(head -c 300 "$d/stderr" | tr '\n' '|')"
      elif [ -s "$d/stdout" ]; then
        echo "FAIL $tool $f: exit 1 with output on stdout"
      elif [ -n "$out" ] && [ "$(cat "$out")" != keep ]; then
        echo "FAIL $tool $f: a failed run replaced the existing output"
      fi ;;
    *) echo "FAIL $tool $f: exit $status: $(head -c 300 "$d/stderr" | tr '\n' '|')" ;;
  esac
  ls -a "$d" | grep -q '\.mipkit-.*\.tmp$' && echo "FAIL $tool $f: a temporary file left"
  rm -rf "$d"
}
export -f one
export dir

list=$dir/runs.txt
: >"$list"
n=0
for target in png tiff exr oiio texture json; do
  for f in "$fuzz"/corpus/$target/* "$fuzz"/regressions/$target/*; do
    [ -f "$f" ] || continue
    if [ $target = json ]; then tools_for=touched; else tools_for="mkmip resample mipmem texstrip"; fi
    for t in $tools_for; do n=$((n+1)); printf '%s\t%s\t%s\n' "$t" "$f" "$n" >>"$list"; done
  done
done
fails=$(tr '\t' '\n' <"$list" | xargs -d '\n' -n 3 -P "$(nproc)" bash -c 'one "$0" "$1" "$2"')
if [ -n "$fails" ]; then
  echo "$fails" | head -40
  echo "$(echo "$fails" | wc -l) of $n runs broke the contract"
  exit 1
fi
echo "$n runs kept the contract"
