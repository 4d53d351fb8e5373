#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# bench/timing_stability.sh BUILD [RUNS]: issue #18's "timings that hold
# still". Runs `texstrip --scene lines --size 512x128 --json -` and the default
# plane RUNS times back to back (default 5) and prints, per method, its median
# in each run and the ratio of the largest to the smallest, and whether point,
# ss4, ss16 and ss64 (4x the samples each) came out in that order every run.
set -euo pipefail
build=$1 runs=${2:-5}
texstrip=$build/tools/texstrip/texstrip
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$runs"); do
  "$texstrip" --scene lines --size 512x128 --json - >"$out/lines.$i.json"
  "$texstrip" --json - >"$out/plane.$i.json"
done
python3 - "$out" "$runs" <<'PY'
import json, sys
out, runs = sys.argv[1], int(sys.argv[2])
for scene in ("lines", "plane"):
    reports = [json.load(open(f"{out}/{scene}.{i}.json")) for i in range(1, runs + 1)]
    names = [m["name"] for m in reports[0]["methods"]]
    print(f"{scene}: median ms per run, and the largest over the smallest")
    worst = 0
    for n in names:
        ms = [next(m["ms"] for m in r["methods"] if m["name"] == n) for r in reports]
        ratio = max(ms) / min(ms)
        worst = max(worst, ratio)
        print(f"  {n:14s} " + " ".join(f"{v:8.2f}" for v in ms) + f"   {ratio:5.2f}x")
    print(f"  worst spread across runs: {worst:.2f}x")
    if scene == "lines":
        ordered = all(
            [next(m["ms"] for m in r["methods"] if m["name"] == n) for n in ("point", "ss4", "ss16", "ss64")]
            == sorted(next(m["ms"] for m in r["methods"] if m["name"] == n) for n in ("point", "ss4", "ss16", "ss64"))
            for r in reports)
        print(f"  point < ss4 < ss16 < ss64 in every run: {ordered}")
PY
