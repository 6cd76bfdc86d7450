#!/usr/bin/env python3
"""Speed against error of the ray-triangle intersectors, from tripla_study's study.json.

Usage: plot.py study.json speed_vs_error.png   (needs python3-matplotlib: tools/install_deps.sh --plot)
x: million tests per second (L2-resident set, median, log scale); y: p99 of the absolute beta
error on the random set (dots: scalar records, squares: SoA packs) and on far_origin 1e4
(crosses), log scale. One point per method.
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
    for i, (name, s) in enumerate(study["speed"].items()):
        # SoA packs reproduce their scalar record's answers lane by lane.
        answers = s.get("same_answers_as", name)
        m = random_case["methods"].get(answers)
        if m is None:
            continue
        x = s["small_mtests_per_s"]
        p99 = max(m["beta_err"]["p99"], 1e-12)
        ax.scatter([x], [p99], marker="s" if "same_answers_as" in s else "o", s=50)
        ax.annotate(name, (x, p99), textcoords="offset points", xytext=(6, 4 + 9 * (i % 3)),
                    fontsize=8)
        if far_case and answers in far_case["methods"]:
            far = max(far_case["methods"][answers]["beta_err"]["p99"], 1e-12)
            ax.scatter([x], [far], marker="x", color="gray")
    ax.set_xscale("log")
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
