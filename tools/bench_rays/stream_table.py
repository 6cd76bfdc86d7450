#!/usr/bin/env python3
"""Markdown table of a tripla_bench_rays --stream run: per set and tracer, the 1-thread Mrays/s
(median over the rounds) and the ratio to each Embree mode and to the one-ray wide8 kernel of the
same record, each the median of the per-round ratios (same rays, same round). Several JSON files
of repeated runs pool their rounds. Usage: stream_table.py run1.json [run2.json ...]"""
import json
import statistics
import sys

EMBREE = ["embree", "embree-1m-coherent", "embree-1m-incoherent", "embree-8"]


def main(paths):
    rounds = {}  # set -> tracer -> list of ms (pooled)
    pooled_ratio = {}  # (set, tracer, other) -> list of per-round ratios
    rays = {}
    for path in paths:
        with open(path) as f:
            report = json.load(f)
        for entry in report.get("tripla", []):
            for s in entry.get("sets", []):
                rays[s["set"]] = s["rays"]
        for set_name, tracers in report["rounds_st_cpu_ms"].items():
            for name, ms in tracers.items():
                rounds.setdefault(set_name, {}).setdefault(name, []).extend(ms)
            for name, ms in tracers.items():
                for other, oms in tracers.items():
                    key = (set_name, name, other)
                    pooled_ratio.setdefault(key, []).extend(o / m for o, m in zip(oms, ms))
    print("| set | tracer | Mrays/s | " + " | ".join("/ " + e for e in EMBREE) +
          " | / best Embree | / one-ray wide8 |")
    print("|---|---|---:|" + "---:|" * len(EMBREE) + "---:|---:|")
    for set_name, tracers in rounds.items():
        n = rays.get(set_name)
        for name, ms in tracers.items():
            mrays = n / statistics.median(ms) / 1e3 if n else float("nan")
            ratios = []
            for e in EMBREE:
                r = pooled_ratio.get((set_name, name, e))
                ratios.append(statistics.median(r) if r else None)
            known = [r for r in ratios if r is not None]
            best = min(known) if known else None
            single = None
            parts = name.split(" ")
            if len(parts) == 2 and parts[0].startswith("stream-"):
                r = pooled_ratio.get((set_name, name, "wide8 " + parts[1]))
                single = statistics.median(r) if r else None
            fmt = lambda v: "" if v is None else f"{v:.2f}"
            print(f"| {set_name} | {name} | {mrays:.2f} | " + " | ".join(fmt(r) for r in ratios) +
                  f" | {fmt(best)} | {fmt(single)} |")


if __name__ == "__main__":
    main(sys.argv[1:])
