"""bench/validation/flux_bursts.py on synthetic flux records whose bursts are counted by
hand: two runs, one with two bursts and one always moving, sampled every 0.5 t0.

    python3 tests/bench/test_flux_bursts.py BENCH_DIR
"""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

BENCH = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "bench", "validation")
SCRIPT = os.path.join(BENCH, "flux_bursts.py")


def write_run(d, name, qs):
    run = os.path.join(d, name)
    os.makedirs(run)
    with open(os.path.join(run, "timeseries.csv"), "w") as f:
        f.write("t,q_star,mobile\n")
        for k, q in enumerate(qs):
            f.write(f"{0.5 * k},{q},0\n")
    return run


class FluxBursts(unittest.TestCase):
    def test_bursts_sizes_gaps_and_factor(self):
        d = tempfile.mkdtemp()
        # Run a: 0 0 [1 2] 0 0 0 [4] 0 0 (10 samples of 0.5 t0; threshold 0.5): bursts at
        # t = 1 (1 t0, size 1.5) and t = 3.5 (0.5 t0, size 2); gap 3.5 − 2 = 1.5 t0.
        a = write_run(d, "a", [0, 0, 1, 2, 0, 0, 0, 4, 0, 0])
        # Run b: always above: one burst of 5 t0, size 0.5 · 10 · 1 = 5.
        b = write_run(d, "b", [1] * 10)
        out = os.path.join(d, "bursts.csv")
        text = subprocess.run([sys.executable, SCRIPT, "--threshold", "0.5", "--csv", out, a, b], check=True,
                              capture_output=True, text=True).stdout
        # Active time 1.5 + 5 = 6.5 of 10 t0.
        self.assertIn("intermittency factor: 0.650, bursts: 3", text)
        self.assertIn("| quiescent gap (t0) | 1.5 | 1.5 | 1.5 |", text)
        with open(out, newline="") as f:
            rows = [(float(r["start"]), float(r["duration"]), float(r["size"]), float(r["peak"]))
                    for r in csv.DictReader(f)]
        self.assertEqual(rows, [(1.0, 1.0, 1.5, 2.0), (3.5, 0.5, 2.0, 4.0), (0.0, 5.0, 5.0, 1.0)])

    def test_skip_and_default_threshold(self):
        d = tempfile.mkdtemp()
        # Mean of the kept samples [0, 10, 0, 10] is 5: the default threshold is 0.25.
        a = write_run(d, "a", [100, 100, 0, 10, 0, 10])
        text = subprocess.run([sys.executable, SCRIPT, "--skip", "1.0", a], check=True, capture_output=True,
                              text=True).stdout
        self.assertIn("threshold q* > 0.25", text)
        self.assertIn("bursts: 2", text)


if __name__ == "__main__":
    unittest.main()
