#!/usr/bin/env python3
"""The verdict on each claim of the study that VALIDATION.md §b tests (MODEL.md §11), at
ten members on two seed sets, from the `claims` section of bench/validation/validation.sh;
beside it, the verdicts that five-member searches give (bench/validation/
validation_pairs.py's rule) on today's code and as first recorded.

    python3 bench/validation/validation_claims.py CLAIMS_CSV [SENSITIVITY_CSV NOISE_CSV
                                                  RECORDED_SENSITIVITY_CSV RECORDED_NOISE_CSV]

CLAIMS_CSV rows are named "SETTING, seeds A–B". Per Re* and seed set s, the change of a
setting is d_s = ln(Θc_setting,s / Θc_base,s), against the base on the same seeds. The
noise σ is the sample standard deviation of ln Θc over the base's seed sets (four sets
of ten members). Each d_s has the noise of two estimates, √2 σ, so the mean of the two
sets' changes has σ; the change counts as beyond noise when |mean d| > 2σ (two standard
deviations). A claim ("insensitive to …") is supported when no row that tests it moves
beyond noise at either Re*. Standard library only.
"""
import csv
import math
import os
import re
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import validation_pairs  # noqa: E402  (the claims and the five-member rule)


def read_claims(path):
    """setting -> seed set -> Re* -> Θc (bracketed rows only); settings in file order."""
    rows = defaultdict(lambda: defaultdict(dict))
    order = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            m = re.match(r"^(.*), seeds (\S+)$", r["setting"])
            if not m or r["state"] != "bracketed":
                continue
            setting, seeds = m.group(1), m.group(2)
            if setting not in order:
                order.append(setting)
            rows[setting][seeds][float(r["re_star"])] = float(r["theta_c"])
    return order, rows


def sigma_of(values):
    logs = [math.log(v) for v in values]
    if len(logs) < 2:
        return None
    mean = sum(logs) / len(logs)
    return math.sqrt(sum((x - mean) ** 2 for x in logs) / (len(logs) - 1))


def five_member_verdicts(sens_path, noise_path):
    """setting -> (supported?, changes text) by validation_pairs.py's rule, or {}."""
    if not (sens_path and os.path.exists(sens_path) and os.path.exists(noise_path)):
        return {}
    order, rows = validation_pairs.read(sens_path)
    _, noise = validation_pairs.read(noise_path)
    res = sorted({re_ for s in rows.values() for re_ in s})
    sig = {}
    for re_ in res:
        sig[re_] = sigma_of([validation_pairs.theta(s[re_]) for s in noise.values() if validation_pairs.theta(s.get(re_))])
    base = rows.get("base", {})
    out = {}
    for setting in order:
        if setting == "base" or not validation_pairs.claim_of(setting):
            continue
        beyond, changes = [], []
        for re_ in res:
            t, tb = validation_pairs.theta(rows[setting].get(re_)), validation_pairs.theta(base.get(re_))
            if t is None or tb is None or sig.get(re_) is None:
                continue
            d = math.log(t / tb)
            changes.append(f"{100 * (t / tb - 1):+.0f} %")
            beyond.append(abs(d) > 2 * math.sqrt(2) * sig[re_])
        out[setting] = ("no" if any(beyond) else "yes", ", ".join(changes))
    return out


def main():
    args = sys.argv[1:]
    if len(args) not in (1, 5):
        sys.exit(__doc__)
    order, rows = read_claims(args[0])
    today = five_member_verdicts(*args[1:3]) if len(args) == 5 else {}
    recorded = five_member_verdicts(*args[3:5]) if len(args) == 5 else {}
    base = rows.get("base", {})
    res = sorted({re_ for s in rows.values() for sets in s.values() for re_ in sets})
    sigma = {re_: sigma_of([sets[re_] for sets in base.values() if re_ in sets]) for re_ in res}
    print("Noise of a ten-member Θc: " + ", ".join(
        f"σ(ln Θc) = {sigma[re_]:.3f} at Re* = {re_:g} ({sum(1 for s in base.values() if re_ in s)} base seed sets)"
        if sigma[re_] is not None else f"not measured at Re* = {re_:g}" for re_ in res))
    print()
    head = " | ".join(f"Re* = {re_:g}: Θc per seed set, change" for re_ in res)
    print(f"| setting | {head} | beyond noise? | claim tested | supported, ten members | five members today | five members recorded |")
    print("|---|" + "---|" * len(res) + "---|---|---|---|---|")
    by_claim = defaultdict(list)
    for setting in order:
        cells, beyond = [], []
        for re_ in res:
            sets = [s for s in rows[setting] if re_ in rows[setting][s] and re_ in base.get(s, {})]
            thetas = " / ".join(f"{rows[setting][s][re_]:.3g}" for s in sets)
            if setting == "base" or not sets:
                cells.append(thetas or "not run")
                beyond.append(None)
                continue
            d = [math.log(rows[setting][s][re_] / base[s][re_]) for s in sets]
            mean = sum(d) / len(d)
            cells.append(f"{thetas}, {100 * (math.exp(mean) - 1):+.0f} %")
            beyond.append(abs(mean) > 2 * sigma[re_] if sigma[re_] is not None and len(d) >= 2 else None)
        claim = validation_pairs.claim_of(setting)
        flag = "–" if setting == "base" else ", ".join("?" if b is None else ("yes" if b else "no") for b in beyond)
        if setting == "base" or not claim:
            verdict = "–"
        elif any(b for b in beyond if b):
            verdict = "no"
        elif all(b is not None for b in beyond):
            verdict = "yes"
        else:
            verdict = "not yet"
        if claim and setting != "base":
            by_claim[claim].append(verdict)
        t5 = today.get(setting, ("–", ""))
        r5 = recorded.get(setting, ("–", ""))
        print(f"| {setting} | {' | '.join(cells)} | {flag} | {claim or '–'} | {verdict} | "
              f"{t5[0]} ({t5[1]}) | {r5[0]} ({r5[1]}) |".replace(" ()", ""))
    print()
    for claim, verdicts in by_claim.items():
        v = "no" if "no" in verdicts else ("yes" if all(x == "yes" for x in verdicts) else "not yet")
        print(f"- {claim}: supported at ten members: {v}")


if __name__ == "__main__":
    main()
