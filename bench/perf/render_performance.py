#!/usr/bin/env python3
"""Render docs/PERFORMANCE.md's tables from the CSV records under docs/data/perf/.

    python3 bench/perf/render_performance.py [--check] [PAGE]

Each table of the page sits between two markers,

    <!-- render: KIND path/to/record.csv -->
    … (made by this script: do not edit by hand)
    <!-- end render -->

and is made anew from its record: KIND is `compare_lammps` (bench/perf/compare_lammps.sh
with CSV=…), `ab` (bench/perf/ab.sh's fourth argument), `benchmark` (Google Benchmark's
--benchmark_format=csv from build/sedonset_bench), `profile` (bench/perf/profile_rows.py)
or `roofline` (a machine's folder: its compare_lammps.csv and roofline.csv with the
operation counts of docs/data/perf/counts.csv). The records are the data; the page is
only their rendering. --check exits 1, naming the table, when the page is not what its
records give (a test runs it). Standard library only.
"""
import csv
import os
import re
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
MARK = re.compile(r"<!-- render: (\w+) (\S+) -->\n(.*?)<!-- end render -->", re.S)


def rows_of(path):
    with open(os.path.join(ROOT, path), newline="") as f:
        return list(csv.DictReader(f))


def rate(x):
    """Particle-steps/s as 10^7 with three significant figures."""
    return f"{float(x) / 1e7:.3g}"


def scene(r):
    kind = "Cundall–Strack, fluid off" if r["friction"] != "none" else "fluid off"
    return f"{r['dim']}D {kind}"


def compare_lammps(path):
    rows = rows_of(path)
    first = rows[0]
    out = [f"Made on {first['date']} from commit {first['commit']} ({first['cpu']}; LAMMPS {first['lammps']}), "
           f"{first['repeats']} repeats per row, one core. Rates in 10^7 particle-steps/s; each ratio is the "
           "median of the repeats' own ratios; the last column lists them (fluid off / full model).", "",
           "| bed | N | sedonset, fluid off | LAMMPS | ratio | sedonset, full model | ratio | each repeat |",
           "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {scene(r)} | {r['n']} | {rate(r['sedonset_rate'])} | {rate(r['lammps_rate'])} | "
                   f"**{r['ratio']}×** | {rate(r['full_model_rate'])} | {r['full_model_ratio']}× | "
                   f"{r['repeat_ratios']} |")
    return "\n".join(out) + "\n"


def ab(path):
    rows = rows_of(path)
    out = ["| bed | pairs | old | new | new ÷ old | range |", "|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['row']} | {r['pairs']} | {rate(r['old_rate'])} | {rate(r['new_rate'])} | "
                   f"{float(r['ratio']):.3f} | {float(r['ratio_min']):.3f}–{float(r['ratio_max']):.3f} |")
    return "\n".join(out) + "\n"


def benchmark(path):
    # Google Benchmark's CSV begins with context lines before its header.
    with open(os.path.join(ROOT, path), newline="") as f:
        lines = f.read().splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("name,"))
    out = ["| benchmark (median of the repetitions) | time per iteration | throughput |", "|---|---|---|"]
    for r in csv.DictReader(lines[start:]):
        if not r["name"].endswith("_median"):
            continue
        if r.get("bytes_per_second"):
            rate_ = f"{float(r['bytes_per_second']) / 1e9:.0f} GB/s"
        elif r.get("items_per_second"):
            rate_ = f"{1e9 / float(r['items_per_second']):.2f} ns per item"
        else:
            rate_ = "–"
        out.append(f"| `{r['name'][:-len('_median')]}` | {float(r['real_time']):.4g} {r['time_unit']} | {rate_} |")
    return "\n".join(out) + "\n"


def profile(path):
    rows = rows_of(path)
    beds = list(dict.fromkeys(r["bed"] for r in rows))
    share = {(r["bed"], r["stage"]): r["share"] for r in rows}
    # Stages by their largest share, "other" last.
    stages = sorted(dict.fromkeys(r["stage"] for r in rows),
                    key=lambda st: (st == "other", -max(float(share.get((b, st), 0)) for b in beds)))
    out = ["| stage | " + " | ".join(beds) + " |", "|---|" + "---|" * len(beds)]
    for st in stages:
        out.append(f"| {st} | " + " | ".join(f"{share[(b, st)]} %" if (b, st) in share else "–" for b in beds) + " |")
    return "\n".join(out) + "\n"


def benchmark_rows(path):
    with open(os.path.join(ROOT, path), newline="") as f:
        lines = f.read().splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("name,"))
    return list(csv.DictReader(lines[start:]))


def roofline(folder):
    """Per bed: the measured ns per particle-step against two floors counted from the
    operations (roots with divisions, bytes streamed) at this machine's measured
    throughputs: the arithmetic floor (scalar and 8-lane roots) and the memory floor
    (the STREAM-triad bandwidth of the cache level the bed's working set sits in)."""
    bench = {r["name"]: r for r in benchmark_rows(os.path.join(folder, "roofline.csv"))}

    def ns(name):  # time per item, ns
        return 1e9 / float(bench[name]["items_per_second"])

    def gbs(name):  # bytes per second, GB/s
        return float(bench[name]["bytes_per_second"]) / 1e9
    scalar, vector = ns("BM_RootDivide/0_median"), ns("BM_RootDivide/1_median")
    bw = {"L2": gbs("BM_Triad/524288_median"), "L3": gbs("BM_Triad/16777216_median"),
          "DRAM": gbs("BM_Triad/402653184_median")}
    rates = {}
    for r in rows_of(os.path.join(folder, "compare_lammps.csv")):
        rates[(r["dim"], r["n"], r["friction"], "fluid off")] = float(r["sedonset_rate"])
        if r["friction"] == "none":
            rates[(r["dim"], r["n"], "none", "full model")] = float(r["full_model_rate"])
    out = [f"Throughputs: {scalar:.2f} ns per root and division one lane at a time, {vector:.2f} ns in 8 lanes "
           f"(`BM_RootDivide`); triad bandwidth {bw['L2']:.0f} GB/s (512 KiB), {bw['L3']:.0f} GB/s (16 MiB), "
           f"{bw['DRAM']:.0f} GB/s (384 MiB) (`BM_Triad`).", "",
           "| bed | N | measured ns per particle-step | arithmetic floor, ns (scalar / 8 lanes) | memory floor, ns "
           "| share of the scalar floor reached |", "|---|---|---|---|---|---|"]
    for c in rows_of("docs/data/perf/counts.csv"):
        key = (c["dim"], c["n"], c["friction"], c["model"])
        if key not in rates:
            continue
        measured = 1e9 / rates[key]
        roots, bytes_ = float(c["roots"]), float(c["bytes"])
        levels = c["level"].split("-")
        mem = " – ".join(f"{bytes_ / bw[lv]:.1f} ({lv})" for lv in levels)
        label = f"{c['dim']}D {c['model']}" + (", Cundall–Strack" if c["friction"] != "none" else "")
        out.append(f"| {label} | {c['n']} | {measured:.1f} | {roots * scalar:.1f} / {roots * vector:.1f} | {mem} | "
                   f"{100 * roots * scalar / measured:.0f} % |")
    return "\n".join(out) + "\n"


KINDS = {"compare_lammps": compare_lammps, "ab": ab, "benchmark": benchmark, "profile": profile, "roofline": roofline}


def render(text):
    def one(m):
        kind, path = m.group(1), m.group(2)
        if kind not in KINDS:
            sys.exit(f"render_performance.py: unknown table kind {kind} (known: {', '.join(KINDS)})")
        return f"<!-- render: {kind} {path} -->\n{KINDS[kind](path)}<!-- end render -->"
    return MARK.sub(one, text)


def main():
    args = sys.argv[1:]
    check = "--check" in args
    args = [a for a in args if a != "--check"]
    page = args[0] if args else os.path.join(ROOT, "docs", "PERFORMANCE.md")
    with open(page) as f:
        text = f.read()
    new = render(text)
    if check:
        if new != text:
            stale = [m.group(2) for m, n in zip(MARK.finditer(text), MARK.finditer(new)) if m.group(0) != n.group(0)]
            sys.exit(f"{page}: tables out of date with their records: {', '.join(stale) or 'markers changed'} "
                     "(run bench/perf/render_performance.py)")
        return
    if new != text:
        with open(page + ".part", "w") as f:
            f.write(new)
        os.replace(page + ".part", page)


if __name__ == "__main__":
    main()
