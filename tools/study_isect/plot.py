#!/usr/bin/env python3
"""Speed against error of the ray-triangle intersectors, from tripla_study's study.json.

Usage: plot.py study.json speed_vs_error.png
x: million tests per second (L2-resident set, median); y: p99 and max of the absolute beta
error on the random set (log scale). One point per method.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(study_path, png_path):
    with open(study_path) as f:
        study = json.load(f)
    random_case = next(c for c in study["accuracy"] if c["case"] == "random")
    far_case = next((c for c in study["accuracy"] if c["case"] == "far_origin"
                     and c["param"] == "offset=1e+04"), None)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, s in study["speed"].items():
        m = random_case["methods"].get(name)
        if m is None:
            continue
        x = s["small_mtests_per_s"]
        p99 = max(m["beta_err"]["p99"], 1e-12)
        ax.scatter([x], [p99], marker="o", s=50)
        ax.annotate(name, (x, p99), textcoords="offset points", xytext=(6, 4), fontsize=9)
        if far_case and name in far_case["methods"]:
            far = max(far_case["methods"][name]["beta_err"]["p99"], 1e-12)
            ax.scatter([x], [far], marker="x", color="gray")
    ax.set_yscale("log")
    ax.set_xlabel("million ray-triangle tests per second (single thread, L2-resident)")
    ax.set_ylabel("p99 |beta error| (o: random set, x: far_origin 1e4)")
    m = study["machine"]
    ax.set_title(f"tripla intersectors, {m['cpu']}, git {m['git_revision']}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
