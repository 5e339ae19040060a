"""Plateaus, lift, hysteresis and bed profiles of their study folders."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from .common import log_axes_plain, num, read_csv, save  # noqa: E402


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
