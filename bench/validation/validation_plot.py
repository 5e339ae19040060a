#!/usr/bin/env python3
"""Figure of a docs/VALIDATION.md section: Θc with its bracket for every row, one panel
per Re*, the base row's bracket shaded across the panel.

    bench/validation/validation_plot.py runs/validation/convergence.csv docs/img/validation-convergence.png

Reads the CSV that bench/validation/validation.sh writes beside its study folders. Needs numpy and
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
        bracketed = [r for r in at.values() if r["state"] == "bracketed"]
        x0 = min(float(r["theta_lo"]) for r in bracketed) / 1.05
        x1 = max(float(r["theta_hi"]) for r in bracketed) * 1.05
        ax.set_xlim(x0, x1)
        for k, name in enumerate(settings):
            r = at.get(name)
            if not r:
                ax.annotate("not run", (x0, k), xytext=(4, -3), textcoords="offset points", fontsize=7, color="0.5")
                continue
            tc = float(r["theta_c"])
            if r["state"] != "bracketed":  # the search left its range: an arrow at the panel's edge
                below = r["state"] == "below_range"
                ax.plot([x0 if below else x1], [k], "<" if below else ">", color="C3", clip_on=False)
                ax.annotate(f"{r['state'].replace('_', ' ')} (Θc < {tc:.2g})" if below else "above range",
                            (x0, k), xytext=(8, -3), textcoords="offset points", fontsize=7, color="C3")
                continue
            lo, hi = float(r["theta_lo"]), float(r["theta_hi"])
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
