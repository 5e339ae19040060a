#!/usr/bin/env python3
"""Figure of a docs/VALIDATION.md section: Θc with its bracket for every row, one panel
per Re*, the base row's bracket shaded across the panel.

    bench/validation_plot.py runs/validation/convergence.csv docs/img/validation-convergence.png

Reads the CSV that bench/validation.sh writes beside its study folders. Needs numpy and
matplotlib (Debian: python3-numpy, python3-matplotlib, seen by /usr/bin/python3).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, dst):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    res = sorted({float(r["re_star"]) for r in rows})
    settings = []
    for r in rows:
        if r["setting"] not in settings:
            settings.append(r["setting"])
    fig, axes = plt.subplots(1, len(res), figsize=(5.2 * len(res), 0.42 * len(settings) + 1.6), squeeze=False)
    for ax, re in zip(axes[0], res):
        at = {r["setting"]: r for r in rows if float(r["re_star"]) == re}
        base = at.get("base")
        if base:
            ax.axvspan(float(base["theta_lo"]), float(base["theta_hi"]), color="0.85", zorder=0)
        for k, name in enumerate(settings):
            r = at.get(name)
            if not r:
                continue
            tc, lo, hi = float(r["theta_c"]), float(r["theta_lo"]), float(r["theta_hi"])
            if r["state"] != "bracketed":
                ax.plot([tc], [k], "<" if r["state"] == "below_range" else ">", color="C3")
                continue
            ax.errorbar([tc], [k], xerr=[[tc - lo], [hi - tc]], fmt="o", color="C0", capsize=3)
        ax.set_yticks(range(len(settings)))
        ax.set_yticklabels(settings, fontsize=8)
        ax.invert_yaxis()
        ax.set_xlabel("Θc (bracket)")
        ax.set_title(f"Re* = {re:g}")
        ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(dst, dpi=130)


if __name__ == "__main__":
    main(*sys.argv[1:3])
