#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# How close mkmip is to this machine's limit, and how it scales:
#  - the limit of a job, in parts: the start-up of an empty program linked like
#    mkmip (bench/limits: libmip, OpenColorIO, libtiff, libpng, OpenEXR, libdeflate),
#    decoding the input alone, and compressing and writing the output's tiles
#    alone (mkmip's own TIFF writer on the finished levels); mkmip's whole run
#    against their sum;
#  - mkmip box on 1024^2, 2048^2, 4096^2 and 8192^2 inputs (time per pixel should
#    stay flat), and 1 against 2 threads on the 4096^2 job, beside two
#    1-thread jobs run at once (the most two cores give this work).
# Medians of RUNS runs (default 5; at least 7 for the half-second jobs of the
# limit and thread rows), mkmip and its limit's parts in turn, and the two
# thread counts in turn; JSON in out/bench-limits.json.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-5}
# Jobs of half a second on a shared machine: at least 7 runs of each.
short_runs=$((runs > 7 ? runs : 7))
. bench/lib.sh
bench_setup openimageio-tools

# Milliseconds are below GNU time's resolution: the median of 31 runs, each
# timed around fork and exec by Python.
startup=$(/usr/bin/python3 -c '
import statistics, subprocess, sys, time
def once():
    t = time.perf_counter()
    subprocess.run([sys.argv[1], "empty"], check=True)
    return time.perf_counter() - t
print("%.4f" % statistics.median(once() for _ in range(31)))' "$limits")
printf 'start-up of an empty program linked like mkmip: %.4f s\n\n' "$startup"
printf '%-22s %8s %8s %8s %8s %8s %8s\n' job mkmip startup decode compress limit ratio
json='{"runs": '$runs', "startup_s": '$startup', "jobs": ['
first=1
for job in "photo5k.png box" "photo5k.png lanczos3" "photo4k.tif box" "photo4k.tif lanczos3"; do
  set -- $job
  input=$work/$1 filter=$2
  # mkmip and the parts of its limit in turn, so a slow spell of the shared
  # machine falls on both.
  : >"$work/lt.txt"; : >"$work/ld.txt"; : >"$work/lc.txt"
  for ((i = 0; i < short_runs; i++)); do
    run_timed "$work/l.tx" "$mkmip" "$input" -o "$work/l.tx" --filter "$filter" -d uint8 --tile 64 64 --compression zip | cut -d' ' -f1 >>"$work/lt.txt"
    "$limits" decode "$input" >>"$work/ld.txt"
    "$limits" compress "$work/l.tx" >>"$work/lc.txt"
  done
  total=$(median <"$work/lt.txt") decode=$(median <"$work/ld.txt") compress=$(median <"$work/lc.txt")
  limit=$(awk -v a="$startup" -v b="$decode" -v c="$compress" 'BEGIN{printf "%.4f", a + b + c}')
  r=$(ratio "$total" "$limit")
  printf '%-22s %8.2f %8.3f %8.3f %8.3f %8.3f %8s\n' "$1 $filter" "$total" "$startup" "$decode" "$compress" "$limit" "$r"
  [ $first = 1 ] || json+=', '
  first=0
  json+='{"input": "'$1'", "filter": "'$filter'", "mkmip_s": '$total', "decode_s": '$decode', "compress_s": '$compress', "limit_s": '$limit', "ratio": '$r'}'
done
json+='], "scaling": ['
printf '\n%-22s %8s %12s\n' "scaling (box)" seconds "ns/pixel"
first=1
for n in 1k 2k 4k 8k; do
  input=$work/photo$n.tif
  t=$(timed_median "$runs" "$mkmip" "$input" -o "$work/s.tx" --filter box -d uint8 --tile 64 64 --compression zip)
  px=$(oiiotool --info "$input" | sed -nE 's/.* ([0-9]+) x ([0-9]+),.*/\1 \2/p' | awk '{print $1 * $2}')
  ns=$(awk -v t="$t" -v p="$px" 'BEGIN{printf "%.1f", t * 1e9 / p}')
  printf '%-22s %8.2f %12s\n' "photo$n.tif" "$t" "$ns"
  [ $first = 1 ] || json+=', '
  first=0
  json+='{"input": "photo'$n'.tif", "pixels": '$px', "mkmip_s": '$t', "ns_per_pixel": '$ns'}'
done
# 1 and 2 threads in turn, and the machine's own ceiling for the speed-up: two
# independent 1-thread jobs at once (nothing shared but the hardware), whose
# throughput over one job alone is what its two cores give this work.
: >"$work/t1.txt"; : >"$work/t2.txt"; : >"$work/tp.txt"
for ((i = 0; i < short_runs; i++)); do
  for t in 1 2; do
    run_timed "$work/t.tx" "$mkmip" "$work/photo4k.tif" -o "$work/t.tx" --filter box -d uint8 --tile 64 64 --compression zip --threads $t | cut -d' ' -f1 >>"$work/t$t.txt"
  done
  rm -f "$work/ta.tx" "$work/tb.tx"
  # Both started together, timed until the second ends (argv: mkmip input out-a
  # out-b options...).
  /usr/bin/python3 -c '
import subprocess, sys, time
mkmip, image, outs, options = sys.argv[1], sys.argv[2], sys.argv[3:5], sys.argv[5:]
t = time.perf_counter()
jobs = [subprocess.Popen([mkmip, image, "-o", out] + options) for out in outs]
if any(j.wait() for j in jobs):
    sys.exit("bench: a job of the pair failed")
print("%.4f" % (time.perf_counter() - t))' "$mkmip" "$work/photo4k.tif" "$work/ta.tx" "$work/tb.tx" \
    --filter box -d uint8 --tile 64 64 --compression zip --threads 1 -q >>"$work/tp.txt"
done
t1=$(median <"$work/t1.txt") t2=$(median <"$work/t2.txt") tp=$(median <"$work/tp.txt")
speedup=$(ratio "$t1" "$t2")
ceiling=$(awk -v a="$t1" -v p="$tp" 'BEGIN {printf "%.2f", 2 * a / p}')
printf '\nphoto4k.tif box: 1 thread %.2f s, 2 threads %.2f s, speed-up %s (medians of %d runs, alternated)\n' "$t1" "$t2" "$speedup" "$short_runs"
printf 'two 1-thread jobs at once: %.2f s, %sx the throughput of one alone (the speed-up two cores give this work)\n' "$tp" "$ceiling"
json+='], "threads": {"runs": '$short_runs', "one_s": '$t1', "two_s": '$t2', "speedup": '$speedup', "pair_s": '$tp', "ceiling": '$ceiling'}}'
echo "$json" >out/bench-limits.json
echo "bench: medians of $short_runs runs ($runs for scaling); ratio = mkmip / (start-up + decode + compress); JSON in out/bench-limits.json"
