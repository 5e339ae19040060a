#!/usr/bin/env python3
"""What study.early_verdict would have saved on finished threshold studies
(docs/PERFORMANCE.md, "What a study costs").

    bench/validation/early_verdict_savings.py STUDY_DIR [STUDY_DIR ...]

For each level, in member order, it finds the first members 0 … j − 1 whose outcomes
fix the level's verdict whatever the others would give (the rule of study.early_verdict,
read from study.json), and sums the wall seconds of the members past them. Members that
were running when a level was decided also cost their time up to the stop, so this is
an upper bound on the saving. It reads records only and runs nothing.
"""
import csv
import json
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from validation_caps import mobile_at  # noqa: E402  (the same verdict rule, missing members included)


def savings(study):
    with open(os.path.join(study, "study.json")) as f:
        settings = json.load(f)
    size = settings["members"]
    rule = {"size": size, "mobile_fraction": settings["mobile_fraction"],
            "blowup_mobile": settings["blowup"] == "mobile"}
    levels = defaultdict(dict)
    with open(os.path.join(study, "runs.csv"), newline="") as f:
        for row in csv.DictReader(f):
            key = (row.get("group", ""), row["re_star"], row["theta"])
            levels[key][int(row["member"])] = row
    total = past = 0.0
    for members in levels.values():
        walls = [float(members[m]["wall_seconds"]) for m in sorted(members)]
        total += sum(walls)
        for j in range(1, len(walls) + 1):
            # A member's outcome at its own cap: fraction 1, its own t_end and cap.
            prefix = [(members[m]["status"], float(members[m]["t_end"]), float(members[m]["t_end"]))
                      for m in range(j)]
            if mobile_at(prefix, 1.0, rule) is not None:
                past += sum(walls[j:])
                break
    return total, past


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    print("| study | core-s | past the deciding prefix |")
    print("|---|---|---|")
    for study in argv[1:]:
        total, past = savings(study)
        print(f"| {study} | {total:.0f} | {past:.0f} ({100 * past / total:.0f} %) |")


if __name__ == "__main__":
    main(sys.argv)
