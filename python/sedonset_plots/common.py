"""Shared by the plots: CSV reading, atomic saving, legend names, plain log axes."""
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.ticker  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else float("nan")


def save(fig, out_dir, stem):
    for ext in ("png", "svg"):
        path = os.path.join(out_dir, f"{stem}.{ext}")
        tmp = path + ".part"
        fig.savefig(tmp, format=ext, dpi=150, bbox_inches="tight")
        os.replace(tmp, path)  # never a half-written plot


def study_name(d):
    """A study folder's name for a legend: its source preset or config, else the folder."""
    try:
        with open(os.path.join(d, "study.json")) as f:
            src = json.load(f).get("source", "")
        if src:
            return os.path.splitext(os.path.basename(src))[0]
    except (OSError, ValueError):
        pass
    return os.path.basename(os.path.normpath(d))


def log_axes_plain(*axes):
    for ax in axes:
        for a in (ax.xaxis, ax.yaxis):
            a.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            a.set_minor_formatter(matplotlib.ticker.NullFormatter())
