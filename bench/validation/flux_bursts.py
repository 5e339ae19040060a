#!/usr/bin/env python3
"""Whether transport near threshold is intermittent (docs/EXTENSIONS.md): bursts of the
bed's flux in one or more runs' timeseries.csv, as Gonzalez et al. (2016) read flume
records. A burst is a maximal stretch of samples with q* > THRESHOLD; between two bursts
the bed is quiescent.

    bench/validation/flux_bursts.py [--threshold Q] [--skip T] [--csv OUT.csv] [--plot OUT.png] RUN_DIR ...

Each RUN_DIR holds a run's timeseries.csv (a threshold study's members are
STUDY/runs/re_<Re*>/theta_<Θ>/m<k>). Samples before --skip T (t0, default 0: the
settling transient can be left out) are dropped. The threshold Q defaults to 5 % of the
pooled mean flux of the runs. Prints, pooled over the runs: the intermittency factor
(the fraction of the time with q* > Q), the number of bursts, and the median, 90th
percentile and largest of the burst durations (t0), of their sizes ∫ q* dt (D²·…, the
flux's unit times t0) and of the quiescent gaps; --csv writes one line per burst
(run, start, duration, size, peak), --plot the complementary distributions of durations
and sizes on log axes. A bed that moves all the time has one burst per run and factor 1;
an intermittent one many bursts and a factor below 1 with broad distributions. Standard
library for the numbers; --plot needs matplotlib (Debian python3-matplotlib, seen by
/usr/bin/python3).
"""
import argparse
import csv
import os
import sys


def read_series(run_dir, skip):
    path = os.path.join(run_dir, "timeseries.csv")
    try:
        with open(path, newline="") as f:
            rows = [(float(r["t"]), float(r["q_star"])) for r in csv.DictReader(f)]
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"{path}: {e}")
    return [(t, q) for t, q in rows if t >= skip]


def bursts_of(series, threshold):
    """[(start, duration, size, peak)] of the stretches with q > threshold, and the
    quiescent gaps between them; sample k stands for [t_k, t_k+1) (the last for the mean
    interval), so durations and sizes are sums over samples."""
    if len(series) < 2:
        return [], [], 0.0, 0.0
    dts = [series[k + 1][0] - series[k][0] for k in range(len(series) - 1)]
    dts.append(sum(dts) / len(dts))
    out, gaps, active, total = [], [], 0.0, sum(dts)
    cur, last_end = None, None
    for (t, q), dt in zip(series, dts):
        if q > threshold:
            active += dt
            if cur is None:
                if last_end is not None:
                    gaps.append(t - last_end)
                cur = [t, 0.0, 0.0, q]
            cur[1] += dt
            cur[2] += q * dt
            cur[3] = max(cur[3], q)
        elif cur is not None:
            out.append(tuple(cur))
            last_end = cur[0] + cur[1]
            cur = None
    if cur is not None:
        out.append(tuple(cur))
    return out, gaps, active, total


def quantile(xs, p):
    if not xs:
        return float("nan")
    s = sorted(xs)
    return s[min(len(s) - 1, int(p * len(s)))]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--threshold", type=float, help="q* above which the bed transports (default: 5 %% of the mean)")
    ap.add_argument("--skip", type=float, default=0.0, help="t0 dropped at the start of each run")
    ap.add_argument("--csv", help="one line per burst")
    ap.add_argument("--plot", help="complementary distributions of durations and sizes")
    a = ap.parse_args(argv[1:])
    series = {r: read_series(r, a.skip) for r in a.runs}
    samples = [q for s in series.values() for _, q in s]
    if not samples:
        sys.exit("no samples after --skip in the runs given")
    threshold = a.threshold if a.threshold is not None else 0.05 * sum(samples) / len(samples)
    bursts, gaps, active, total = [], [], 0.0, 0.0
    for run, s in series.items():
        b, g, act, tot = bursts_of(s, threshold)
        bursts += [(run,) + x for x in b]
        gaps += g
        active += act
        total += tot
    dur = [b[2] for b in bursts]
    size = [b[3] for b in bursts]
    print(f"runs: {len(series)}, time observed: {total:.6g} t0, threshold q* > {threshold:.4g}")
    print(f"intermittency factor: {active / total if total else float('nan'):.3f}, bursts: {len(bursts)}")
    print("| quantity | median | 90 % | largest |")
    print("|---|---|---|---|")
    for name, xs in (("burst duration (t0)", dur), ("burst size ∫q* dt", size), ("quiescent gap (t0)", gaps)):
        print(f"| {name} | {quantile(xs, 0.5):.4g} | {quantile(xs, 0.9):.4g} | {max(xs) if xs else float('nan'):.4g} |")
    if a.csv:
        with open(a.csv + ".part", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run", "start", "duration", "size", "peak"])
            w.writerows(bursts)
        os.replace(a.csv + ".part", a.csv)
    if a.plot and bursts:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(8.5, 3.4))
        for ax, xs, label in ((axes[0], dur, "burst duration (t0)"), (axes[1], size, "burst size ∫q* dt")):
            s = sorted(x for x in xs if x > 0)
            ax.loglog(s, [1.0 - k / len(s) for k in range(len(s))], "o", ms=3)
            ax.set_xlabel(label)
            ax.set_ylabel("P(≥ x)")
            ax.grid(True, which="both", alpha=0.25)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)


if __name__ == "__main__":
    main(sys.argv)
