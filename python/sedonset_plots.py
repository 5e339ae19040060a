#!/usr/bin/env python3
"""Plots of sedonset's study outputs (matplotlib, numpy; Debian python3-matplotlib).

    sedonset_plots.py shields DIR [--convention study|stokes]
        DIR/threshold.csv + DIR/shields_fits.csv -> DIR/shields.png, DIR/shields.svg
    sedonset_plots.py sweep DIR
        DIR/sweep.csv -> DIR/sweep.png, DIR/sweep.svg
    sedonset_plots.py plateaus DIR
        DIR/plateaus.csv -> DIR/plateaus.png, .svg: Θc at each Re* against μ and μ_eff
    sedonset_plots.py weibull DIR
        DIR/weibull.csv, weibull_collapse.csv, tm.csv -> DIR/weibull.png, .svg: the
        collapse of the Θ_f distributions with the fitted Weibull, mean excess against
        size with the fitted slope and −1/α, and t_m against Θ_f
    sedonset_plots.py lift DIR
        DIR/lift.csv -> DIR/lift.png, .svg: Θc(Re*) per λ with the fitted law, and
        1/Θc(λ) − 1/Θc(0) against λ with slope c
    sedonset_plots.py hysteresis DIR
        DIR/hysteresis.csv -> DIR/hysteresis.png, .svg: Θc(Re*) from cessation per e_n,
        the onset level (mean Θ_f of the ramps) drawn over it
    sedonset_plots.py profiles DIR
        DIR/profiles_at_threshold.csv, profiles_by_re.csv -> DIR/profiles.png, .svg:
        φ(z), v_x(z), a_x/(Θ g') at Θ ≈ Θc, and z_max, the mobile layer's velocity
        ratio and acceleration against Re*
    sedonset_plots.py movie RUN_DIR
        RUN_DIR/trajectory.xyz as movie.mp4 (ffmpeg) or movie.gif, and movie-strip.png
    sedonset_plots.py bed FILE.xyz OUT_STEM
        a 2D bed from a run's final.xyz (asperity clusters drawn asperity by asperity)
        -> OUT_STEM.png, OUT_STEM.svg

`sedonset threshold` and `sedonset sweep` call this themselves (the binary carries a
copy); `sedonset plot shields|sweep DIR` redraws from the CSV files.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402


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


def plot_shields(out_dir, convention, compare=()):
    rows = read_csv(os.path.join(out_dir, "threshold.csv"))
    if compare:
        # One curve per study folder (each of its groups prefixed by the study's name).
        for r in rows:
            r["group"] = study_name(out_dir) + (": " + r["group"] if r.get("group") else "")
        for d in compare:
            for r in read_csv(os.path.join(d, "threshold.csv")):
                r["group"] = study_name(d) + (": " + r["group"] if r.get("group") else "")
                rows.append(r)
    fits = read_csv(os.path.join(out_dir, "shields_fits.csv"))
    fig, ax = plt.subplots(figsize=(7, 4.8))
    styles = ["-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1))]
    by_fit = {}
    for r in fits:
        by_fit.setdefault((r["fit"], r["label"]), []).append((float(r["re_star"]), float(r["theta_c"])))
    for k, ((fit, label), pts) in enumerate(by_fit.items()):
        pts = np.array(pts)
        ax.plot(pts[:, 0], pts[:, 1], linestyle=styles[k % len(styles)], color=plt.cm.Dark2(k % 8), lw=1.1,
                alpha=0.8, label=label)
    col = "re_star_" + convention
    re = np.array([num(r, col) for r in rows])
    tc = np.array([num(r, "theta_c") for r in rows])
    lo = np.array([num(r, "theta_lo") for r in rows])
    hi = np.array([num(r, "theta_hi") for r in rows])
    state = [r["state"] for r in rows]
    # A --vary study (threshold.csv with a group column) gets one curve per group; the
    # independent fit estimates are drawn for a single curve only, to keep it legible.
    groups = []
    for r in rows:
        if r.get("group", "") not in groups:
            groups.append(r.get("group", ""))
    for gi, g in enumerate(groups):
        in_g = np.array([r.get("group", "") == g for r in rows])
        color = "C3" if len(groups) == 1 else plt.cm.tab10(gi % 10)
        name = "sedonset: Θc (bracket)" if len(groups) == 1 else g.replace("_", ", ")
        ok = in_g & np.array([s == "bracketed" for s in state])
        # Groups at the same Re* are set a little apart so that every bracket shows.
        shift = 1.0 + 0.04 * (gi - 0.5 * (len(groups) - 1))
        if ok.any():
            ax.errorbar(re[ok] * shift, tc[ok], yerr=[tc[ok] - lo[ok], hi[ok] - tc[ok]], fmt="o", color=color, ms=6,
                        capsize=3, label=name, zorder=5, ls="-" if len(groups) > 1 else "none", lw=1)
        for flag, marker, text in (("below_range", "v", "Θc below search range"),
                                   ("above_range", "^", "Θc above search range")):
            sel = in_g & np.array([s == flag for s in state])
            if sel.any():
                ax.plot(re[sel] * shift, tc[sel], marker, color=color, ms=7, ls="none",
                        label=text if len(groups) == 1 else None)
    # Points whose final bracket holds blown-up members (counted as moving, or left out,
    # by study.blowup): the verdict there leaned on runs whose contacts were too soft.
    failed = np.array([np.nansum([num(r, "failed_lo"), num(r, "failed_hi")]) for r in rows])
    sel = failed > 0
    if sel.any():
        ax.plot(re[sel], tc[sel], "x", color="k", ms=11, mew=1.6, ls="none", zorder=6,
                label="bracket holds blown-up runs")
    for key, err, marker, text in (("theta_c_flux", "theta_c_flux_err", "s", "fit of q → 0"),
                                   ("theta_c_tstop", "theta_c_tstop_err", "D", "fit of t_s divergence")):
        if len(groups) > 1:
            break
        v = np.array([num(r, key) for r in rows])
        e = np.array([num(r, err) for r in rows])
        sel = np.isfinite(v)
        if sel.any():
            ax.errorbar(re[sel] * (1.06 if marker == "s" else 0.94), v[sel], yerr=e[sel], fmt=marker, mfc="none",
                        color="C0" if marker == "s" else "C2", ms=5, capsize=2, label=f"sedonset: {text}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    # The model's points set the range; steep fits (van Rijn's 0.24/D*) must not squash it.
    vals = np.concatenate([tc[np.isfinite(tc)], lo[np.isfinite(lo) & (lo > 0)], hi[np.isfinite(hi) & (hi > 0)]])
    if vals.size:
        ax.set_ylim(min(0.02, vals.min() / 1.5), max(0.4, vals.max() * 1.5))
    # Θc spans one decade: label it at 0.02, 0.05, 0.1, 0.2 … rather than at 10^-1 alone.
    ax.yaxis.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    name = {"study": "study convention, √3 τ_ν/τ_Θ", "stokes": "u*D/ν for the grain's Stokes drag"}[convention]
    ax.set_xlabel(f"Re* ({name})")
    ax.set_ylabel("Θc")
    ax.set_title("Critical Shields number: cessation threshold of the model")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7, loc="best")
    save(fig, out_dir, "shields-compare" if compare else "shields")


def plot_sweep(out_dir):
    rows = read_csv(os.path.join(out_dir, "sweep.csv"))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    res = sorted({float(r["re_star"]) for r in rows})
    for k, re in enumerate(res):
        sel = sorted((r for r in rows if float(r["re_star"]) == re), key=lambda r: float(r["theta"]))
        th = np.array([float(r["theta"]) for r in sel])
        q, dq = np.array([num(r, "mean_q_moving") for r in sel]), np.array([num(r, "sem_q_moving") for r in sel])
        ts, dts = np.array([num(r, "mean_t_stop") for r in sel]), np.array([num(r, "sem_t_stop") for r in sel])
        a1.errorbar(th, q, yerr=np.nan_to_num(dq), fmt="o-", color=f"C{k}", ms=4, capsize=2, label=f"Re* = {re:g}")
        a2.errorbar(th, ts, yerr=np.nan_to_num(dts), fmt="o-", color=f"C{k}", ms=4, capsize=2, label=f"Re* = {re:g}")
    a1.set_xlabel("Θ")
    a1.set_ylabel("mean q / sqrt(g'D³) of moving runs")
    a1.set_yscale("log")
    a2.set_xlabel("Θ")
    a2.set_ylabel("mean stopping time t_s of stopped runs (t0)")
    a2.set_yscale("log")
    for a in (a1, a2):
        a.grid(True, which="both", alpha=0.25)
        a.legend(fontsize=7)
    fig.tight_layout()
    save(fig, out_dir, "sweep")


def plot_plateaus(out_dir):
    rows = read_csv(os.path.join(out_dir, "plateaus.csv"))
    res = sorted({float(r["re_star"]) for r in rows})
    fig, axes = plt.subplots(1, len(res), figsize=(5 * len(res), 4), squeeze=False)
    markers = {2: "s", 3: "^", 4: "D", 5: "p"}
    for ax, re in zip(axes[0], res):
        sel = [r for r in rows if float(r["re_star"]) == re]
        for kind, xkey, label in (("cundall-strack", "mu", "Cundall–Strack: Θc against μ"),):
            pts = sorted((float(r[xkey]), num(r, "theta_c"), num(r, "theta_lo"), num(r, "theta_hi"))
                         for r in sel if r["friction"] == kind)
            if pts:
                x, tc, lo, hi = (np.array(v) for v in zip(*pts))
                lo = np.where(np.isfinite(lo), lo, tc)
                hi = np.where(np.isfinite(hi), hi, tc)
                ax.errorbar(np.maximum(x, 1e-5), tc, yerr=[tc - lo, hi - tc], fmt="o-", color="C0", capsize=3,
                            label=label)
        for n in sorted({int(r["asperities"]) for r in sel if r["friction"] == "asperity"}):
            pts = sorted((float(r["mu_eff"]), num(r, "theta_c"), num(r, "theta_lo"), num(r, "theta_hi"))
                         for r in sel if r["friction"] == "asperity" and int(r["asperities"]) == n)
            x, tc, lo, hi = (np.array(v) for v in zip(*pts))
            lo = np.where(np.isfinite(lo), lo, tc)
            hi = np.where(np.isfinite(hi), hi, tc)
            ax.errorbar(x, tc, yerr=[tc - lo, hi - tc], fmt=markers.get(n, "o"), color=f"C{n}", capsize=3, ms=6,
                        label=f"asperities n = {n}: against μ_eff")
        ax.set_xscale("log")
        ax.set_xlabel("μ (Cundall–Strack) or μ_eff (asperity clusters)")
        ax.set_ylabel("Θc")
        ax.set_title(f"Re* = {re:g}")
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, out_dir, "plateaus")


def plot_weibull(out_dir):
    rows = read_csv(os.path.join(out_dir, "weibull.csv"))
    coll = read_csv(os.path.join(out_dir, "weibull_collapse.csv"))
    tm = read_csv(os.path.join(out_dir, "tm.csv"))
    res = sorted({float(r["re_star"]) for r in rows})
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.3))
    ax_c, ax_s, ax_t = axes
    axis = rows[0]["size_axis"] if rows else "length"
    size_name = {"length": "W / D", "fill": "fill height H / D"}.get(axis, "lx / D")
    for ri, re in enumerate(res):
        rr = [r for r in rows if float(r["re_star"]) == re]
        alpha = num(rr[0], "alpha")
        sizes = sorted({float(r["size"]) for r in rr})
        cmap = plt.cm.viridis
        for k, w in enumerate(sizes):
            pts = [(float(c["excess_over_mean"]), float(c["cdf"])) for c in coll
                   if float(c["re_star"]) == re and float(c["size"]) == w]
            if not pts:
                continue
            pts = np.array(sorted(pts))
            ax_c.step(pts[:, 0], pts[:, 1], where="post", color=cmap(k / max(1, len(sizes) - 1)), lw=1.2,
                      label=f"{size_name.split()[0]} = {w:g}" + (f", Re* = {re:g}" if len(res) > 1 else ""))
        # The fitted law in the rescaled variable y = x/<x>: C = 1 - exp(-(y Γ(1 + 1/α))^α).

        y = np.linspace(0, max(3.0, max((float(c["excess_over_mean"]) for c in coll), default=3.0)), 300)
        g = math.gamma(1.0 + 1.0 / alpha)
        ax_c.plot(y, 1 - np.exp(-(y * g) ** alpha), "k--", lw=1.3, label=f"Weibull, α = {alpha:.3g}")
        # Mean excess against size, with the fitted slope and the weakest-link -1/α.
        ws = np.array([float(r["size"]) for r in rr])
        me = np.array([num(r, "mean_excess") for r in rr])
        ax_s.loglog(ws, me, "o", color=plt.cm.Dark2(ri % 8), label=f"Re* = {re:g}")
        slope = num(rr[0], "slope")
        if np.isfinite(slope) and len(ws) > 1:
            c0 = np.exp(np.mean(np.log(me)) - slope * np.mean(np.log(ws)))
            wl = np.array([ws.min(), ws.max()])
            lo, hi = num(rr[0], "slope_lo"), num(rr[0], "slope_hi")
            ax_s.loglog(wl, c0 * wl ** slope, "-", color=plt.cm.Dark2(ri % 8),
                        label=f"fit: slope {slope:.2f} [{lo:.2f}, {hi:.2f}]")
            inv = -1.0 / alpha
            c1 = np.exp(np.mean(np.log(me)) - inv * np.mean(np.log(ws)))
            ax_s.loglog(wl, c1 * wl ** inv, ":", color=plt.cm.Dark2(ri % 8), label=f"−1/α = {inv:.2f}")
        tt = [t for t in tm if float(t["re_star"]) == re]
        if tt:
            th = np.array([num(t, "theta_mid") for t in tt])
            m = np.array([num(t, "t_m_mean") for t in tt])
            e = np.array([num(t, "t_m_sem") for t in tt])
            ax_t.errorbar(th, m, yerr=np.where(np.isfinite(e), e, 0), fmt="o-", color=plt.cm.Dark2(ri % 8),
                          capsize=3, label=f"Re* = {re:g}")
    ax_c.set_xlabel("(Θ_f − Θc) / ⟨Θ_f − Θc⟩")
    ax_c.set_ylabel("fraction of beds failed")
    ax_c.set_title("collapse of the failure distributions")
    ax_c.legend(fontsize=7)
    ax_s.set_xlabel(size_name)
    ax_s.set_ylabel("⟨Θ_f⟩ − Θc")
    ax_s.set_title("weakest link: mean excess against size")
    ax_s.legend(fontsize=7)
    ax_t.set_xlabel("Θ_f")
    ax_t.set_ylabel("t_m / t0")
    ax_t.set_title("mobilisation time (binned means)")
    ax_t.set_xscale("log")
    ax_t.legend(fontsize=7)
    for ax in (ax_s, ax_t):  # plain numbers on the log axes
        for a in (ax.xaxis, ax.yaxis):
            a.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            a.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax_t.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    fig.tight_layout()
    save(fig, out_dir, "weibull")


def log_axes_plain(*axes):
    for ax in axes:
        for a in (ax.xaxis, ax.yaxis):
            a.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            a.set_minor_formatter(matplotlib.ticker.NullFormatter())


def plot_lift(out_dir):
    rows = read_csv(os.path.join(out_dir, "lift.csv"))
    lams = sorted({float(r["lambda"]) for r in rows})
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.3))
    c, c_lo, c_hi = num(rows[0], "c"), num(rows[0], "c_lo"), num(rows[0], "c_hi")
    zero = {float(r["re_star"]): num(r, "theta_c") for r in rows if float(r["lambda"]) == 0.0}
    for k, lam in enumerate(lams):
        rr = sorted((r for r in rows if float(r["lambda"]) == lam), key=lambda r: float(r["re_star"]))
        re = np.array([float(r["re_star"]) for r in rr])
        tc = np.array([num(r, "theta_c") for r in rr])
        lo = np.array([num(r, "theta_lo") for r in rr])
        hi = np.array([num(r, "theta_hi") for r in rr])
        col = plt.cm.viridis(k / max(1, len(lams) - 1))
        ok = np.isfinite(tc)
        ax.errorbar(re[ok], tc[ok], yerr=[tc[ok] - lo[ok], hi[ok] - tc[ok]], fmt="o-", color=col, capsize=3,
                    label=f"λ = {lam:g}")
        model = np.array([num(r, "theta_c_model") for r in rr])
        if lam > 0:
            ax.plot(re, model, "--", color=col, lw=1)
            y = [1 / t - 1 / zero[x] for x, t in zip(re, tc) if np.isfinite(t) and np.isfinite(zero.get(x, np.nan))]
            ax2.plot([lam] * len(y), y, "o", color=col)
    lg = np.linspace(0, max(lams), 50)
    ax2.plot(lg, c * lg, "k-", label=f"c = {c:.3g} [{c_lo:.3g}, {c_hi:.3g}]")
    ax2.fill_between(lg, c_lo * lg, c_hi * lg, color="0.8", alpha=0.6)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("Re*")
    ax.set_ylabel("Θc")
    ax.set_title("Θc(Re*) per λ; dashed: Θc(0)/(1 + c Θc(0) λ)")
    ax.legend(fontsize=8)
    log_axes_plain(ax)
    ax2.set_xlabel("λ = F_l / F_d")
    ax2.set_ylabel("1/Θc(λ) − 1/Θc(0)")
    ax2.set_title("the lift law is linear in 1/Θc")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    save(fig, out_dir, "lift")


def plot_hysteresis(out_dir):
    rows = read_csv(os.path.join(out_dir, "hysteresis.csv"))
    fig, ax = plt.subplots(figsize=(7.5, 5))
    keys = []
    for r in rows:
        k = (r["set"], r["config"], r["drag"], float(r["e_n"]))
        if k not in keys:
            keys.append(k)
    for i, (st, cfg, drag, e) in enumerate(keys):
        rr = sorted((r for r in rows if (r["set"], r["config"], r["drag"], float(r["e_n"])) == (st, cfg, drag, e)),
                    key=lambda r: float(r["re_star"]))
        re = np.array([float(r["re_star"]) for r in rr])
        tc = np.array([num(r, "theta_c") for r in rr])
        lo = np.array([num(r, "theta_c_lo") for r in rr])
        hi = np.array([num(r, "theta_c_hi") for r in rr])
        om = np.array([num(r, "onset_theta_f_mean") for r in rr])
        oe = np.array([num(r, "onset_theta_f_sem") for r in rr])
        col = "k" if st == "reference" else plt.cm.plasma(i / max(1, len(keys)))
        name = f"{os.path.basename(cfg)} ({drag}), e_n = {e:g}"
        ok = np.isfinite(tc)
        ax.errorbar(re[ok], tc[ok], yerr=[tc[ok] - lo[ok], hi[ok] - tc[ok]], fmt="o-", color=col, capsize=3,
                    label=f"cessation Θc: {name}")
        ok = np.isfinite(om)
        if ok.any():
            ax.errorbar(re[ok], om[ok], yerr=np.where(np.isfinite(oe[ok]), oe[ok], 0), fmt="s--", color=col,
                        mfc="none", capsize=3, label=f"onset ⟨Θ_f⟩: {name}")
        wc = np.array([num(r, "onset_theta_c") for r in rr])
        wl = np.array([num(r, "onset_theta_c_lo") for r in rr])
        wh = np.array([num(r, "onset_theta_c_hi") for r in rr])
        ok = np.isfinite(wc)
        if ok.any():  # the large-bed limit of onset: joint Weibull Θc over the sizes
            ax.errorbar(re[ok] * 1.05, wc[ok], yerr=[np.nan_to_num(wc[ok] - wl[ok]), np.nan_to_num(wh[ok] - wc[ok])],
                        fmt="D:", color=col, mfc="none", capsize=3, label=f"onset Θc (Weibull, all sizes): {name}")
    ax.set_xscale("log")
    ax.set_xlabel("Re*")
    ax.set_ylabel("Θ")
    ax.set_title("cessation Θc (filled, bracket), onset ⟨Θ_f⟩ (squares, ± s.e.), onset Θc of the Weibull fit (diamonds)")
    ax.legend(fontsize=6.5, ncol=1)
    ax.grid(True, which="both", alpha=0.25)
    ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    fig.tight_layout()
    save(fig, out_dir, "hysteresis")


def plot_profiles(out_dir):
    at = read_csv(os.path.join(out_dir, "profiles_at_threshold.csv"))
    by = read_csv(os.path.join(out_dir, "profiles_by_re.csv"))
    groups = []
    for r in by:
        if r["group"] not in groups:
            groups.append(r["group"])
    fig, axes = plt.subplots(2, 3, figsize=(14, 8))
    keys = [(r["group"], r["re_star"]) for r in by]
    for k, (g, re) in enumerate(keys):
        rr = [r for r in at if (r["group"], r["re_star"]) == (g, re)]
        z = np.array([float(r["z"]) for r in rr])
        col = plt.cm.viridis(k / max(1, len(keys) - 1))
        lab = (f"{g}, " if g else "") + f"Re* = {float(re):g}"
        axes[0, 0].plot([float(r["phi"]) for r in rr], z, color=col, label=lab)
        axes[0, 1].plot([float(r["vx_grain"]) for r in rr], z, color=col, label=lab + " grains")
        axes[0, 1].plot([float(r["vx_fluid"]) for r in rr], z, "--", color=col, lw=0.8)
        axes[0, 2].plot([float(r["ax_over_theta_g"]) for r in rr], z, color=col, label=lab)
    axes[0, 0].set_xlabel("φ")
    axes[0, 1].set_xlabel("v_x / sqrt(g′D)  (dashed: fluid)")
    axes[0, 1].set_xscale("symlog", linthresh=1e-3)
    axes[0, 2].set_xlabel("a_x / (Θ g′)")
    for ax in axes[0]:
        ax.set_ylabel("z / D")
    axes[0, 0].legend(fontsize=7)
    axes[0, 0].set_title("packing fraction at Θ ≈ Θc")
    axes[0, 1].set_title("grain and fluid velocity")
    axes[0, 2].set_title("horizontal grain acceleration")
    for gi, g in enumerate(groups):
        rr = sorted((r for r in by if r["group"] == g), key=lambda r: float(r["re_star"]))
        re = np.array([float(r["re_star"]) for r in rr])
        col = plt.cm.Dark2(gi % 8)
        lab = g or None
        zm = np.array([num(r, "z_max") for r in rr])
        ze = np.array([num(r, "z_max_sem") for r in rr])
        surf = np.array([num(r, "bed_surface") for r in rr])
        axes[1, 0].errorbar(re, zm, yerr=np.where(np.isfinite(ze), ze, 0), fmt="o-", color=col, capsize=3, label=lab)
        axes[1, 0].plot(re, surf, ":", color=col)
        axes[1, 1].plot(re, [num(r, "velocity_ratio") for r in rr], "o-", color=col, label=lab)
        axes[1, 2].plot(re, [num(r, "ax_mobile") for r in rr], "o-", color=col, label=lab)
    for ax in axes[1]:
        ax.set_xscale("log")
        ax.set_xlabel("Re*")
    axes[1, 0].set_ylabel("z_max / D  (dotted: bed surface)")
    axes[1, 1].set_ylabel("grain / fluid velocity, mobile layer")
    axes[1, 2].set_ylabel("mean a_x / (Θ g′), mobile layer")
    if any(groups):
        axes[1, 0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, out_dir, "profiles")


def read_xyz(path):
    """The last frame of an extended XYZ file: header dict and rows as dicts."""
    with open(path) as f:
        lines = f.read().splitlines()
    n = int(lines[0])
    header = {}
    import shlex
    for tok in shlex.split(lines[1]):
        if "=" in tok:
            k, v = tok.split("=", 1)
            header[k] = v
    props = header["Properties"].split(":")
    cols = []
    for k in range(0, len(props), 3):
        cols += [props[k]] * int(props[k + 2]) if int(props[k + 2]) > 1 else [props[k]]
    rows = []
    for line in lines[2:2 + n]:
        vals = line.split()
        rows.append(vals)
    return header, props, rows


def plot_bed(xyz, stem):
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle
    header, props, rows = read_xyz(xyz)
    names = [props[k] for k in range(0, len(props), 3)]
    widths = [int(props[k + 2]) for k in range(0, len(props), 3)]
    idx, at = {}, 0
    for name, w in zip(names, widths):
        idx[name] = at
        at += w
    lx = float(header["Lattice"].split()[0])
    n_asp = int(header.get("asperities", "0"))
    fig, ax = plt.subplots(figsize=(8, 5))
    patches, colours = [], []
    for r in rows:
        x, z, d = float(r[idx["pos"]]), float(r[idx["pos"] + 2]), float(r[idx["diameter"]])
        large = r[idx["size_class"]] == "large"
        if n_asp:
            th = float(r[idx["orientation"]])
            a, da = float(header["asperity_ring"]) * d, float(header["asperity_diameter"]) * d
            for k in range(n_asp):
                t = th + 2 * np.pi * k / n_asp
                for shift in (-lx, 0.0, lx):  # periodic images near the edges
                    cx = x + shift + a * np.cos(t)
                    if -da < cx < lx + da:
                        patches.append(Circle((cx, z + a * np.sin(t)), da / 2))
                        colours.append("C1" if large else "C0")
        else:
            patches.append(Circle((x, z), d / 2))
            colours.append("C1" if large else "C0")
    ax.add_collection(PatchCollection(patches, facecolor=colours, edgecolor="k", linewidth=0.3, alpha=0.85))
    top = max(float(r[idx["pos"] + 2]) for r in rows) + 1.5
    ax.set_xlim(0, lx)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    ax.set_xlabel("x (D)")
    ax.set_ylabel("z (D)")
    title = f"{len(rows)} grains, t = {float(header.get('Time', 0)):.4g} t0"
    if n_asp:
        title += f", asperity clusters n = {n_asp}"
    ax.set_title(title)
    for ext in ("png", "svg"):
        path = f"{stem}.{ext}"
        fig.savefig(path + ".part", format=ext, dpi=150, bbox_inches="tight")
        os.replace(path + ".part", path)


def read_frames(path):
    """Every frame of an extended XYZ file (trajectory.xyz): a list of (time, columns),
    columns a dict of numpy arrays by property name (pos, velo, diameter, u_fluid, ...)."""
    import shlex
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    at = 0
    while at < len(lines) and lines[at].strip():
        n = int(lines[at])
        header = dict(tok.split("=", 1) for tok in shlex.split(lines[at + 1]) if "=" in tok)
        props = header["Properties"].split(":")
        rows = [ln.split() for ln in lines[at + 2:at + 2 + n]]
        cols, c = {}, 0
        for k in range(0, len(props), 3):
            name, kind, width = props[k], props[k + 1], int(props[k + 2])
            vals = [r[c:c + width] for r in rows]
            cols[name] = np.array(vals, dtype=float if kind in ("R", "I") else object)
            if width == 1:
                cols[name] = cols[name][:, 0]
            c += width
        frames.append((float(header.get("Time", 0)), cols, header))
        at += 2 + n
    return frames


def plot_movie(run_dir, strip_frames=4):
    """A side view of the bed over time from RUN/trajectory.xyz: grains (x, z) coloured
    by speed, and beside it the fluid speed at each grain against its height. Writes
    movie.mp4 when ffmpeg is there (matplotlib's FFMpegWriter), else movie.gif, and
    movie-strip.png: strip_frames frames side by side, for a page."""
    from matplotlib import animation
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle
    frames = read_frames(os.path.join(run_dir, "trajectory.xyz"))
    if not frames:
        raise SystemExit(f"{run_dir}/trajectory.xyz holds no frame (run with output.trajectory_interval > 0)")
    lx = float(frames[0][2]["Lattice"].split()[0])
    speeds = np.concatenate([np.linalg.norm(c["velo"], axis=1) for _, c, _ in frames])
    vmax = max(float(np.percentile(speeds, 99)), 1e-12)
    top = max(float((c["pos"][:, 2] + c["diameter"]).max()) for _, c, _ in frames) + 0.5
    umax = max(float(c["u_fluid"].max()) for _, c, _ in frames) * 1.05 + 1e-12
    cmap = plt.cm.viridis

    def draw(ax_bed, ax_u, frame):
        t, c, _ = frame
        ax_bed.clear()
        ax_u.clear()
        v = np.linalg.norm(c["velo"], axis=1)
        patches, colours = [], []
        for x, z, d, s in zip(c["pos"][:, 0], c["pos"][:, 2], c["diameter"], v):
            for shift in (-lx, 0.0, lx):  # periodic images at the edges
                if -d < x + shift < lx + d:
                    patches.append(Circle((x + shift, z), d / 2))
                    colours.append(cmap(min(s / vmax, 1.0)))
        ax_bed.add_collection(PatchCollection(patches, facecolor=colours, edgecolor="k", linewidth=0.2))
        ax_bed.set_xlim(0, lx)
        ax_bed.set_ylim(0, top)
        ax_bed.set_aspect("equal")
        ax_bed.set_xlabel("x (D)")
        ax_bed.set_ylabel("z (D)")
        ax_bed.set_title(f"t = {t:.4g} t0", fontsize=9)
        ax_u.scatter(c["u_fluid"], c["pos"][:, 2], s=4, c="C0")
        ax_u.set_xlim(0, umax)
        ax_u.set_ylim(0, top)
        ax_u.set_xlabel("fluid v0 f(φ) (sqrt(g'D))", fontsize=8)
        ax_u.tick_params(labelleft=False, labelsize=7)

    def layout(n):
        fig = plt.figure(figsize=(4.2 * n, 3.6))
        grid = fig.add_gridspec(1, 2 * n, width_ratios=[3, 1] * n, wspace=0.08)
        axes = [(fig.add_subplot(grid[0, 2 * k]), fig.add_subplot(grid[0, 2 * k + 1])) for k in range(n)]
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, vmax))
        fig.colorbar(sm, ax=[a for pair in axes for a in pair], fraction=0.02, pad=0.01,
                     label="grain speed (sqrt(g'D))")
        return fig, axes

    # The strip: strip_frames frames evenly spread over the run.
    n = min(strip_frames, len(frames))
    picks = np.linspace(0, len(frames) - 1, n).round().astype(int)
    fig, axes = layout(n)
    for j, ((ax_bed, ax_u), k) in enumerate(zip(axes, picks)):
        draw(ax_bed, ax_u, frames[k])
        if j > 0:
            ax_bed.set_ylabel("")
    strip = os.path.join(run_dir, "movie-strip.png")
    fig.savefig(strip + ".part", format="png", dpi=110, bbox_inches="tight")
    os.replace(strip + ".part", strip)
    plt.close(fig)

    fig, axes = layout(1)
    ax_bed, ax_u = axes[0]
    anim = animation.FuncAnimation(fig, lambda k: draw(ax_bed, ax_u, frames[k]), frames=len(frames))
    if animation.writers.is_available("ffmpeg"):
        ext, writer = "mp4", animation.FFMpegWriter(fps=10)
    else:
        ext, writer = "gif", animation.PillowWriter(fps=10)
    path = os.path.join(run_dir, f"movie.{ext}")
    part = os.path.join(run_dir, f"movie.part.{ext}")  # the writer picks its format by the name
    anim.save(part, writer=writer, dpi=90)
    os.replace(part, path)
    plt.close(fig)
    print(path)
    print(strip)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["shields", "sweep", "bed", "plateaus", "weibull", "lift", "hysteresis",
                                    "profiles", "movie"])
    p.add_argument("dir")
    p.add_argument("stem", nargs="?", default=None)
    p.add_argument("--convention", choices=["study", "stokes"], default="study")
    p.add_argument("--compare", action="append", default=[], help="shields: more threshold study folders")
    a = p.parse_args(argv)
    if a.kind == "bed":
        plot_bed(a.dir, a.stem or os.path.splitext(a.dir)[0])
    elif a.kind == "movie":
        plot_movie(a.dir)
    elif a.kind == "plateaus":
        plot_plateaus(a.dir)
    elif a.kind == "weibull":
        plot_weibull(a.dir)
    elif a.kind in ("lift", "hysteresis", "profiles"):
        {"lift": plot_lift, "hysteresis": plot_hysteresis, "profiles": plot_profiles}[a.kind](a.dir)
    elif a.kind == "shields":
        plot_shields(a.dir, a.convention, a.compare)
    else:
        plot_sweep(a.dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
