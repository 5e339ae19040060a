#!/usr/bin/env python3
"""How the members of threshold studies stopped, level by level (docs/VALIDATION.md §a).

    bench/validation/validation_stopping.py STUDY_DIR [STUDY_DIR ...]

STUDY_DIR is one threshold study (a folder holding runs.csv, e.g.
runs/validation/convergence/N___800__phi_skip_0_01/re_0.3). For each Θ level it prints a
Markdown row: the run cap (t_run_max, t0), how many members stopped, their mean and
largest stopping time, and, for the members still moving at the cap, the mobile
fraction of the grains and q* at the end (from each run's summary.json). It reads
records only and runs nothing.

    bench/validation/validation_stopping.py --arrests STUDY_DIR [STUDY_DIR ...]

prints instead, for every member that stopped after 400 t0, how it stopped (from its
timeseries.csv): the last time more than half its grains were mobile, as a fraction of
its stopping time t_s, and its mean q* over 0.25–0.5 t_s and 0.75–0.95 t_s.
"""
import csv
import json
import os
import statistics
import sys
from collections import defaultdict


def levels(study):
    by = defaultdict(list)
    with open(os.path.join(study, "runs.csv"), newline="") as f:
        for row in csv.DictReader(f):
            with open(os.path.join(study, row["dir"], "summary.json")) as s:
                by[float(row["theta"])].append(json.load(s))
    return by


def fmt(x, spec):
    return format(x, spec) if x == x else "–"  # NaN → dash


def arrests(studies):
    print("| study | Θ | member | t_s (t0) | over half mobile until (· t_s) | q* over 0.25–0.5 t_s | q* over 0.75–0.95 t_s |")
    print("|---|---|---|---|---|---|---|")
    for study in studies:
        with open(os.path.join(study, "runs.csv"), newline="") as f:
            rows = [r for r in csv.DictReader(f) if r["status"] == "stopped" and float(r["t_stop"]) > 400]
        for r in rows:
            t_s = float(r["t_stop"])
            with open(os.path.join(study, r["dir"], "timeseries.csv"), newline="") as f:
                series = [(float(x["t"]), float(x["q_star"]), float(x["mobile"])) for x in csv.DictReader(f)]
            n = max(m for _, _, m in series)
            last = max((t for t, _, m in series if m > 0.5 * n), default=float("nan"))

            def mean_q(a, b):
                q = [v for t, v, _ in series if a * t_s <= t <= b * t_s]
                return statistics.mean(q) if q else float("nan")
            print(f"| {study} | {float(r['theta']):.4g} | {r['member']} | {t_s:.0f} | {last / t_s:.3f} | "
                  f"{mean_q(0.25, 0.5):.1e} | {mean_q(0.75, 0.95):.1e} |")


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return None
    if len(argv) < 2:
        sys.exit(__doc__)
    studies = argv[2:] if argv[1] == "--arrests" else argv[1:]
    for study in studies:
        if not os.path.isfile(os.path.join(study, "runs.csv")):
            sys.exit(f"{study}: not a study folder (no runs.csv); see --help")
    if argv[1] == "--arrests":
        return arrests(studies)
    print("| study | N | Θ | cap (t0) | stopped | mean t_s | max t_s | moving: mobile fraction | moving: q* |")
    print("|---|---|---|---|---|---|---|---|---|")
    for study in argv[1:]:
        for theta, runs in sorted(levels(study).items()):
            stopped = [r["t_end"] for r in runs if r["status"] == "stopped"]
            moving = [r for r in runs if r["status"] != "stopped"]
            mean = statistics.mean(stopped) if stopped else float("nan")
            top = max(stopped) if stopped else float("nan")
            frac = ", ".join(f"{100 * r['mobile'] / r['n']:.0f} %" for r in moving) or "–"
            flux = ", ".join(f"{r['q_star']:.1e}" for r in moving) or "–"
            print(f"| {study} | {runs[0]['n']} | {theta:.4g} | {runs[0]['t_run_max']:.0f} | "
                  f"{len(stopped)}/{len(runs)} | {fmt(mean, '.0f')} | {fmt(top, '.0f')} | {frac} | {flux} |")


if __name__ == "__main__":
    main(sys.argv)
