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
    sedonset_plots.py bed FILE.xyz OUT_STEM
        a 2D bed from a run's final.xyz (asperity clusters drawn asperity by asperity)
        -> OUT_STEM.png, OUT_STEM.svg

`sedonset threshold` and `sedonset sweep` call this themselves (the binary carries a
copy); `sedonset plot shields|sweep DIR` redraws from the CSV files.
"""
import argparse
import csv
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


def plot_shields(out_dir, convention):
    rows = read_csv(os.path.join(out_dir, "threshold.csv"))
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
    ok = np.array([s == "bracketed" for s in state])
    if ok.any():
        ax.errorbar(re[ok], tc[ok], yerr=[tc[ok] - lo[ok], hi[ok] - tc[ok]], fmt="o", color="C3", ms=6, capsize=3,
                    label="sedonset: Θc (bracket)", zorder=5)
    for flag, marker, text in (("below_range", "v", "Θc below search range"), ("above_range", "^", "Θc above search range")):
        sel = np.array([s == flag for s in state])
        if sel.any():
            ax.plot(re[sel], tc[sel], marker, color="C3", ms=7, ls="none", label=text)
    for key, err, marker, text in (("theta_c_flux", "theta_c_flux_err", "s", "fit of q → 0"),
                                   ("theta_c_tstop", "theta_c_tstop_err", "D", "fit of t_s divergence")):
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
    name = {"study": "study convention, √3 τ_ν/τ_Θ", "stokes": "u*D/ν for the grain's Stokes drag"}[convention]
    ax.set_xlabel(f"Re* ({name})")
    ax.set_ylabel("Θc")
    ax.set_title("Critical Shields number: cessation threshold of the model")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7, loc="best")
    save(fig, out_dir, "shields")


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


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["shields", "sweep", "bed", "plateaus", "weibull"])
    p.add_argument("dir")
    p.add_argument("stem", nargs="?", default=None)
    p.add_argument("--convention", choices=["study", "stokes"], default="study")
    a = p.parse_args(argv)
    if a.kind == "bed":
        plot_bed(a.dir, a.stem or os.path.splitext(a.dir)[0])
    elif a.kind == "plateaus":
        plot_plateaus(a.dir)
    elif a.kind == "weibull":
        plot_weibull(a.dir)
    elif a.kind == "shields":
        plot_shields(a.dir, a.convention)
    else:
        plot_sweep(a.dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
