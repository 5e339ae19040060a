"""python/sedonset_plots/hazard.py: the per-level rate at a shape k against a hand
calculation, the observation times read from threshold.csv's column names, the range
read from config.toml, and the figure written from a synthetic study folder (one Re*
with a fit, one without).

    python3 tests/plots/test_hazard_plot.py PYTHON_DIR
"""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "python"))
from sedonset_plots.hazard import hazard_range, level_rates, observation_times, plot_hazard  # noqa: E402

RUNS = "re_star,theta,member,seed,status,stopped,t_stop,t_end,q_star,wall_seconds,dir\n" + "".join([
    # Θ = 0.2: arrests at 10 and 30, one censored at 100, one blown up (left out)
    "3,0.2,0,1,stopped,true,10,10,0,1,a\n", "3,0.2,1,2,stopped,true,30,30,0,1,a\n",
    "3,0.2,2,3,moving,false,,100,0.1,1,a\n", "3,0.2,3,4,failed,false,,5,0,1,a\n",
    # Θ = 0.25: no arrest, two censored at 100
    "3,0.25,0,1,moving,false,,100,0.1,1,a\n", "3,0.25,1,2,moving,false,,100,0.1,1,a\n",
    # another Re*: not mixed in
    "100,0.2,0,1,stopped,true,1,1,0,1,a\n",
])


class HazardPlot(unittest.TestCase):
    def test_level_rates_at_a_shape(self):
        k, delay = 2.0, 5.0
        rates = level_rates(self.rows(RUNS), 3.0, k, delay)
        self.assertEqual([r[0] for r in rates], [0.2, 0.25])
        # Θ = 0.2: 2 arrests over Σ τ^k = 5² + 25² + 95²; Θ = 0.25: 1.14 over 2 · 95², a bound.
        self.assertAlmostEqual(rates[0][1], (2 / (25 + 625 + 9025)) ** 0.5, places=12)
        self.assertFalse(rates[0][2])
        self.assertAlmostEqual(rates[1][1], (1.14 / (2 * 9025)) ** 0.5, places=12)
        self.assertTrue(rates[1][2])

    def test_times_and_range_and_figure(self):
        d = tempfile.mkdtemp()
        head = ("re_star,theta_c,theta_lo,theta_hi,hazard,hazard_A,hazard_b,hazard_k,hazard_delay,theta_c_cap,"
                "theta_c_cap_err,theta_c_at_1000t0,theta_c_at_1000t0_err,theta_c_at_300t0,theta_c_at_300t0_err\n")
        with open(os.path.join(d, "threshold.csv"), "w") as f:
            f.write(head + "3,0.22,0.2,0.25,fitted,2.0,-40,1.5,0,0.21,0.01,0.26,0.02,0.2,0.01\n"
                    + "100,0.05,0.045,0.055,too few arrests to fit a rate (fewer than 5; or all on one level)"
                    + ",,,,0,,,,,,\n")
        with open(os.path.join(d, "runs.csv"), "w") as f:
            f.write(RUNS)
        with open(os.path.join(d, "config.toml"), "w") as f:
            f.write("[study]\nhazard_range = 0.25  # –\n")
        with open(os.path.join(d, "threshold.csv")) as f:
            rows = self.rows(f.read())
        self.assertEqual(observation_times(rows), [(300.0, "theta_c_at_300t0"), (1000.0, "theta_c_at_1000t0")])
        self.assertEqual(hazard_range(d), 0.25)
        plot_hazard(d)
        for ext in ("png", "svg"):
            self.assertGreater(os.path.getsize(os.path.join(d, f"hazard.{ext}")), 1000)
        self.assertEqual(hazard_range(tempfile.mkdtemp()), 0.5)  # no config.toml: the default

    @staticmethod
    def rows(text):
        import csv
        import io
        return list(csv.DictReader(io.StringIO(text)))


if __name__ == "__main__":
    unittest.main()
