#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""The table of ratios (mipkit / peer) from the bench scripts' JSON, beside the
targets of issue 7; written to out/bench.json as well."""
import json
import sys
from pathlib import Path

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")


def load(name):
    path = out / name
    return json.loads(path.read_text()) if path.exists() else None


rows = []  # (what, value, target, met)


def add(what, value, target, better_low=True):
    if value is None:
        return
    met = value <= target if better_low else value >= target
    rows.append({"what": what, "value": round(value, 3), "target": target, "met": met,
                 "sense": "<=" if better_low else ">="})


mk = load("bench-mkmip.json")
if mk:
    for j in mk["jobs"]:
        if j["input"] == "200 small textures":
            add("mkmip batch of 200 / maketx per file (time)", j["ratio"], 0.2)
        elif j["input"] == "big16k.exr":
            add("mkmip / maketx, 16k RGBA half EXR (time)", j["ratio"], 0.6)
            add("mkmip / maketx, 16k RGBA half EXR (peak memory)", j["mkmip_peak_kb"] / j["maketx_peak_kb"], 0.33)
        else:
            add(f"mkmip / maketx, {j['input']} {j['filter']} (time)", j["ratio"], 0.25)
rs = load("bench-resample.json")
if rs:
    for j in rs["jobs"]:
        for peer, key in (("libvips", "vips_s"), ("Pillow", "pillow_s"), ("ImageMagick", "convert_s"),
                          ("oiiotool", "oiiotool_s")):
            if key in j:
                target = 1.0 if "8192" in j["job"] and peer == "libvips" else None
                ratio = j["resample_s"] / j[key]
                if target is not None:
                    add(f"resample / {peer}, {j['job']}", ratio, target)
                else:
                    rows.append({"what": f"resample / {peer}, {j['job']}", "value": round(ratio, 3),
                                 "target": None, "met": None, "sense": ""})
lim = load("bench-limits.json")
if lim:
    for j in lim["jobs"]:
        add(f"mkmip / (start-up + decode + compress), {j['input']} {j['filter']}", j["ratio"], 1.5)
    add("mkmip 2 threads speed-up over 1, photo4k.tif box", lim["threads"]["speedup"], 1.8, better_low=False)
    if "ceiling" in lim["threads"]:
        rows.append({"what": "  the machine's ceiling: two 1-thread jobs at once / one alone",
                     "value": lim["threads"]["ceiling"], "target": None, "met": None, "sense": ""})
    sc = lim.get("scaling", [])
    if len(sc) >= 2:
        ns = [s["ns_per_pixel"] for s in sc]
        rows.append({"what": "mkmip box ns/pixel at " + ", ".join(s["input"] for s in sc),
                     "value": ns, "target": "flat (linear in pixels)", "met": None, "sense": ""})
    rows.append({"what": "start-up of an empty program linked like mkmip (s)", "value": lim["startup_s"],
                 "target": None, "met": None, "sense": ""})

width = max((len(r["what"]) for r in rows), default=10)
print(f"{'measure':<{width}}  {'value':>10}  {'target':>12}  met")
for r in rows:
    value = r["value"] if not isinstance(r["value"], list) else " ".join(str(v) for v in r["value"])
    target = "" if r["target"] is None else f"{r['sense']} {r['target']}"
    met = "" if r["met"] is None else ("yes" if r["met"] else "NO")
    print(f"{r['what']:<{width}}  {str(value):>10}  {target:>12}  {met}")
(out / "bench.json").write_text(json.dumps({"ratios": rows}, indent=2) + "\n")
print(f"bench: ratios in {out / 'bench.json'}")
