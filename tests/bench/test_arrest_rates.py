"""bench/validation/arrest_rates.py on synthetic studies whose fit is known by hand: three levels
whose rates k/E lie exactly on λ = exp(A + b Θ), so the maximum-likelihood fit must pass
through them, and short-cap copies of the same members that must merge into the same
records (or be refused when they contradict them).

    python3 tests/bench/test_arrest_rates.py BENCH_DIR
"""
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

BENCH = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "bench", "validation")
sys.path.insert(0, os.path.dirname(__file__))
from test_validation_caps import make_study  # noqa: E402  (the synthetic study writer)

SCRIPT = os.path.join(BENCH, "arrest_rates.py")

# Cap 500 t0 at every level; stopping times as fractions of it (None: moving at the cap).
# Level 0.1: 4 arrests in 100 + 200 + 300 + 400 = 1000 t0; 0.2: 2 in 200 + 300 + 500; 0.3:
# 1 in 500 + 500. λ = 4, 2, 1 × 10^-3: halving per 0.1 in Θ, b = −ln 2 / 0.1 = −6.931.
LONG = {0.1: (500.0, [0.2, 0.4, 0.6, 0.8]), 0.2: (500.0, [0.4, 0.6, None]), 0.3: (500.0, [1.0, None])}
# The same members under a cap of 250 t0: only the arrests before 250 are seen.
SHORT = {0.1: (250.0, [0.4, 0.8, None, None]), 0.2: (250.0, [0.8, None, None]), 0.3: (250.0, [None, None])}


def study(root, name, levels):
    path = os.path.join(root, name)
    os.makedirs(path)
    make_study(path, 0.2, 0.3, levels)
    return path


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


class ArrestRates(unittest.TestCase):
    def test_rates_on_one_exponential_are_fitted_exactly_and_give_the_cap_s_theta_c(self):
        with tempfile.TemporaryDirectory() as root:
            r = run("--theta-range", "0.05,0.35", study(root, "long", LONG))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("| 0.1 | 4 | 4 | 1000 | 0.004 | yes |", r.stdout)
            self.assertIn("| 0.3 | 2 | 1 | 1000 | 0.001 | yes |", r.stdout)
            # A = ln(4e-3) + 0.1 ln 2 = −4.828; e-fold per 0.1 / ln 2 = 0.1443.
            self.assertIn("λ(Θ) = exp(-4.828 -6.93 Θ)", r.stdout)
            self.assertIn("e-fold per 0.1443", r.stdout)
            self.assertIn("deviance 0.00 on 1 degrees of freedom", r.stdout)
            # λ(Θc) · 500 = ln 2 with λ(Θ) = 10^-3 · 2^(−(Θ − 0.3)/0.1):
            # Θc = 0.3 − 0.1 log2(1000 ln 2 / 500) = 0.2529.
            expected = 0.3 - 0.1 * math.log2(1000.0 * math.log(2.0) / 500.0)
            self.assertIn(f"| 500 | {expected:.4g} ± ", r.stdout)

    def test_short_cap_copies_of_the_members_merge_into_the_long_records(self):
        with tempfile.TemporaryDirectory() as root:
            long_only = run("--theta-range", "0.05,0.35", study(root, "long", LONG))
            both = run("--theta-range", "0.05,0.35", study(root, "short", SHORT), os.path.join(root, "long"))
            self.assertEqual(both.returncode, 0, both.stderr)
            fit = [line for line in long_only.stdout.splitlines() if line.startswith("| 0.")]
            self.assertEqual(fit, [line for line in both.stdout.splitlines() if line.startswith("| 0.")])
            # The short study's own caps predict a lower Θc: λ(Θc) · 250 = ln 2.
            expected = 0.3 - 0.1 * math.log2(1000.0 * math.log(2.0) / 250.0)
            self.assertIn(f"| 250 | {expected:.4g} ± ", both.stdout)

    def test_a_member_moving_past_its_own_arrest_is_refused(self):
        # Member 2 of level 0.1 stops at 300 t0 in LONG but is still moving at 400 here.
        bad = {0.1: (400.0, [0.25, 0.5, None, None])}
        with tempfile.TemporaryDirectory() as root:
            r = run("--theta-range", "0.05,0.35", study(root, "long", LONG), study(root, "bad", bad))
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("Θ = 0.1, seed 3: stopped at 300 t0", r.stderr)
            self.assertIn("still moving at 400 t0", r.stderr)

    def test_a_delay_takes_the_settling_time_off_every_member(self):
        # --delay 50: level 0.1 observes 1000 − 4 × 50 = 800 t0 (λ = 0.005), 0.3 900 t0.
        with tempfile.TemporaryDirectory() as root:
            long = study(root, "long", LONG)
            r = run("--theta-range", "0.05,0.35", "--delay", "50", long)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("| 0.1 | 4 | 4 | 800 | 0.005 | yes |", r.stdout)
            self.assertIn("| 0.3 | 2 | 1 | 900 | 0.00111 | yes |", r.stdout)
            r = run("--theta-range", "0.05,0.35", "--delay", "150", long)  # past 0.1's first arrest
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("--delay: 150 t0 is past the arrest of Θ = 0.1, seed 1 (at 100 t0)", r.stderr)

    def test_the_weibull_shape_of_drawn_arrest_times_is_recovered(self):
        # 300 members per level, arrest times drawn from Weibull laws of shape 2 (scales 100
        # and 300 t0), none censored: k̂ must lie within 0.15 of 2 (its standard error is
        # ≈ 0.06 here), and the constant hazard must be rejected.
        rng = random.Random(7)
        levels = {}
        for theta, scale in ((0.1, 100.0), (0.2, 300.0)):
            times = [scale * (-math.log(1.0 - rng.random())) ** 0.5 for _ in range(300)]
            cap = 1.01 * max(times)
            levels[theta] = (cap, [t / cap for t in times])
        with tempfile.TemporaryDirectory() as root:
            r = run("--theta-range", "0.05,0.35", study(root, "drawn", levels))
            self.assertEqual(r.returncode, 0, r.stderr)
            line = next(x for x in r.stdout.splitlines() if x.startswith("Is the hazard constant"))
            k = float(line.split("k = ")[1].split(" ")[0])
            self.assertLess(abs(k - 2.0), 0.15, line)
            self.assertIn("constant hazard, rejected", line)

    def test_a_weibull_law_with_its_rate_log_linear_in_theta_is_recovered(self):
        # 400 members per level, times drawn from S(t) = exp(−(λ t)^2) with λ = 0.01,
        # 0.005, 0.0025 per t0 at Θ = 0.1, 0.2, 0.3 (A = ln 0.01 + 0.1 ln 2 = −3.912,
        # b = −ln 2 / 0.1 = −6.931), censored at a cap of 300 t0. Half the members move at
        # 300 t0 where λ · 300 = (ln 2)^(1/2): Θc = 0.3 − 0.1 log2(λ / 0.0025) = 0.2849.
        # Over eight seeds k̂ spread 1.86–2.05, b̂ ± 0.2 and the predicted Θc ± 0.004
        # (its printed σ); the bounds are three of those.
        rng = random.Random(7)
        levels = {}
        for theta, scale in ((0.1, 100.0), (0.2, 200.0), (0.3, 400.0)):
            times = [scale * (-math.log(1.0 - rng.random())) ** 0.5 for _ in range(400)]
            levels[theta] = (300.0, [t / 300.0 if t < 300.0 else None for t in times])
        with tempfile.TemporaryDirectory() as root:
            r = run("--theta-range", "0.05,0.35", study(root, "drawn", levels))
            self.assertEqual(r.returncode, 0, r.stderr)
            head = next(x for x in r.stdout.splitlines() if "rate log-linear in Θ" in x)
            k = float(head.split("k = ")[1].rstrip(":"))
            self.assertLess(abs(k - 2.0), 0.2, head)
            b = float(head.split("λ(Θ) = exp(")[1].split(" ")[1])
            self.assertLess(abs(b + 6.931), 0.6, head)
            self.assertIn("rises by ln 2 / |b|", r.stdout)
            row = next(x for x in r.stdout.splitlines() if x.startswith("| " + root))
            weibull = float(row.split(" | ")[3].split(" ± ")[0])
            self.assertLess(abs(weibull - 0.2849), 0.013, row)

    def test_a_range_that_is_not_two_levels_names_the_value(self):
        with tempfile.TemporaryDirectory() as root:
            long = study(root, "long", LONG)
            r = run("--theta-range", "0.3,0.1", long)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("--theta-range: '0.3,0.1' must satisfy 0 < LO < HI", r.stderr)
            r = run("--theta-range", "0.25,0.35", long)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("holds 1 level(s); the fit needs two or more", r.stderr)


if __name__ == "__main__":
    unittest.main()
