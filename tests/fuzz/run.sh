#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# tests/fuzz/run.sh FUZZ_BUILD SECONDS TARGET...   fuzz each target in turn
# tests/fuzz/run.sh FUZZ_BUILD merge TARGET...     minimise into corpus/TARGET
#
# FUZZ_BUILD is a build with -DMIP_FUZZ=ON (tests/fuzz/README.md). A run
# starts from the committed corpus, the regression inputs and, when present,
# the seeds in $SEEDS/TARGET (make_seeds.sh), keeps what it finds in
# $WORK/TARGET (default /tmp/mipkit-fuzz), writes crashes there as
# crash-*/leak-*/timeout-*/oom-*, and logs to $WORK/TARGET.log: its last
# line gives the executions and the coverage (edges) reached. TIMEOUT (20 s)
# is how long one input may take: OpenImageIO's PSD layer loader takes 26 s
# on some 600-byte files under AddressSanitizer's slow unwinder (0.5 s in a
# release build).
set -euo pipefail
build=$(cd "$1" && pwd); what=$2; shift 2
here=$(cd "$(dirname "$0")" && pwd)
work=${WORK:-/tmp/mipkit-fuzz}
seeds=${SEEDS:-}
mkdir -p "$work"
# Huge allocations from hostile headers fail as std::bad_alloc (the tools'
# "out of memory" error) rather than as a libFuzzer out-of-memory finding; an
# OpenImageIO 2.4 build mismatches new/delete (known, not mipkit's).
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=1:max_allocation_size_mb=1024:new_delete_type_mismatch=0:detect_leaks=1:fast_unwind_on_malloc=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for target in "$@"; do
  bin=$build/tests/fuzz/fuzz_$target
  corpus=$here/corpus/$target
  mkdir -p "$corpus" "$work/$target"
  dirs=("$corpus")
  [ -d "$here/regressions/$target" ] && dirs+=("$here/regressions/$target")
  [ -n "$seeds" ] && [ -d "$seeds/$target" ] && dirs+=("$seeds/$target")
  if [ "$what" = merge ]; then
    # Everything found, minimised to the inputs that keep its coverage.
    mkdir -p "$work/$target.min"
    "$bin" -merge=1 -rss_limit_mb=4096 "$work/$target.min" "$work/$target" "${dirs[@]}" >"$work/$target.merge.log" 2>&1
    rm -rf "$corpus"; mv "$work/$target.min" "$corpus"
    echo "$target: $(ls "$corpus" | wc -l) inputs, $(du -sk "$corpus" | cut -f1) KB"
  else
    ( cd "$work" && "$bin" -max_total_time="$what" -timeout="${TIMEOUT:-20}" -rss_limit_mb=4096 -max_len=65536 \
        -artifact_prefix="$work/$target-" -print_final_stats=1 "$work/$target" "${dirs[@]}" ) >"$work/$target.log" 2>&1 || true
    echo "$target: $(grep -E '^#[0-9]+' "$work/$target.log" | tail -1)"
    ls "$work" | grep -E "^$target-(crash|leak|timeout|oom|slow-unit)-" || true
  fi
done
