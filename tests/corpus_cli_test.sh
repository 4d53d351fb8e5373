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
# CORPUS_CLI_STRIDE=N takes every Nth corpus file only (every regression file
# still): the sanitizer build's tools take about 3 s a run.
# The memory cap is 512 MiB: a header claiming more fails there, in one line,
# as it must under the sanitizers' 1 GiB allocation limit (the default cap,
# a quarter of the machine, lets a 17 KB TIFF claiming 6 GB take its 1.5 GB
# of stored values before the read finds the file short).
set -u
stride=${CORPUS_CLI_STRIDE:-1}
export MIPKIT_MAX_MEMORY=512M
fuzz=$1 dir=$2
export MKMIP=$3 RESAMPLE=$4 MIPMEM=$5 TEXSTRIP=$6
rm -rf "$dir" && mkdir -p "$dir"

export dir RUN_TIMEOUT=60
. "$(dirname "$0")/file_contract.sh"

list=$dir/runs.txt
: >"$list"
n=0
for target in png tiff exr jpeg oiio texture json; do
  i=0
  for f in "$fuzz"/corpus/$target/* "$fuzz"/regressions/$target/*; do
    [ -f "$f" ] || continue
    i=$((i+1))
    case $f in "$fuzz"/corpus/*) [ $((i % stride)) = 0 ] || continue ;; esac
    if [ $target = json ]; then tools_for=touched; else tools_for="mkmip resample mipmem texstrip"; fi
    for t in $tools_for; do n=$((n+1)); printf '%s\t%s\t%s\t%s\n' "$t" "$f" "$n" any >>"$list"; done
  done
done
fails=$(tr '\t' '\n' <"$list" | xargs -d '\n' -n 4 -P "$(nproc)" bash -c 'one "$0" "$1" "$2" "$3"')
if [ -n "$fails" ]; then
  echo "$fails" | head -40
  echo "$(echo "$fails" | wc -l) of $n runs broke the contract"
  exit 1
fi
echo "$n runs kept the contract"
