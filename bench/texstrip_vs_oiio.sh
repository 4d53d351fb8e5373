#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# texstrip's lookups beside OpenImageIO's TextureSystem (issue #29), on the
# default plane over a real photo: photo2k.tif (2048x2048, 8-bit sRGB) made
# into a periodic texture by mkmip, twice: uint8 sRGB (.tx) and half linear
# (.exr). Each mipkit lookup is paired with the OpenImageIO mode nearest to it.
# RUNS texstrip runs (default 3) of all methods together, round-robin timed in
# each; prints per method its rmse (the same every run), the median of its
# median times and, for each pair, OpenImageIO's time over mipkit's. Then
# --convergence on both scenes with the slopes. Writes out/bench-texstrip.json.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${RUNS:-3}
. bench/lib.sh
bench_setup
texstrip=$PWD/build/tools/texstrip/texstrip
"$mkmip" "$work/photo2k.tif" --wrap periodic -o "$work/strip.tx" -q
"$mkmip" "$work/photo2k.tif" --wrap periodic -d half -o "$work/strip.exr" -q
methods=point,oiio-closest,bilinear,oiio-bilinear,nearest-mip,oiio-nearest-mip,trilinear,oiio-trilinear
methods=$methods,aniso16,oiio-aniso16,ewa,oiio-aniso,oiio-default,ss16,jitter16
for tex in strip.tx strip.exr; do
  for ((i = 0; i < runs; i++)); do
    "$texstrip" "$work/$tex" --methods "$methods" --reference-spp 1024 --time-budget 6 --json - \
      2>/dev/null >"$work/$tex.$i.json"
  done
done
"$texstrip" --scene lines --convergence --time-budget 4 --json - >"$work/conv-lines.json"
"$texstrip" "$work/strip.tx" --convergence --time-budget 8 --reference-spp 1024 --json - 2>/dev/null \
  >"$work/conv-plane.json"
python3 - "$work" "$runs" <<'PY'
import json, statistics, sys
work, runs = sys.argv[1], int(sys.argv[2])
pairs = {"oiio-closest": "point", "oiio-bilinear": "bilinear", "oiio-nearest-mip": "nearest-mip",
         "oiio-trilinear": "trilinear", "oiio-aniso16": "aniso16", "oiio-aniso": "ewa", "oiio-default": "ewa"}
out = {}
for tex in ("strip.tx", "strip.exr"):
    reports = [json.load(open(f"{work}/{tex}.{i}.json")) for i in range(runs)]
    print(f"{tex}: reference {reports[0]['reference']}, {runs} runs")
    print(f"  {'method':18s} {'rmse':>10s} {'far':>10s} {'ms':>9s}  oiio/mipkit ms")
    ms = {m["name"]: statistics.median(next(x["ms"] for x in r["methods"] if x["name"] == m["name"]) for r in reports)
          for m in reports[0]["methods"]}
    rows = []
    for m in reports[0]["methods"]:
        n = m["name"]
        ratio = f"{ms[n] / ms[pairs[n]]:.2f} (vs {pairs[n]})" if n in pairs else ""
        print(f"  {n:18s} {m['rmse']:10.3e} {m['rmse_thirds']['far']:10.3e} {ms[n]:9.2f}  {ratio}")
        rows.append({"name": n, "rmse": m["rmse"], "far": m["rmse_thirds"]["far"], "ms": ms[n]})
    out[tex] = rows
for scene in ("lines", "plane"):
    c = json.load(open(f"{work}/conv-{scene}.json"))["convergence"]
    print(f"convergence, {scene}: " + ", ".join(f"{s['pattern']} {s['slope']:.3f}" for s in c))
    out["convergence-" + scene] = {s["pattern"]: s["slope"] for s in c}
json.dump(out, open("out/bench-texstrip.json", "w"), indent=1)
PY
