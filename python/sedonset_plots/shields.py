"""The Shields map Θc(Re*) of threshold studies, and the (Θ, Re*) grid of sweep."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from .common import num, read_csv, save, study_name  # noqa: E402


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
        # The hazard-guided search (study.search = "hazard") ends "fitted" (its target
        # width reached) or "unconverged" (study.max_levels first): Θc(T) ± σ of its fit.
        sigma = np.array([num(r, "theta_c_cap_err") for r in rows])
        for flag, mfc, text in (("fitted", None, "Θc(T) ± σ (hazard-guided)"),
                                ("unconverged", "none", "Θc(T) ± σ, target not reached")):
            sel = in_g & np.array([s == flag for s in state])
            if sel.any():
                ax.errorbar(re[sel] * shift, tc[sel], yerr=np.nan_to_num(sigma[sel]), fmt="D", color=color, ms=6,
                            mfc=mfc, capsize=3, ls="none", zorder=5,
                            label=f"sedonset: {text}" if len(groups) == 1 else None)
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
    # The arrest-rate panel needs the columns of 2026-12-18 on; older sweep.csv files get two panels.
    rates = bool(rows) and "arrest_rate" in rows[0]
    fig, axes = plt.subplots(1, 3 if rates else 2, figsize=(15 if rates else 10, 4))
    a1, a2 = axes[0], axes[1]
    res = sorted({float(r["re_star"]) for r in rows})
    for k, re in enumerate(res):
        sel = sorted((r for r in rows if float(r["re_star"]) == re), key=lambda r: float(r["theta"]))
        th = np.array([float(r["theta"]) for r in sel])
        q, dq = np.array([num(r, "mean_q_moving") for r in sel]), np.array([num(r, "sem_q_moving") for r in sel])
        ts, dts = np.array([num(r, "mean_t_stop") for r in sel]), np.array([num(r, "sem_t_stop") for r in sel])
        a1.errorbar(th, q, yerr=np.nan_to_num(dq), fmt="o-", color=f"C{k}", ms=4, capsize=2, label=f"Re* = {re:g}")
        a2.errorbar(th, ts, yerr=np.nan_to_num(dts), fmt="o-", color=f"C{k}", ms=4, capsize=2, label=f"Re* = {re:g}")
        if rates:
            lam, dlam = np.array([num(r, "arrest_rate") for r in sel]), np.array([num(r, "arrest_rate_err") for r in sel])
            seen = lam > 0  # levels with arrests: λ ± λ/√k; without: the 68 % upper bound, ▽
            axes[2].errorbar(th[seen], lam[seen], yerr=np.minimum(dlam[seen], 0.999 * lam[seen]), fmt="o-",
                             color=f"C{k}", ms=4, capsize=2, label=f"Re* = {re:g}")
            none = np.isfinite(dlam) & (lam == 0)
            axes[2].plot(th[none], dlam[none], "v", color=f"C{k}", ms=6, label=f"Re* = {re:g}, no arrest (bound)")
    if rates:
        axes[2].set_xlabel("Θ")
        axes[2].set_ylabel("arrest rate λ = stopped / time observed (1/t0)")
        axes[2].set_yscale("log")
    a1.set_xlabel("Θ")
    a1.set_ylabel("mean q / sqrt(g'D³) of moving runs")
    a1.set_yscale("log")
    a2.set_xlabel("Θ")
    a2.set_ylabel("mean stopping time t_s of stopped runs (t0)")
    a2.set_yscale("log")
    for a in axes:
        a.grid(True, which="both", alpha=0.25)
        a.legend(fontsize=7)
    fig.tight_layout()
    save(fig, out_dir, "sweep")
