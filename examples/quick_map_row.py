#!/usr/bin/python3
"""One row of the quick map (README "The quick map"), from Python: the threshold search of
S-1-quick at Re* = 67, then a plot of what the search saw at each Θ level (the fraction of
members still moving at the end of their runs, and their mean flux) with the bracket it
found. About 2 minutes on 2 cores; rerunning reuses every finished run.

    PYTHONPATH=build/python /usr/bin/python3 examples/quick_map_row.py [OUT]

The row printed is the quick map's Re* = 67 row: Θc = 0.04788 [0.04585, 0.05]."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import sedonset  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "runs/quick-map-row"
config = sedonset.Config("S-1-quick")
(row,) = sedonset.threshold(config, re_star=[67], out=out)
print(f"Re* = {row['re_star']:g}: Θc = {row['theta_c']:.4g} [{row['theta_lo']:.4g}, {row['theta_hi']:.4g}] "
      f"({row['state']}, {row['runs']:g} runs)")

with open(f"{out}/levels.csv") as f:
    levels = sorted((float(r["theta"]), float(r["fraction_moving"]), float(r["mean_q_moving"] or 0.0))
                    for r in csv.DictReader(f))
theta, moving, q = zip(*levels)
fig, ax = plt.subplots(figsize=(5.5, 3.6))
ax.plot(theta, moving, "o-", color="tab:blue", label="fraction of members moving")
ax.axvspan(row["theta_lo"], row["theta_hi"], color="0.85", label="final bracket")
ax.axhline(0.5, color="0.5", lw=0.8, ls=":")
ax.set_xscale("log")
ax.set_xlabel("Θ")
ax.set_ylabel("fraction moving")
ax.set_ylim(-0.05, 1.05)
ax2 = ax.twinx()
ax2.plot(theta, q, "s--", color="tab:orange", label="mean q* of the moving")
ax2.set_ylabel("q* (moving members)")
handles = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
ax.legend(handles=handles, loc="center left", fontsize=8)
ax.set_title(f"S-1-quick, Re* = 67: Θc = {row['theta_c']:.4g}")
fig.tight_layout()
fig.savefig(f"{out}/quick_map_row.png", dpi=120)
print(f"wrote {out}/quick_map_row.png")
