#!/usr/bin/env python3
"""Where the time of a step goes, per bed of the LAMMPS comparison: `perf record` (the
cpu-clock software event, which every VM has) of `sedonset bench` on each bed, the
samples summed by stage of the step, written as CSV for bench/perf/render_performance.py.

    python3 bench/perf/profile_rows.py [SEDONSET_BINARY] > docs/data/perf/MACHINE/profile.csv

Needs Debian's linux-perf (`perf`). One core (taskset -c 0), 4 s timed per bed after
20 t0 of settling; shares are of the whole process's samples, settling included, so
they describe the bed as `sedonset bench` leaves it (fluid-off beds settled, the full
model mobile at Θ = 0.1).
"""
import csv
import os
import re
import subprocess
import sys
import tempfile

OFF = "--set fluid.flow=still --set fluid.drag=linear --set fluid.theta=0.1 --set fluid.re_star=10"
D2 = "--set system.dim=2 --set system.size_ratio=1.4 --set system.fill_height=10"
CS = "--set contact.friction=cundall-strack --set contact.mu=0.5"
BEDS = [
    ("3D fluid off, N = 400", f"S-1 --set system.n=400 {OFF}"),
    ("3D fluid off, N = 4000", f"S-1 --set system.n=4000 {OFF}"),
    ("2D fluid off, N = 2000", f"S-1 {D2} --set system.n=2000 {OFF}"),
    ("3D Cundall–Strack, N = 400", f"S-1 --set system.n=400 {OFF} {CS}"),
    ("3D full model, N = 400", "S-1-quick --set system.n=400 --set fluid.phi_skip=0"),
    ("3D full model, N = 4000", "S-1-quick --set system.n=4000 --set fluid.phi_skip=0"),
]
# The step's stages, by the symbols that hold their loops (first match wins).
STAGES = [
    ("φ: probe pass", r"ProbeRows|probe_packing|partner_data|local_packing|layer_packing|refresh_fluid|acos"),
    ("list build", r"NeighborLists|set_pair_constants|cell_order|ContactHistory|reorder|permute|rebuild"),
    ("near rows' take", r"NearRows.*take|contact_rows"),
    ("contact pass", r"NormalPairsImpl|NormalRowsImpl|FrictionRowsImpl|friction_rows|normal_rows|scalar_contact_pass"),
    ("pass 2 and the rest of the force evaluation", r"compute_forces|finish_forces"),
    ("integration (velocity Verlet)", r"step_verlet|step_gear6"),
    ("observables (hops, samples)", r"HopTracker|Observables|sample"),
    ("exp, memset and other libc", r"__ieee754|__memset|__memcpy|libm|libc"),
]


def stage_of(symbol):
    for name, pattern in STAGES:
        if re.search(pattern, symbol):
            return name
    return "other"


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/sedonset"
    out = csv.writer(sys.stdout)
    out.writerow(["bed", "stage", "share"])
    for bed, args in BEDS:
        with tempfile.TemporaryDirectory() as d:
            data = os.path.join(d, "perf.data")
            subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", "4000", "-o", data, "taskset", "-c", "0",
                            binary, "bench", *args.split(), "--settle", "20", "--seconds", "4", "--repeats", "1"],
                           check=True, capture_output=True)
            rep = subprocess.run(["perf", "report", "-i", data, "--stdio", "--sort", "symbol", "--percent-limit", "0"],
                                 check=True, capture_output=True, text=True).stdout
        shares = {}
        for line in rep.splitlines():
            m = re.match(r"^\s+([0-9.]+)%\s+\[[.k]\]\s+(.*)$", line)
            if m:
                stage = stage_of(m.group(2))
                shares[stage] = shares.get(stage, 0.0) + float(m.group(1))
        for name, _ in STAGES + [("other", "")]:
            if shares.get(name, 0.0) >= 0.5:
                out.writerow([bed, name, f"{shares[name]:.0f}"])


if __name__ == "__main__":
    main()
