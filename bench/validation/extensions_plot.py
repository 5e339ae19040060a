#!/usr/bin/env python3
"""The figures and the summary table of docs/EXTENSIONS.md: Θc(Re*) of S-1-quick physics in
the textbook Re* with each effect beyond the study (MODEL.md §12, §3), against the
published Shields fits; one figure per effect (with the base curve, or for turbulence the
control row with the same stop verdict, and the sensitivity rows) and one with every
effect at its defaults and all together.

    bench/validation/extensions_plot.py docs/data/validation/extensions.csv FITS docs/img

FITS is a shields_fits.csv in the stokes convention (any finished row's folder has one,
e.g. runs/validation/extensions/base/re_10/shields_fits.csv; docs/data/validation keeps a
copy). Writes OUT/extensions-<effect>.png and prints, per curve, the Markdown row of the
summary: the viscous plateau (the lowest Re*), the minimum if one appears (the lowest
point, when some point on each side has its bracket wholly above the lowest's), its depth against the highest
Re*'s value, and the plateau against Ouriemi et al.'s laminar 0.12 ± 0.03. Needs numpy and
matplotlib (Debian: python3-numpy, python3-matplotlib, seen by /usr/bin/python3).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The turbulence rows stop by the window-mean verdict (EXTENSIONS.md "Stopping under
# turbulence"), so their figures carry the control row with that verdict and no
# turbulence, and their sensitivity rows.
EFFECTS = {
    "profile": ("The near-bed flow and its lift",
                ["base", "wall profile", "wall profile, W&S lift", "study profile, W&S lift"]),
    "restitution": ("Restitution by Stokes number", ["base", "restitution by St"]),
    "stress": ("Fluctuating bed stress (window-mean verdict)",
               ["base, window-mean verdict", "stress turbulence, I = 0.2", "stress turbulence, I = 0.4",
                "stress turbulence, I = 0.4, window 30 D/v0"]),
    "field": ("A fluctuating velocity field (window-mean verdict)",
              ["base, window-mean verdict", "field turbulence, half intensity", "field turbulence",
               "field turbulence, L = 4 D", "field turbulence, time ×3"]),
}
# "Every curve": each effect at its defaults, and all together (no control or
# sensitivity row).
EVERY = ["base", "wall profile", "wall profile, W&S lift", "study profile, W&S lift", "restitution by St",
         "stress turbulence, I = 0.2", "stress turbulence, I = 0.4", "field turbulence, half intensity",
         "field turbulence", "all together"]


def read_rows(path):
    curves = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["state"] != "bracketed":
                continue
            curves.setdefault(r["setting"], []).append(
                (float(r["re_star"]), float(r["theta_c"]), float(r["theta_lo"]), float(r["theta_hi"])))
    return {k: sorted(v) for k, v in curves.items()}


def read_fits(path):
    fits = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            fits.setdefault(r["label"], []).append((float(r["re_star"]), float(r["theta_c"])))
    return fits


def summary(name, pts):
    """One Markdown row: plateau, minimum (where, how deep), plateau against Ouriemi."""
    if not pts:
        return f"| {name} | (not run) | | | |"
    re0, tc0 = pts[0][0], pts[0][1]
    # A minimum: the lowest point, when a point on each side of it has its whole bracket
    # above the lowest point's (a dip resolved on both sides, however broad).
    minimum = "none"
    k = min(range(len(pts)), key=lambda i: pts[i][1])
    if any(p[2] > pts[k][3] for p in pts[:k]) and any(p[2] > pts[k][3] for p in pts[k + 1:]):
        depth = pts[k][1] / pts[-1][1]
        minimum = f"at Re* = {pts[k][0]:g}: Θc = {pts[k][1]:.3g}, {depth:.2f} × the value at Re* = {pts[-1][0]:g}"
    ouriemi = "within" if 0.09 <= tc0 <= 0.15 else ("above" if tc0 > 0.15 else "below")
    turbulent = f"{pts[-1][1]:.3g} (Re* = {pts[-1][0]:g})"
    return f"| {name} | {tc0:.3g} (Re* = {re0:g}) | {minimum} | {turbulent} | {ouriemi} 0.12 ± 0.03 |"


def draw(ax, curves, names, fits, title):
    for k, (label, p) in enumerate(fits.items()):
        ax.plot([x for x, _ in p], [y for _, y in p], color="0.55", lw=0.9, ls=["-", "--", "-.", ":"][k % 4],
                label=label)
    for k, name in enumerate(names):
        pts = curves.get(name)
        if not pts:
            continue
        re = [p[0] * (1.0 + 0.03 * (k - 0.5 * (len(names) - 1))) for p in pts]
        tc = [p[1] for p in pts]
        err = [[p[1] - p[2] for p in pts], [p[3] - p[1] for p in pts]]
        ax.errorbar(re, tc, yerr=err, fmt="o-", ms=4, capsize=2, lw=1.2, color=plt.cm.tab10(k % 10), label=name,
                    zorder=5)
    ax.axhspan(0.09, 0.15, color="C2", alpha=0.08, label="Ouriemi et al. laminar 0.12 ± 0.03")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Re* = u*D/ν (textbook)")
    ax.set_ylabel("Θc")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=6.5, loc="best")


def main(src, fits_path, out):
    curves = read_rows(src)
    fits = read_fits(fits_path)
    os.makedirs(out, exist_ok=True)
    for key, (title, names) in EFFECTS.items():
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        draw(ax, curves, names, fits, title)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"extensions-{key}.png"), dpi=110)
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    draw(ax, curves, EVERY, fits, "Every effect at its defaults, and all together")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "extensions-all.png"), dpi=110)
    plt.close(fig)
    print("| curve | viscous plateau | minimum | turbulent plateau | plateau against Ouriemi |")
    print("|---|---|---|---|---|")
    for name in curves:
        print(summary(name, curves[name]))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
