"""The threshold at a stated observation time (MODEL.md §8, "The arrest hazard").

Left: Θc(Re*) of the search (at its runs' length, bracket as error bar), Θc(T) at that
length under the fitted hazard, and Θc(T) at each observation time of threshold.csv
(open markers: T beyond the runs' length, an extrapolation of the law in time, which
VALIDATION.md §a found to hold on the viscous plateau and not on the turbulent one). On
the viscous plateau the curves fan out with T; where no hazard could be fitted there is
no point (nothing is extrapolated). Right: per Re* with a fit, each level's rate at the
fitted shape k, λ_l = (arrests / Σ τ^k)^(1/k) over its members' times at risk τ = t − t_d
(▽: a level without arrest, the 68 % bound 1.14 in place of its count), against the
fitted λ(Θ) = exp(A + bΘ) over the levels the fit used.
"""
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from .common import num, read_csv, save  # noqa: E402

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None


def hazard_range(out_dir):
    """study.hazard_range from the study's config.toml (its default, 0.5, if unreadable)."""
    if tomllib is not None:
        try:
            with open(os.path.join(out_dir, "config.toml"), "rb") as f:
                return float(tomllib.load(f).get("study", {}).get("hazard_range", 0.5))
        except (OSError, ValueError):
            pass
    return 0.5


def observation_times(rows):
    """The T of each theta_c_at_<T>t0 column, sorted."""
    times = []
    for key in rows[0] if rows else []:
        m = re.fullmatch(r"theta_c_at_(.+)t0", key)
        if m:
            times.append((float(m.group(1)), key))
    return sorted(times)


def level_rates(runs, re_star, k, delay):
    """(Θ, λ_l, censored?) per level of one Re* at shape k, from runs.csv."""
    by_theta = {}
    for r in runs:
        if float(r["re_star"]) != re_star or r["status"] not in ("stopped", "moving"):
            continue
        t = float(r["t_stop"]) if r["status"] == "stopped" else float(r["t_end"])
        n, expo = by_theta.get(float(r["theta"]), (0, 0.0))
        by_theta[float(r["theta"])] = (n + (r["status"] == "stopped"), expo + max(t - delay, 0.0) ** k)
    out = []
    for theta, (n, expo) in sorted(by_theta.items()):
        if expo > 0.0:
            out.append((theta, ((n if n else 1.14) / expo) ** (1.0 / k), n == 0))
    return out


def plot_hazard(out_dir):
    rows = read_csv(os.path.join(out_dir, "threshold.csv"))
    runs = read_csv(os.path.join(out_dir, "runs.csv"))
    if "group" in rows[0]:
        rows = [r for r in rows if r["group"] == rows[0]["group"]]  # one group: the first
    rows.sort(key=lambda r: float(r["re_star"]))
    times = observation_times(rows)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.5, 4.5))

    re = np.array([float(r["re_star"]) for r in rows])
    tc = np.array([num(r, "theta_c") for r in rows])
    lo = np.array([num(r, "theta_lo") for r in rows])
    hi = np.array([num(r, "theta_hi") for r in rows])
    lo, hi = np.where(np.isfinite(lo), lo, tc), np.where(np.isfinite(hi), hi, tc)
    ax.errorbar(re, tc, yerr=[tc - lo, hi - tc], fmt="ks-", capsize=3, ms=5, label="search, at its runs' length")
    cap = np.array([num(r, "theta_c_cap") for r in rows])
    cap_err = np.array([num(r, "theta_c_cap_err") for r in rows])
    ok = np.isfinite(cap)
    if ok.any():
        ax.errorbar(re[ok], cap[ok], yerr=cap_err[ok], fmt="o--", color="0.45", capsize=3, ms=4,
                    label="hazard, at the runs' length")
    t_cap = np.array([num(r, "t_cap") for r in rows])
    for j, (t, key) in enumerate(times):
        v = np.array([num(r, key) for r in rows])
        e = np.array([num(r, key + "_err") for r in rows])
        ok = np.isfinite(v)
        col = plt.cm.plasma(0.15 + 0.7 * j / max(1, len(times) - 1))
        if ok.any():
            ax.plot(re[ok], v[ok], "-", color=col, lw=1, label=f"hazard, T = {t:g} t0")
            # Filled: T within the runs' length; open: beyond it, an extrapolation in time.
            for inside in (True, False):
                sel = ok & ((t <= t_cap) == inside)
                if sel.any():
                    ax.errorbar(re[sel], v[sel], yerr=e[sel], fmt="o", color=col, capsize=3, ms=4,
                                mfc=col if inside else "white")
    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.set_xlabel("Re*")
    ax.set_ylabel("Θc")
    ax.set_title("Θc at a stated observation time")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7)

    reach = math.log1p(hazard_range(out_dir))
    fitted = [r for r in rows if r.get("hazard") in ("fitted", "rejected")]
    for j, r in enumerate(fitted):
        col = plt.cm.viridis(j / max(1, len(fitted) - 1))
        k, delay = num(r, "hazard_k"), num(r, "hazard_delay")
        pts = [p for p in level_rates(runs, float(r["re_star"]), k, delay if math.isfinite(delay) else 0.0)
               if abs(math.log(p[0] / num(r, "theta_c"))) <= reach + 1e-12]
        for theta, lam, censored in pts:
            ax2.plot(theta, lam, "v" if censored else "o", color=col, ms=6 if censored else 5,
                     mfc="none" if censored else col)
        if pts:
            th = np.linspace(min(p[0] for p in pts), max(p[0] for p in pts), 50)
            ax2.plot(th, np.exp(num(r, "hazard_A") + num(r, "hazard_b") * th), "-", color=col,
                     label=f"Re* = {float(r['re_star']):g}: k = {k:.2g}, b = {num(r, 'hazard_b'):.3g}"
                     + (" (form rejected)" if r["hazard"] == "rejected" else ""))
    ax2.set_yscale("log")
    ax2.set_xlabel("Θ")
    ax2.set_ylabel("λ (1/t0)")
    ax2.set_title("λ per level (at the fitted k) and λ(Θ) = exp(A + bΘ)")
    ax2.grid(True, which="both", alpha=0.25)
    if fitted:
        ax2.legend(fontsize=7)
    else:
        ax2.text(0.5, 0.5, "no Re* with a fitted hazard\n(threshold.csv's hazard column says why)",
                 ha="center", va="center", transform=ax2.transAxes)
    fig.tight_layout()
    save(fig, out_dir, "hazard")
