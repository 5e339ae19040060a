#!/usr/bin/env python3
"""The arrest rate λ(Θ) of one bed, fitted across studies, and the Θc it predicts for
each run cap (docs/VALIDATION.md §a).

    bench/validation/arrest_rates.py --theta-range LO,HI STUDY_DIR [STUDY_DIR ...]

Each STUDY_DIR is a threshold study or a sweep (runs.csv, study.json, each run's
summary.json) of the same bed and Re*, differing in their run caps only, e.g. the N = 800
rows at 100, 400 and 1600 D/v0. A member's steps do not depend on its cap, so the same
(Θ, seed) in two studies is one trajectory seen for two lengths of time: the members are
merged, each kept for the longest time it was observed (its stopping time if it stopped
under any cap, else the longest cap). Records that contradict one another (a member
stopped at t_s in one study and still moving at a cap above t_s in another, or two
stopping times more than 1 % apart) stop the script with an error.

The levels with LO <= Θ <= HI are fitted by a log-linear hazard, λ(Θ) = exp(a + b Θ),
read as a constant hazard in time as in bench/validation/validation_caps.py: each level's k arrests
in its summed observed time E are Poisson with mean λ(Θ) E, and (a, b) maximise that
likelihood (Newton's method; standard errors from the observed information). The
deviance against the saturated model, with its degrees of freedom, says whether one
exponential in Θ describes the levels. Choose the range from the stopping records, not
from the fit: the levels where members stop by arrest out of a creep of the whole bed
(bench/validation/validation_stopping.py --arrests), not those far below Θc where every member stops
in the settling transient.

A cap T(Θ) turns a level mobile when at least half of its members still move, i.e. when
exp(−λ T) ≥ 1/2 under a constant hazard: the predicted Θc of a study is the root of
λ(Θ) T(Θ) = ln 2, with T(Θ) the study's own caps (t_run_max) interpolated as a power of
Θ between its levels, and its ± from the fit's covariance (delta method). Beside it, the
bracket the study itself found (its threshold.csv; a sweep has none).

The same arrests are then fitted by a Weibull hazard λ_i k t^(k−1), one scale per
level and one shape k for all: k = 1 is the constant hazard, k > 1 a bed that grows
likelier to stop as it creeps on. Since no bed arrests while it settles, times measured
from t = 0 give k > 1 by that dead time alone: --delay D counts the time at risk from D
on (every observed time less D, in both fits and in the predicted Θc), so a constant
hazard after a settling time can be told from one that rises.

Last, the Weibull law with its rate log-linear in Θ, S(t) = exp(−(λ(Θ) t)^k) with
λ(Θ) = exp(A + b Θ) and one shape k, is fitted to the same times (at fixed k it is the
Poisson fit above with exposures Σ t^k; k is profiled out), with its deviance against one
scale per level. It predicts each study's Θc where (λ T)^k = ln 2, a column beside the
constant hazard's. Under it Θc(T) rises by ln 2 / |b| per doubling of T whatever k: the
shape shifts every Θc(T) alike and cannot make a cap-based Θc converge. The script reads
records only and runs nothing; the standard library only.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from validation_caps import arrest_rate, read_members as read_runs  # noqa: E402  (one reader, one count)


def read_members(study):
    """{(Θ, seed): (status, t_end, cap)} and the study's Re* values."""
    runs = read_runs(study)
    return ({(float(row["theta"]), int(row["seed"])): member for row, member in runs},
            {row["re_star"] for row, _ in runs})


def same_level(a, b):
    return math.isclose(a, b, rel_tol=1e-9)


def merge(studies):
    """One record per (Θ, seed): the longest observation; an error on contradictions."""
    merged = {}
    for study, members in studies:
        for (theta, seed), rec in members.items():
            key = next((k for k in merged if k[1] == seed and same_level(k[0], theta)), (theta, seed))
            if key not in merged:
                merged[key] = (rec, study)
                continue
            old, where = merged[key]
            kept = combine(old, rec, theta, seed, where, study)
            merged[key] = (kept, study if kept is rec else where)
    return {k: v[0] for k, v in merged.items()}


def combine(a, b, theta, seed, where_a, where_b):
    """The longer of two observations of one trajectory, (status, t_end, cap) each; a run
    ends where it stopped or blew up, so such an end must agree between studies and lie
    beyond every cap under which the member was still moving."""
    def where(rec):
        return where_a if rec is a else where_b

    ends = [r for r in (a, b) if r[0] != "moving"]
    if len(ends) == 2:
        if ends[0][0] != ends[1][0] or not math.isclose(ends[0][1], ends[1][1], rel_tol=0.01):
            sys.exit(f"Θ = {theta:g}, seed {seed}: {ends[0][0]} at {ends[0][1]:g} t0 in {where(ends[0])} but "
                     f"{ends[1][0]} at {ends[1][1]:g} t0 in {where(ends[1])}; one trajectory ends once")
        return ends[0]
    if len(ends) == 1:
        end, moving = ends[0], (b if ends[0] is a else a)
        if moving[1] > end[1] * 1.01:
            sys.exit(f"Θ = {theta:g}, seed {seed}: {end[0]} at {end[1]:g} t0 in {where(end)} but still moving "
                     f"at {moving[1]:g} t0 in {where(moving)}")
        return end
    return a if a[1] >= b[1] else b


def levels_of(merged):
    """{Θ: (k, E, n)}: arrests, summed observed time, members (blown-up ones left out)."""
    by_level = {}
    for (theta, _), member in merged.items():
        by_level.setdefault(theta, []).append(member)
    out = {}
    for theta, members in by_level.items():
        k, exposure = arrest_rate(members)
        out[theta] = (k, exposure, sum(status != "failed" for status, _, _ in members))
    return out


def fit(points):
    """MLE of λ = exp(a + b Θ) from [(Θ, k, E)]: (a, b, cov, deviance); Θ centred inside."""
    xs = [p[0] for p in points]
    x0 = sum(xs) / len(xs)
    k_total, e_total = sum(p[1] for p in points), sum(p[2] for p in points)
    if k_total == 0:
        sys.exit("no arrest in the fitted range: the rate cannot be fitted")
    a, b = math.log(k_total / e_total), 0.0  # centred parameters
    for _ in range(100):
        mu = [e * math.exp(a + b * (x - x0)) for x, _, e in points]
        ga = sum(k - m for (_, k, _), m in zip(points, mu))
        gb = sum((x - x0) * (k - m) for (x, k, _), m in zip(points, mu))
        haa = sum(mu)
        hab = sum((x - x0) * m for (x, _, _), m in zip(points, mu))
        hbb = sum((x - x0) ** 2 * m for (x, _, _), m in zip(points, mu))
        det = haa * hbb - hab * hab
        da, db = (hbb * ga - hab * gb) / det, (haa * gb - hab * ga) / det
        a, b = a + da, b + db
        if abs(da) < 1e-12 and abs(db) < 1e-12 * max(1.0, abs(b)):
            break
    else:
        sys.exit("the fit did not converge (all arrests at one end of the range?)")
    mu = [e * math.exp(a + b * (x - x0)) for x, _, e in points]
    haa, hab = sum(mu), sum((x - x0) * m for (x, _, _), m in zip(points, mu))
    hbb = sum((x - x0) ** 2 * m for (x, _, _), m in zip(points, mu))
    det = haa * hbb - hab * hab
    # Back to λ = exp(A + b Θ): A = a − b x0; cov of (A, b) from that of (a, b).
    vaa, vab, vbb = hbb / det, -hab / det, haa / det
    cov = [[vaa - 2 * x0 * vab + x0 * x0 * vbb, vab - x0 * vbb], [vab - x0 * vbb, vbb]]
    deviance = 2.0 * sum((k * math.log(k / m) if k else 0.0) - (k - m) for (_, k, _), m in zip(points, mu))
    return a - b * x0, b, cov, max(deviance, 0.0)  # ≥ 0; round-off when the fit is exact


def times_by_level(merged, lo, hi):
    """{Θ: ([arrest times], [censoring times])} of the levels in [lo, hi]."""
    out = {}
    for (theta, _), (status, t_end, cap) in merged.items():
        if status == "failed" or not lo <= theta <= hi:
            continue
        arrests, censored = out.setdefault(theta, ([], []))
        (arrests if status == "stopped" else censored).append(t_end if status == "stopped" else cap)
    return out


def weibull_profile(levels, k):
    """Profile log-likelihood in the shape k of a Weibull hazard h(t) = λ_i k t^(k−1)
    with its own scale per level (maximised out: λ_i = d_i / Σ_j T_j^k)."""
    total = 0.0
    for arrests, censored in levels.values():
        d = len(arrests)
        if d == 0:
            continue  # λ_i → 0: the level adds nothing
        s = sum(t ** k for t in arrests + censored)
        total += d * math.log(k) + d * math.log(d / s) + (k - 1.0) * sum(math.log(t) for t in arrests) - d
    return total


def golden_min(f, a, b, steps=120):
    """The minimum of a unimodal f on [a, b] by golden section."""
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    for _ in range(steps):
        if f(c) < f(d):
            b, d = d, c
            c = b - g * (b - a)
        else:
            a, c = c, d
            d = a + g * (b - a)
    return 0.5 * (a + b)


def weibull_shape(levels):
    """(k̂, 1σ interval from a log-likelihood drop of 1/2, likelihood-ratio statistic for k = 1)."""
    f = lambda u: -weibull_profile(levels, math.exp(u))  # noqa: E731
    u = golden_min(f, math.log(0.05), math.log(20.0))  # on ln k
    best = -f(u)

    def edge(step):
        lo_u, hi_u = u, u + step
        while -f(hi_u) > best - 0.5 and abs(hi_u - u) < 5.0:
            hi_u += step
        for _ in range(100):
            mid = 0.5 * (lo_u + hi_u)
            if -f(mid) > best - 0.5:
                lo_u = mid
            else:
                hi_u = mid
        return math.exp(0.5 * (lo_u + hi_u))

    return math.exp(u), (edge(-0.1), edge(0.1)), 2.0 * (best - weibull_profile(levels, 1.0))


def weibull_rate_fit(levels):
    """The Weibull hazard with its rate log-linear in Θ: S(t) = exp(−(λ(Θ) t)^k),
    λ(Θ) = exp(A + b Θ), one shape k for all levels. At fixed k the likelihood in (A, b)
    is that of the Poisson fit above, with each level's exposure Σ (t/t_ref)^k over its
    members (arrested and censored) and k (A + b Θ + ln t_ref) as the linear predictor;
    k is profiled out by golden section on ln k. Returns (A, b, cov of (A, b) at k̂, k̂,
    log-likelihood at the maximum)."""
    times = [t for arr, cen in levels.values() for t in arr + cen]
    t_ref = math.exp(sum(math.log(t) for t in times) / len(times))  # conditions the exposures

    def at(k):
        points = [(theta, len(arr), sum((t / t_ref) ** k for t in arr + cen))
                  for theta, (arr, cen) in sorted(levels.items())]
        a2, b2, cov2, _ = fit(points)
        ll = 0.0  # in t, not t / t_ref: comparable with weibull_profile's
        for theta, d, e in points:
            eta = a2 + b2 * theta
            ll += (d * (math.log(k) + eta - math.log(t_ref)) - e * math.exp(eta)
                   + (k - 1.0) * sum(math.log(t / t_ref) for t in levels[theta][0]))
        return a2, b2, cov2, ll

    k = math.exp(golden_min(lambda u: -at(math.exp(u))[3], math.log(0.2), math.log(10.0)))
    a2, b2, cov2, ll = at(k)
    # Back to λ = exp(A + b Θ): A = a2 / k − ln t_ref, b = b2 / k (covariance at k̂, i.e.
    # conditional on the shape).
    cov = [[cov2[r][c] / (k * k) for c in range(2)] for r in range(2)]
    return a2 / k - math.log(t_ref), b2 / k, cov, k, ll


def cap_law(members):
    """T(Θ) = exp(c + p ln Θ), least squares through each level's own cap."""
    caps = {}
    for (theta, _), (_, _, cap) in members.items():
        caps[theta] = cap
    pts = sorted((math.log(t), math.log(c)) for t, c in caps.items())
    if len(pts) == 1:
        return lambda theta: caps[next(iter(caps))], 0.0
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    p = sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)
    c = my - p * mx
    return (lambda theta: math.exp(c + p * math.log(theta))), p


def predicted_theta_c(A, b, cov, law, p, lo, hi, delay=0.0, shape=1.0):
    """Root of A + b Θ + ln(T(Θ) − delay) − ln(ln 2) / k in [lo, hi] (None if not
    bracketed), and its σ: where (λ T)^k = ln 2, i.e. half the members still move at T
    under a Weibull hazard of shape k (k = 1: the constant hazard)."""
    g = lambda t: A + b * t + math.log(law(t) - delay) - math.log(math.log(2.0)) / shape  # noqa: E731
    if g(lo) * g(hi) > 0:
        return None, None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    t = 0.5 * (lo + hi)
    slope = b + p * law(t) / ((law(t) - delay) * t)  # d g / d Θ
    j = [-1.0 / slope, -t / slope]
    var = sum(j[r] * cov[r][c] * j[c] for r in range(2) for c in range(2))
    return t, math.sqrt(max(var, 0.0))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("studies", nargs="+")
    ap.add_argument("--theta-range", required=True, help="LO,HI: the levels to fit")
    ap.add_argument("--delay", type=float, default=0.0,
                    help="t0 before which no arrest is at risk (the settling transient); default 0")
    args = ap.parse_args(argv[1:])
    try:
        lo, hi = (float(x) for x in args.theta_range.split(","))
    except ValueError:
        sys.exit(f"--theta-range: '{args.theta_range}' is not LO,HI (two numbers, LO < HI)")
    if not 0.0 < lo < hi:
        sys.exit(f"--theta-range: '{args.theta_range}' must satisfy 0 < LO < HI")

    studies, re_all = [], set()
    for s in args.studies:
        members, re_stars = read_members(s)
        studies.append((s, members))
        re_all |= re_stars
    if len(re_all) != 1:
        sys.exit(f"the studies hold more than one Re* ({', '.join(sorted(re_all))}): give studies of one Re*")
    merged = merge(studies)
    if args.delay < 0.0:
        sys.exit(f"--delay: {args.delay:g} is negative; it must be ≥ 0 (t0)")
    if args.delay > 0.0:  # time at risk from the delay on: every observed time less the delay
        merged = {key: rec for key, rec in merged.items() if lo <= key[0] <= hi}
        for (theta, seed), (status, t_end, cap) in list(merged.items()):
            if status == "stopped" and t_end <= args.delay:
                sys.exit(f"--delay: {args.delay:g} t0 is past the arrest of Θ = {theta:g}, seed {seed} "
                         f"(at {t_end:g} t0); it must lie below every stopping time in the fitted range")
            if cap <= args.delay:
                sys.exit(f"--delay: {args.delay:g} t0 is not below the cap of Θ = {theta:g} ({cap:g} t0)")
            merged[(theta, seed)] = (status, t_end - args.delay, cap - args.delay)
        print(f"Times at risk counted from {args.delay:g} t0 on (--delay); the levels of the fitted range only.\n")
    levels = levels_of(merged)

    print(f"Members merged over {len(studies)} stud{'y' if len(studies) == 1 else 'ies'} (Re* = {next(iter(re_all))}), each kept for its longest "
          "observation:\n")
    print("| Θ | members | stopped k | observed E (t0) | λ = k/E (1/t0) | in fit |")
    print("|---|---|---|---|---|---|")
    points = []
    for theta in sorted(levels):
        k, e, n = levels[theta]
        inside = lo <= theta <= hi
        if inside:
            points.append((theta, k, e))
        shown = f"{k / e:.3g}" if k else f"< {1.14 / e:.2g}"
        print(f"| {theta:.4g} | {n} | {k} | {e:.0f} | {shown} | {'yes' if inside else 'no'} |")
    if len(points) < 2:
        sys.exit(f"--theta-range {lo:g},{hi:g} holds {len(points)} level(s); the fit needs two or more")

    A, b, cov, deviance = fit(points)
    sb = math.sqrt(cov[1][1])
    dof = len(points) - 2
    print(f"\nFit over {len(points)} levels, Θ in [{lo:g}, {hi:g}]: λ(Θ) = exp({A:.3f} {b:+.2f} Θ) per t0")
    print(f"- slope b = {b:.1f} ± {sb:.1f}: λ falls e-fold per {-1.0 / b:.4f} in Θ "
          f"(1σ range {-1.0 / (b - sb):.4f}–{-1.0 / (b + sb):.4f})" if b + sb < 0 else
          f"- slope b = {b:.1f} ± {sb:.1f}: no fall of λ with Θ resolved")
    print(f"- deviance {deviance:.2f} on {dof} degrees of freedom"
          + (" (one exponential in Θ describes the levels if it is of order the degrees of freedom)" if dof else
             " (two levels: the fit passes through both)"))

    levels_t = times_by_level(merged, lo, hi)
    arrests = sum(len(a) for a, _ in levels_t.values())
    if arrests >= 3:
        k, (k_lo, k_hi), lr = weibull_shape(levels_t)
        # χ² with one degree of freedom: P(X > lr) = erfc(sqrt(lr / 2)).
        p = math.erfc(math.sqrt(max(lr, 0.0) / 2.0))
        print(f"\nIs the hazard constant in time? A Weibull hazard λ_i k t^(k−1), one scale per level and one shape "
              f"k for all, fitted to the {arrests} arrests and the censored members: k = {k:.2f} "
              f"(1σ {k_lo:.2f}–{k_hi:.2f}); k = 1, the constant hazard, "
              f"{'not rejected' if p > 0.05 else 'rejected'} (likelihood ratio {lr:.2f}, p = {p:.2g}). "
              "k > 1: a creeping bed grows likelier to stop with time; k < 1: less likely.")
        wA, wb, wcov, wk, wll = weibull_rate_fit(levels_t)
        wsb = math.sqrt(wcov[1][1])
        wdev = 2.0 * (weibull_profile(levels_t, k) - wll)
        print(f"\nThe same Weibull hazard with its rate log-linear in Θ, S(t) = exp(−(λ(Θ) t)^k), "
              f"λ(Θ) = exp({wA:.3f} {wb:+.2f} Θ) per t0, k = {wk:.2f}:")
        print(f"- slope b = {wb:.1f} ± {wsb:.1f} (at k̂)"
              + (f": λ falls e-fold per {-1.0 / wb:.4f} in Θ" if wb + wsb < 0 else ": no fall of λ with Θ resolved"))
        print(f"- deviance against one scale per level {max(wdev, 0.0):.2f} on {len(levels_t) - 2} degrees of freedom")
        print(f"- under it, Θc(T) rises by ln 2 / |b| = {math.log(2.0) / abs(wb):.4f} per doubling of the cap, "
              "whatever k: the shape moves every Θc(T) by the same amount, ln(ln 2) (1 − 1/k) / |b|")
    else:
        wk = None

    print("\nΘc each study's caps give under the fitted rate, against the study's own bracket:\n")
    weib = " predicted Θc, Weibull (k̂, σ at k̂) |" if wk is not None else ""
    print(f"| study | cap at Θc (t0) | predicted Θc |{weib} study's Θc [bracket] |")
    print("|---|---|---|" + ("---|" if weib else "") + "---|")
    for study, members in studies:
        law, p = cap_law(members)
        thetas = sorted({t for t, _ in members})
        tc, sigma = predicted_theta_c(A, b, cov, law, p, min(thetas), max(thetas), args.delay)
        own = "– (no threshold.csv: a sweep, or a study still running)"
        path = os.path.join(study, "threshold.csv")
        if os.path.exists(path):
            with open(path, newline="") as f:
                r = next(csv.DictReader(f))
            own = f"{float(r['theta_c']):.4g} [{float(r['theta_lo']):.4g}, {float(r['theta_hi']):.4g}]"
        shown = f"{tc:.4g} ± {sigma:.2g}" if tc is not None else "outside the study's levels"
        cap = f"{law(tc):.0f}" if tc is not None else "–"
        if wk is not None:
            wtc, wsigma = predicted_theta_c(wA, wb, wcov, law, p, min(thetas), max(thetas), args.delay, wk)
            shown += " | " + (f"{wtc:.4g} ± {wsigma:.2g}" if wtc is not None else "outside the study's levels")
        print(f"| {study} | {cap} | {shown} | {own} |")


if __name__ == "__main__":
    main(sys.argv)
