#!/usr/bin/env python3
"""One row per setting of a bench/validation/validation.sh section: Θc at the low and the high Re*,
their ratio, the change against the base row, whether that change exceeds the noise of a
five-member Θc (measured by the `noise` section: seed replicates of the base row), and
the study claim the row tests (MODEL.md §11) with whether the model supports it.

    python3 bench/validation/validation_pairs.py runs/validation/sensitivity.csv runs/validation/noise.csv

A change counts as beyond noise when |ln(Θc/Θc_base)| > 2·√2·σ, σ the sample standard
deviation of ln Θc over the replicates at that Re* (a difference of two estimates, each
with σ, at two standard deviations). Standard library only (csv, math).
"""
import csv
import math
import sys
from collections import defaultdict

# The claim each row tests (MODEL.md §11); None: the row tests a choice, not a claim.
CLAIMS = [
    ("e_n", "the quadratic-drag boundary does not depend on e_n"),
    ("b = ", "insensitive to the shape of f(φ) if f is very small inside the bed"),
    ("φ_m", "insensitive to the shape of f(φ) if f is very small inside the bed"),
    ("f_max", "insensitive to the shape of f(φ) if f is very small inside the bed"),
    ("φ: layer", "insensitive to horizontally averaging φ"),
    ("stop thresholds", "insensitive to the stop thresholds"),
    ("lattice", "insensitive to the initial condition"),
    ("K = ", "insensitive to K above 3000 m g'"),
]


def claim_of(setting):
    for prefix, claim in CLAIMS:
        if setting.startswith(prefix):
            return claim
    return None


def read(path):
    rows = defaultdict(dict)  # setting -> re_star -> row
    order = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["setting"] not in rows:
                order.append(r["setting"])
            rows[r["setting"]][float(r["re_star"])] = r
    return order, rows


def theta(row):
    return float(row["theta_c"]) if row and row["state"] == "bracketed" else None


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    order, rows = read(sys.argv[1])
    _, noise_rows = read(sys.argv[2])
    res = sorted({re for s in rows.values() for re in s})
    lo_re, hi_re = res[0], res[-1]
    sigma = {}
    for re in (lo_re, hi_re):
        logs = [math.log(theta(s[re])) for s in noise_rows.values() if theta(s.get(re))]
        if len(logs) >= 2:
            m = sum(logs) / len(logs)
            sigma[re] = math.sqrt(sum((x - m) ** 2 for x in logs) / (len(logs) - 1))
    base = rows.get("base", {})
    print(f"Noise: σ(ln Θc) = " + ", ".join(
        f"{sigma[re]:.3f} at Re* = {re:g} ({sum(1 for s in noise_rows.values() if theta(s.get(re)))} replicates)"
        if re in sigma else f"not measured at Re* = {re:g}" for re in (lo_re, hi_re)))
    print()
    print(f"| setting | Θc, Re* = {lo_re:g} | Θc, Re* = {hi_re:g} | ratio | change low, high | beyond noise? | claim tested | supported? |")
    print("|---|---|---|---|---|---|---|---|")
    for setting in order:
        s = rows[setting]
        cells, changes, beyond = [], [], []
        for re in (lo_re, hi_re):
            r = s.get(re)
            t = theta(r)
            if r is None:
                cells.append("not run")
            elif t is None:
                cells.append(r["state"])
            else:
                cells.append(f"{t:.3g} [{float(r['theta_lo']):.3g}, {float(r['theta_hi']):.3g}]")
            tb = theta(base.get(re))
            if t is None or tb is None or setting == "base":
                changes.append("–")
                beyond.append(None)
                continue
            d = math.log(t / tb)
            pct = 100 * (t / tb - 1)
            changes.append("+0 %" if abs(pct) < 0.5 else f"{pct:+.0f} %")  # no "-0 %" from rounding
            beyond.append(abs(d) > 2 * math.sqrt(2) * sigma[re] if re in sigma else None)
        tl, th = theta(s.get(lo_re)), theta(s.get(hi_re))
        ratio = f"{tl / th:.1f}" if tl and th else "–"
        flag = ", ".join("?" if b is None else ("yes" if b else "no") for b in beyond)
        claim = claim_of(setting)
        if setting == "base" or claim is None:
            supported = "–"
        elif any(b for b in beyond if b is not None):
            supported = "no"
        elif all(b is not None for b in beyond):
            supported = "yes"
        else:
            supported = "not yet" if not any(b is not None for b in beyond) else "yes, where measured"
        print(f"| {setting} | {cells[0]} | {cells[1]} | {ratio} | {', '.join(changes)} | {flag if setting != 'base' else '–'} "
              f"| {claim or '–'} | {supported} |")


if __name__ == "__main__":
    main()
