#!/usr/bin/env python3
"""How many cores a threshold search keeps busy: a stored study's search replayed on J
slots (docs/PERFORMANCE.md, "What a study costs").

    bench/validation/schedule_replay.py [--slots 2,4,8] [--defer] STUDY_DIR [STUDY_DIR ...]

STUDY_DIR is a threshold study of one Re* and one group (runs.csv, study.json), with
full levels. Its levels are replayed in the order its search chose them, each member
taking the wall_seconds it took, on J slots fed from one queue in submission order, as
the study runner does: the first two levels are submitted together, and each later level
as soon as the previous ones' verdicts are fixed by their members 0 … j − 1 (the
runner's rule, study.mobile_fraction and study.blowup, through bench/validation/validation_caps.py's
mobile_at). For each J it prints the work over J (the wall time if no slot ever waited),
the replayed wall time, and the share of slot time spent waiting on the search.

--defer replays instead the policy measured and not kept on 2026-12-18: when a new level
is submitted, the queued members of levels whose verdict is already known move behind
it. It reads records only and runs nothing; the standard library only.
"""
import argparse
import csv
import heapq
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from validation_caps import mobile_at  # noqa: E402  (the study's verdict rule, missing members included)


def load(study):
    """(levels in search order, each a list of ((status, t_end, cap), seconds) by member;
    the verdict rule of validation_caps.mobile_at)."""
    with open(os.path.join(study, "runs.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if len({(r["re_star"], r.get("group", "")) for r in rows}) != 1:
        sys.exit(f"{study}: more than one Re* or group; give a study of one search")
    with open(os.path.join(study, "study.json")) as f:
        settings = json.load(f)
    if settings.get("early_verdict"):
        sys.exit(f"{study}: run with study.early_verdict; the replay assumes full levels")
    order, levels = [], {}
    for r in rows:  # runs.csv is sorted by key: levels in the order the search chose them
        theta = float(r["theta"])
        if theta not in levels:
            levels[theta] = {}
            order.append(theta)
        # Each member at its own cap: its outcome as the study saw it (the cap is its t_end).
        levels[theta][int(r["member"])] = ((r["status"], float(r["t_end"]), float(r["t_end"])),
                                           float(r["wall_seconds"]))
    members = settings["members"]
    out = []
    for theta in order:
        if sorted(levels[theta]) != list(range(members)):
            sys.exit(f"{study}: level Θ = {theta:g} does not hold members 0 … {members - 1}")
        out.append([levels[theta][m] for m in range(members)])
    rule = {"size": members, "mobile_fraction": settings["mobile_fraction"],
            "blowup_mobile": settings["blowup"] == "mobile"}
    return out, rule


def fixed(outcomes, rule):
    """Whether members 0 … j − 1 ({member: outcome}) fix the level's verdict."""
    j = 0
    while j in outcomes:
        j += 1
    return j > 0 and mobile_at([outcomes[m] for m in range(j)], 1.0, rule) is not None


def replay(levels, rule, slots, defer=False):
    """Wall time of the search on `slots` slots."""
    size = len(levels[0])
    queue, running, t = [], [], 0.0
    done = [dict() for _ in levels]
    reported = set()
    submitted = 0

    def submit():
        nonlocal queue, submitted
        new = [(submitted, m) for m in range(size)]
        if defer:
            known = [q for q in queue if q[0] in reported]
            queue = [q for q in queue if q[0] not in reported] + new + known
        else:
            queue += new
        submitted += 1

    submit()
    submit()
    while queue or running:
        while queue and len(running) < slots:
            k, m = queue.pop(0)
            heapq.heappush(running, (t + levels[k][m][1], k, m))
        t, k, m = heapq.heappop(running)
        done[k][m] = levels[k][m][0]
        if k not in reported and fixed(done[k], rule):
            reported.add(k)
            if submitted < len(levels) and all(i in reported for i in range(submitted)):
                submit()
    return t


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("studies", nargs="+")
    ap.add_argument("--slots", default="2,4,8", help="slot counts, comma-separated (each ≥ 1)")
    ap.add_argument("--defer", action="store_true", help="replay the deferral policy (not kept) beside FIFO")
    args = ap.parse_args(argv[1:])
    try:
        slots = [int(x) for x in args.slots.split(",")]
    except ValueError:
        sys.exit(f"--slots: '{args.slots}' is not a list of integers")
    if any(j < 1 for j in slots):
        sys.exit(f"--slots: '{args.slots}' holds a value below 1; every slot count must be ≥ 1")
    head = "| study | slots | work / slots (s) | wall, FIFO (s) | slot time waiting |"
    if args.defer:
        head += " wall, deferred (s) | change |"
    print(head)
    print("|---|---|---|---|---|" + ("---|---|" if args.defer else ""))
    for study in args.studies:
        levels, rule = load(study)
        work = sum(s for level in levels for _, s in level)
        for j in slots:
            wall = replay(levels, rule, j)
            row = f"| {study} | {j} | {work / j:.0f} | {wall:.0f} | {100 * (1 - work / (j * wall)):.0f} % |"
            if args.defer:
                later = replay(levels, rule, j, defer=True)
                row += f" {later:.0f} | {100 * (later - wall) / wall:+.1f} % |"
            print(row)


if __name__ == "__main__":
    main(sys.argv)
