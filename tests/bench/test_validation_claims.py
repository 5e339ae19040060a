"""bench/validation/validation_claims.py on a synthetic claims table whose verdicts are
worked out by hand (VALIDATION.md §b: each claim decided on ten members and two seed sets).

    python3 tests/bench/test_validation_claims.py BENCH_DIR
"""
import math
import os
import subprocess
import sys
import tempfile
import unittest

BENCH = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "bench", "validation")
SCRIPT = os.path.join(BENCH, "validation_claims.py")

# The base on four seed sets: ln Θc at Re* = 190 is ln 0.04 + (−0.05, +0.05, −0.05, +0.05),
# so σ = sqrt(4 · 0.05² / 3) = 0.0577 and the noise band for a mean change is 2σ = 0.115.
BASE = {"1–10": 0.04 * math.exp(-0.05), "11–20": 0.04 * math.exp(0.05), "21–30": 0.04 * math.exp(-0.05),
        "31–40": 0.04 * math.exp(0.05)}


def table(rows):
    lines = ["setting,re_star,theta_c,theta_lo,theta_hi,state,runs,core_seconds"]
    for setting, seeds, theta in rows:
        lines.append(f'"{setting}, seeds {seeds}",190,{theta},{theta * 0.96},{theta * 1.04},bracketed,50,10')
    return "\n".join(lines) + "\n"


class Claims(unittest.TestCase):
    def verdicts(self, rows):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "claims.csv")
            with open(path, "w") as f:
                f.write(table([("base", s, t) for s, t in BASE.items()] + rows))
            r = subprocess.run([sys.executable, SCRIPT, path], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            return r.stdout

    def test_noise_is_the_spread_of_the_base_seed_sets(self):
        out = self.verdicts([])
        self.assertIn("σ(ln Θc) = 0.058 at Re* = 190 (4 base seed sets)", out)

    def test_a_mean_change_inside_two_sigma_supports_the_claim(self):
        # +10 % on both sets: mean ln change 0.0953 < 0.115.
        out = self.verdicts([("φ: layer", s, BASE[s] * 1.10) for s in ("1–10", "11–20")])
        self.assertIn("| φ: layer | 0.0419 / 0.0463, +10 % | no | insensitive to horizontally averaging φ | yes |", out)
        self.assertIn("insensitive to horizontally averaging φ: supported at ten members: yes", out)

    def test_a_mean_change_beyond_two_sigma_rejects_it(self):
        # +5 % and +25 %: mean ln change (0.0488 + 0.2231)/2 = 0.136 > 0.115.
        out = self.verdicts([("e_n = 0.5", "1–10", BASE["1–10"] * 1.05), ("e_n = 0.5", "11–20", BASE["11–20"] * 1.25)])
        self.assertIn("| yes | the quadratic-drag boundary does not depend on e_n | no |", out)

    def test_one_seed_set_alone_decides_nothing(self):
        out = self.verdicts([("b = 2", "1–10", BASE["1–10"] * 3.0)])
        self.assertIn("| ? | insensitive to the shape of f(φ) if f is very small inside the bed | not yet |", out)


if __name__ == "__main__":
    unittest.main()
