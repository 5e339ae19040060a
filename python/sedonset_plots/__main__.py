"""Plots of sedonset's study outputs (matplotlib, numpy; Debian python3-matplotlib).

    python3 -m sedonset_plots shields DIR [--convention study|stokes]
        DIR/threshold.csv + DIR/shields_fits.csv -> DIR/shields.png, DIR/shields.svg
    python3 -m sedonset_plots hazard DIR
        DIR/threshold.csv, runs.csv -> DIR/hazard.png, .svg: Θc(Re*) at each observation
        time under the fitted arrest hazard, and λ(Θ) per Re* with its fit
    python3 -m sedonset_plots sweep DIR
        DIR/sweep.csv -> DIR/sweep.png, DIR/sweep.svg
    python3 -m sedonset_plots plateaus DIR
        DIR/plateaus.csv -> DIR/plateaus.png, .svg: Θc at each Re* against μ and μ_eff
    python3 -m sedonset_plots weibull DIR
        DIR/weibull.csv, weibull_collapse.csv, tm.csv -> DIR/weibull.png, .svg: the
        collapse of the Θ_f distributions with the fitted Weibull, mean excess against
        size with the fitted slope and −1/α, and t_m against Θ_f
    python3 -m sedonset_plots lift DIR
        DIR/lift.csv -> DIR/lift.png, .svg: Θc(Re*) per λ with the fitted law, and
        1/Θc(λ) − 1/Θc(0) against λ with slope c
    python3 -m sedonset_plots hysteresis DIR
        DIR/hysteresis.csv -> DIR/hysteresis.png, .svg: Θc(Re*) from cessation per e_n,
        the onset level (mean Θ_f of the ramps) drawn over it
    python3 -m sedonset_plots profiles DIR
        DIR/profiles_at_threshold.csv, profiles_by_re.csv -> DIR/profiles.png, .svg:
        φ(z), v_x(z), a_x/(Θ g') at Θ ≈ Θc, and z_max, the mobile layer's velocity
        ratio and acceleration against Re*
    python3 -m sedonset_plots movie RUN_DIR
        RUN_DIR/trajectory.xyz as movie.mp4 (ffmpeg) or movie.gif, and movie-strip.png
    python3 -m sedonset_plots bed FILE.xyz OUT_STEM
        a 2D bed from a run's final.xyz (asperity clusters drawn asperity by asperity)
        -> OUT_STEM.png, OUT_STEM.svg

The studies call this themselves (the binary carries a copy of the package);
`sedonset plot KIND DIR` redraws from the CSV files. From a source tree:
`PYTHONPATH=python python3 -m sedonset_plots KIND DIR`.
"""
import argparse
import os
import sys

from .bed import plot_bed, plot_movie
from .hazard import plot_hazard
from .shields import plot_shields, plot_sweep
from .studies import plot_hysteresis, plot_lift, plot_plateaus, plot_profiles
from .weibull import plot_weibull


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["shields", "hazard", "sweep", "bed", "plateaus", "weibull", "lift",
                                    "hysteresis", "profiles", "movie"])
    p.add_argument("dir")
    p.add_argument("stem", nargs="?", default=None)
    p.add_argument("--convention", choices=["study", "stokes"], default="study")
    p.add_argument("--compare", action="append", default=[], help="shields: more threshold study folders")
    a = p.parse_args(argv)
    if a.kind == "bed":
        plot_bed(a.dir, a.stem or os.path.splitext(a.dir)[0])
    elif a.kind == "movie":
        plot_movie(a.dir)
    elif a.kind == "hazard":
        plot_hazard(a.dir)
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

