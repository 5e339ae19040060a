#!/usr/bin/env python3
"""Θc at shorter run caps, read from the runs of one long-cap threshold study
(docs/VALIDATION.md §a).

    bench/validation/validation_caps.py STUDY_DIR [--fractions 1,0.5,0.25,0.125,0.0625]

STUDY_DIR is one threshold study (a folder holding runs.csv and threshold.csv, e.g.
runs/validation/convergence/N___800__phi_skip_0_01__run_length_x4/re_0.3), or a sweep
of fixed levels (`sedonset sweep`, one Re*), whose arrest rates it reads the same way.

The cap only ends a run: a member's steps, and so its stopping time t_s, are the same
under any cap (same config, same seed). A member that stopped at t_s under the study's
cap T would therefore have stopped under any cap c >= t_s, and would still move at the
end of a run capped at c < t_s; a member still moving at T moves at every c <= T. So
every level's verdict under the cap f T (f <= 1, T being each level's own cap
t_run_max, from the members' summary.json) is known exactly from the records, and so is
the bracket that these levels give: the largest static level below the smallest mobile
one, Θc their geometric mean, as the threshold search reports it. The levels are those
the long study chose, dense near its own Θc; at small f the bracket is as wide as the
levels there leave it (state "gap" when a static level lies above a mobile one). At
f = 1 the script re-derives the study's own result and stops with an error if it
differs. It reads records only and runs nothing.

It also prints each level's arrest rate, read as a constant hazard: a bed near Θc creeps
as a whole until it stops within a few per cent of its stopping time (VALIDATION.md §a),
so its stopping time is treated as a waiting time with rate λ, estimated with the
censored members by maximum likelihood, λ = k / E (k members stopped, E the summed time
observed: t_s for a stopped member, the cap for one still moving), ± λ/√k (with no
arrest, the 68 % bound λ < 1.14/E); ln 2 / λ is
then the median stopping time, and the cap at which the level would turn mobile. The
rate counts the time from the start, settling transient included: a model to test
against a longer study, not a result.

The verdict is the study's own (study.mobile_fraction and study.blowup, from
study.json); a stop is taken as seen when t_s <= f T, which the run would have checked
within one stop check (far below 1 % of T). A study run with study.early_verdict holds
only the members that decided each level: a verdict the missing members could turn is
shown as "?" and leaves that level out of the bracket.
"""
import argparse
import csv
import json
import math
import os
import sys
from collections import defaultdict


def read_members(study):
    """[(runs.csv row, (status, t_end, t_run_max))] from runs.csv and each run's
    summary.json; t_end is the stopping time of a stopped member and the blow-up time of a
    failed one."""
    out = []
    with open(os.path.join(study, "runs.csv"), newline="") as f:
        for row in csv.DictReader(f):
            with open(os.path.join(study, row["dir"], "summary.json")) as s:
                cap = json.load(s)["t_run_max"]
            out.append((row, (row["status"], float(row["t_end"]), cap)))
    return out


def read_levels(study):
    """{Θ: [(status, t_end, t_run_max), ...]} (read_members by level)."""
    levels = defaultdict(list)
    for row, member in read_members(study):
        levels[float(row["theta"])].append(member)
    return levels


def mobile_at(members, fraction, rule):
    """The level's verdict under the cap fraction × its own cap, by the study's rule
    {"size", "mobile_fraction", "blowup_mobile"}: None when it has no voter, or when
    members missing from a level of rule["size"] (a study with study.early_verdict
    records only the members that decided each level) could still turn it. A member that
    blew up at t_b still moves under any cap below t_b; past it, it votes moving or not
    at all, as study.blowup says."""
    moving = stopped = 0
    for status, t_end, cap in members:
        ends_before = t_end <= fraction * cap
        if status == "stopped" and ends_before:
            stopped += 1
        elif status == "failed" and ends_before and not rule["blowup_mobile"]:
            continue
        else:
            moving += 1
    voters = moving + stopped
    if voters == 0:
        return None
    f = rule["mobile_fraction"]
    rest = max(0, rule["size"] - len(members))
    margin = moving - f * voters  # the study's test: moving ≥ f · voters
    if margin - f * rest >= -1e-9:
        return True
    if margin + (1.0 - f) * rest < -1e-9:
        return False
    return None


def arrest_rate(members):
    """(k, E): members that stopped, and the summed time observed (t_s or the cap)."""
    k, exposure = 0, 0.0
    for status, t_end, cap in members:
        if status == "failed":
            continue
        if status == "stopped":
            k += 1
            exposure += t_end
        else:
            exposure += cap
    return k, exposure


def bracket(verdicts):
    """(Θc, lo, hi, state) from {Θ: mobile} as the threshold search reports it."""
    static = [t for t, m in verdicts.items() if m is False]
    mobile = [t for t, m in verdicts.items() if m is True]
    if not mobile:
        return (math.nan, max(static), math.nan, "above_range")
    if not static:
        return (math.nan, math.nan, min(mobile), "below_range")
    hi = min(mobile)
    below = [t for t in static if t < hi]
    if not below:
        return (math.nan, math.nan, hi, "below_range")
    lo = max(below)
    state = "gap" if any(t > hi for t in static) else "bracketed"
    return (math.sqrt(lo * hi), lo, hi, state)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study")
    ap.add_argument("--fractions", default="1,0.5,0.25,0.125,0.0625",
                    help="caps as fractions of the study's own (each in (0, 1])")
    args = ap.parse_args(argv[1:])
    fractions = [float(x) for x in args.fractions.split(",")]
    bad = [f for f in fractions if not 0.0 < f <= 1.0]
    if bad:
        sys.exit(f"--fractions: {bad[0]} is out of range; every fraction must lie in (0, 1]")
    levels = read_levels(args.study)
    with open(os.path.join(args.study, "study.json")) as f:
        settings = json.load(f)
    rule = {"size": settings["members"], "mobile_fraction": settings["mobile_fraction"],
            "blowup_mobile": settings["blowup"] == "mobile"}
    if settings.get("early_verdict"):
        print("This study ended levels early (study.early_verdict): a level's missing members make some verdicts "
              "at shorter caps undetermined (?), and its arrest rate counts its recorded members only.\n")

    recorded_path = os.path.join(args.study, "threshold.csv")
    if os.path.exists(recorded_path):  # a threshold study: check the re-derivation against its result
        with open(recorded_path, newline="") as f:
            recorded = next(csv.DictReader(f))
        own = bracket({t: mobile_at(m, 1.0, rule) for t, m in levels.items()})
        if not (math.isclose(own[1], float(recorded["theta_lo"]), rel_tol=1e-6)
                and math.isclose(own[2], float(recorded["theta_hi"]), rel_tol=1e-6)):
            sys.exit(f"{args.study}: re-derived bracket [{own[1]}, {own[2]}] differs from threshold.csv's "
                     f"[{recorded['theta_lo']}, {recorded['theta_hi']}]")
    else:  # a sweep (fixed levels, `sedonset sweep`): nothing to check against
        print("No threshold.csv: a sweep's fixed levels, read the same way.\n")

    print(f"Levels of {args.study} (stopping times in t0; cap = each level's own t_run_max):\n")
    print("| Θ | cap (t0) | stopping times (– = moving at the cap) | "
          + " | ".join(f"mobile at {f:g}·cap" for f in fractions) + " |")
    print("|---|---|---|" + "---|" * len(fractions))
    for theta in sorted(levels):
        members = levels[theta]
        times = sorted(t for status, t, _ in members if status == "stopped")
        shown = ", ".join(f"{t:.0f}" for t in times) + ", –" * (len(members) - len(times))
        cells = " | ".join({True: "yes", False: "no", None: "?"}[mobile_at(members, f, rule)] for f in fractions)
        print(f"| {theta:.4g} | {members[0][2]:.0f} | {shown.lstrip(', ')} | {cells} |")
    print("\nArrest rates (constant-hazard reading, see above):\n")
    print("| Θ | stopped k | observed E (t0) | λ = k/E (1/t0) | median ln 2/λ (t0) | cap (t0) |")
    print("|---|---|---|---|---|---|")
    for theta in sorted(levels):
        k, exposure = arrest_rate(levels[theta])
        rate = k / exposure
        # No arrest: λ < 1.14/E at 68 % (one-sided: exp(−λE) = 0.32), no median.
        shown = f"{rate:.2g} ± {rate / math.sqrt(k):.2g}" if k else f"< {1.14 / exposure:.2g}"
        median = f"{math.log(2) / rate:.0f}" if k else "–"
        print(f"| {theta:.4g} | {k}/{len(levels[theta])} | {exposure:.0f} | {shown} | {median} | "
              f"{levels[theta][0][2]:.0f} |")
    print("\nΘc by cap:\n")
    print("| cap | Θc | bracket | state |")
    print("|---|---|---|---|")
    for f in fractions:
        tc, lo, hi, state = bracket({t: mobile_at(m, f, rule) for t, m in levels.items()})
        print(f"| {f:g} × | {tc:.4g} | [{lo:.4g}, {hi:.4g}] | {state} |")


if __name__ == "__main__":
    main(sys.argv)
