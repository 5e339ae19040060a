#!/usr/bin/env python3
"""What a paper-size threshold map costs (docs/USAGE.md "Paper-size studies"): core-hours
and wall time on P cores, from runs measured at the study's own settings.

    bench/validation/paper_cost.py --runs docs/data/perf/paper-runs.csv --setting S-1 \\
        --template docs/data/validation/S-1-quick-demo-levels.csv [--cores 2,64,128]

--runs: measured runs (setting, re_star, theta, theta_c, status, wall_seconds, …): theta_c
is the quick map's Θc at that Re*, the scale of r = Θ/Θc. A member's cost at (Re*, r):
- moving (or blown up) at the cap: at each measured Re*, linear in log cost against log r
  between its mobile runs (held beyond them);
- stopped: the measured stopped run at that Re* with the nearest r;
and between measured Re*, linear in log cost against log Re* (held beyond them).

--template (one or more: the first that covers a Re* wins, each covering half its lowest to
twice its highest Re*, and the last takes the Re* none covers): a finished quick map's levels.csv (each Re*'s levels in the order
its search chose them, with their fraction moving), its threshold.csv beside it (`levels`
replaced by `threshold` in the name). Each Re* of the paper map takes the nearest Re* of
the template (in log): its levels, then, to reach --tol from [0.05, 0.5], more levels at
Θc with half their members moving. A level of M members has round(fraction × M) members
moving at the cap; the others stopped.

The wall time replays the searches on P slots fed in submission order, as the study
runner does: each Re*'s first two levels at once, and each next level when the previous
one is whole (the runner goes on as soon as a level's verdict is fixed, so this is an
upper bound). The standard library only.
"""
import argparse
import csv
import heapq
import math
import os
import sys


def interpolate(points, x):
    """Linear in log y against log x through sorted (x, y); held beyond the ends."""
    points = sorted(points)
    if x <= points[0][0]:
        return points[0][1]
    if x >= points[-1][0]:
        return points[-1][1]
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        if x0 <= x <= x1:
            f = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
            return math.exp(math.log(y0) + f * (math.log(y1) - math.log(y0)))
    return points[-1][1]


def read_runs(path, setting):
    """Per measured Re*: ([(r, s)] mobile, [(r, s)] stopped)."""
    by_re = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["setting"] != setting:
                continue
            mobile, stopped = by_re.setdefault(float(r["re_star"]), ([], []))
            ratio = float(r["theta"]) / float(r["theta_c"])
            (mobile if r["status"] in ("moving", "failed") else stopped).append((ratio, float(r["wall_seconds"])))
    if not by_re:
        sys.exit(f"--runs: no run of {setting} in {path}")
    return by_re


def member_cost(runs, re, ratio, mobile):
    """Seconds of one member at (Re*, Θ/Θc), interpolated as the docstring says."""
    points = []
    for r_star, (mob, stop) in runs.items():
        pts = mob if mobile else stop
        if not pts:
            continue
        if mobile:
            points.append((r_star, interpolate(pts, ratio)))
        else:
            points.append((r_star, min(pts, key=lambda p: abs(math.log(p[0] / ratio)))[1]))
    if not points:
        sys.exit(f"--runs: no {'mobile' if mobile else 'stopped'} run")
    return interpolate(points, re)


def read_template(levels_path):
    head, name = os.path.split(levels_path)
    threshold_path = os.path.join(head, name.replace("levels", "threshold"))
    with open(threshold_path, newline="") as f:
        theta_c = {float(r["re_star"]): float(r["theta_c"]) for r in csv.DictReader(f)}
    searches = {}
    with open(levels_path, newline="") as f:
        for r in csv.DictReader(f):
            searches.setdefault(float(r["re_star"]), []).append((float(r["theta"]), float(r["fraction_moving"])))
    return theta_c, searches


def searches_at(re_stars, templates, members, tol, runs):
    """Per paper Re*: its levels, each a list of member costs (s)."""
    wanted = 2 + math.ceil(math.log2(math.log(0.5 / 0.05) / math.log1p(tol)))
    out = []
    for re in re_stars:
        theta_c, template = next(((tc, tp) for tc, tp in templates if min(tp) / 2 <= re <= 2 * max(tp)), templates[-1])
        t = min(template, key=lambda x: abs(math.log(x / re)))
        levels = []
        for theta, frac in template[t] + [(theta_c[t], 0.5)] * max(0, wanted - len(template[t])):
            mobile = round(frac * members)
            ratio = theta / theta_c[t]
            levels.append([member_cost(runs, re, ratio, True)] * mobile +
                          [member_cost(runs, re, ratio, False)] * (members - mobile))
        out.append(levels)
    return out


def wall_time(searches, slots):
    """Event replay: P slots, one FIFO queue; a search submits its next level when the
    previous ones are whole (its first two together)."""
    queue, free, t = [], slots, 0.0
    running = []  # (end time, search, level)
    left = {}  # (search, level) -> members not finished
    nxt = [2] * len(searches)
    for s, levels in enumerate(searches):
        for lv in range(min(2, len(levels))):
            queue += [(s, lv, c) for c in levels[lv]]
            left[(s, lv)] = len(levels[lv])
    qi = 0
    while qi < len(queue) or running:
        while free > 0 and qi < len(queue):
            s, lv, c = queue[qi]
            qi += 1
            heapq.heappush(running, (t + c, s, lv))
            free -= 1
        t, s, lv = heapq.heappop(running)
        free += 1
        left[(s, lv)] -= 1
        pending = [k for k in left if k[0] == s and left[k] > 0]
        if not pending and nxt[s] < len(searches[s]):
            lv2 = nxt[s]
            nxt[s] += 1
            queue += [(s, lv2, c) for c in searches[s][lv2]]
            left[(s, lv2)] = len(searches[s][lv2])
    return t


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", required=True)
    ap.add_argument("--setting", required=True, help="S-1 or S-2 (the runs' `setting` column)")
    ap.add_argument("--template", required=True, action="append", help="a quick map's levels.csv")
    ap.add_argument("--members", type=int, default=10)
    ap.add_argument("--tol", type=float, default=0.05)
    ap.add_argument("--re-star-min", type=float, default=0.05)
    ap.add_argument("--re-star-max", type=float, default=1000.0)
    ap.add_argument("--re-star-points", type=int, default=12)
    ap.add_argument("--cores", default="2,64,128")
    a = ap.parse_args(argv)
    runs = read_runs(a.runs, a.setting)
    templates = [read_template(t) for t in a.template]
    n = a.re_star_points
    res = [a.re_star_min * (a.re_star_max / a.re_star_min) ** (i / max(n - 1, 1)) for i in range(n)]
    searches = searches_at(res, templates, a.members, a.tol, runs)
    count = sum(len(lv) for s in searches for lv in s)
    levels = sum(len(s) for s in searches)
    work = sum(c for s in searches for lv in s for c in lv)
    print(f"{a.setting}: {n} Re* from {a.re_star_min:g} to {a.re_star_max:g}, {levels} levels, {count} runs "
          f"(M = {a.members}, tol {a.tol:g}), from {sum(len(m) + len(s) for m, s in runs.values())} measured runs")
    for re, s in zip(res, searches):
        print(f"  Re* {re:8.3g}: {len(s)} levels, {sum(c for lv in s for c in lv) / 3600:5.2f} core-hours")
    print(f"work: {work / 3600:.1f} core-hours")
    for p in [int(x) for x in a.cores.split(",")]:
        w = wall_time(searches, p)
        print(f"  on {p:>3} cores: {w / 3600:6.1f} h wall (work / cores: {work / p / 3600:.1f} h)")


if __name__ == "__main__":
    main(sys.argv[1:])
