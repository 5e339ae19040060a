"""The weakest-link figure: Weibull collapse, size scaling, t_m."""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from .common import num, read_csv, save  # noqa: E402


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
