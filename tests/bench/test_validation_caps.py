"""bench/validation/validation_caps.py (and bench/validation/early_verdict_savings.py) on a synthetic study
whose verdicts at shorter caps are known by hand: the exact re-derivation that
VALIDATION.md §a's cap table rests on.

    python3 tests/bench/test_validation_caps.py BENCH_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BENCH = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "bench", "validation")
SCRIPT = os.path.join(BENCH, "validation_caps.py")

# Three levels of five members, each level with its own cap T (t_run_max). Stopping
# times as fractions of T; None = still moving at T.
LEVELS = {
    0.1: (1000.0, [0.05, 0.1, 0.2, 0.3, 0.4]),    # static at every cap down to 1/2
    0.2: (800.0, [0.3, 0.45, 0.8, None, None]),   # static at T (2 of 5 move), mobile at T/2
    0.4: (600.0, [None, None, None, None, 0.9]),  # mobile at every cap
}


def make_study(root, lo, hi, levels=None, settings=None):
    levels = levels or LEVELS
    study = {"members": 5, "mobile_fraction": 0.5, "blowup": "mobile"}
    study.update(settings or {})
    with open(os.path.join(root, "study.json"), "w") as f:
        json.dump(study, f)
    rows = ["re_star,theta,member,seed,status,stopped,t_stop,t_end,q_star,wall_seconds,dir"]
    for theta, (cap, stops) in levels.items():
        for m, s in enumerate(stops):
            d = f"runs/theta_{theta}/m{m:02d}"
            os.makedirs(os.path.join(root, d))
            with open(os.path.join(root, d, "summary.json"), "w") as f:
                json.dump({"t_run_max": cap}, f)
            if s is None:
                status, t_stop, t_end = "moving", "", cap
            elif isinstance(s, str):  # "b0.4": blew up at 0.4 T
                status, t_stop, t_end = "failed", "", float(s[1:]) * cap
            else:
                status, t_stop, t_end = "stopped", s * cap, s * cap
            rows.append(f"0.3,{theta},{m},{m + 1},{status},{str(s is not None).lower()},{t_stop},{t_end},0,1,{d}")
    with open(os.path.join(root, "runs.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    with open(os.path.join(root, "threshold.csv"), "w") as f:
        f.write(f"re_star,theta_c,theta_lo,theta_hi,state\n0.3,{(lo * hi) ** 0.5},{lo},{hi},bracketed\n")


def run(root, *args):
    return subprocess.run([sys.executable, SCRIPT, root, *args], capture_output=True, text=True)


class ValidationCaps(unittest.TestCase):
    def test_brackets_at_shorter_caps_are_the_hand_derived_ones(self):
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.2, 0.4)
            r = run(root, "--fractions", "1,0.5,0.25")
            self.assertEqual(r.returncode, 0, r.stderr)
            # At T the bracket is the study's; at T/2 level 0.2 has 3 of 5 moving (mobile);
            # at T/4 level 0.1 still has 1 of 5 moving and stays static.
            self.assertIn("| 1 × | 0.2828 | [0.2, 0.4] | bracketed |", r.stdout)
            self.assertIn("| 0.5 × | 0.1414 | [0.1, 0.2] | bracketed |", r.stdout)
            self.assertIn("| 0.25 × | 0.1414 | [0.1, 0.2] | bracketed |", r.stdout)
            self.assertIn("| 0.2 | 800 | 240, 360, 640, –, – | no | yes | yes |", r.stdout)
            # Arrest rate of level 0.2: 3 arrests in 240 + 360 + 640 + 2 × 800 = 2840 t0, median
            # ln 2 · 2840 / 3 = 656 t0.
            self.assertIn("| 0.2 | 3/5 | 2840 | 0.0011 ± 0.00061 | 656 | 800 |", r.stdout)
            # Level 0.4: 1 arrest (at 540) in 4 × 600 + 540 = 2940 t0.
            self.assertIn("| 0.4 | 1/5 | 2940 | 0.00034 ± 0.00034 | 2038 | 600 |", r.stdout)

    def test_a_cap_where_the_lowest_level_turns_mobile_is_below_range(self):
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.2, 0.4)
            r = run(root, "--fractions", "0.1")  # level 0.1: 4 of 5 still move at T/10
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("| 0.1 × | nan | [nan, 0.1] | below_range |", r.stdout)

    def test_an_early_verdict_study_leaves_what_its_missing_members_could_turn_open(self):
        # Level 0.1 recorded only the three members that decided it (all stopped).
        levels = {0.1: (1000.0, [0.05, 0.1, 0.2]), 0.4: (600.0, [None, None, None])}
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.1, 0.4, levels, {"early_verdict": True})
            r = run(root, "--fractions", "1,0.125")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("ended levels early", r.stdout)
            # At T/8 two of the three have stopped: 2 stopped, 1 moving, 2 unknown: "?".
            self.assertIn("| 0.1 | 1000 | 50, 100, 200 | no | ? |", r.stdout)
            self.assertIn("| 0.125 × | nan | [nan, 0.4] | below_range |", r.stdout)

    def test_a_blown_up_member_votes_as_study_blowup_says(self):
        # Level 0.2: two stopped, one moving, two blown up at 0.4 T.
        levels = {0.1: (1000.0, [0.1] * 5), 0.2: (800.0, [0.3, 0.35, None, "b0.4", "b0.4"]),
                  0.4: (600.0, [None] * 5)}
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.1, 0.2, levels)  # "mobile": 3 of 5 move
            r = run(root, "--fractions", "1")
            self.assertEqual(r.returncode, 0, r.stderr)
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.2, 0.4, levels, {"blowup": "error"})  # 1 of 3 voters moves
            r = run(root, "--fractions", "1,0.375")
            self.assertEqual(r.returncode, 0, r.stderr)
            # Below the blow-ups' 0.4 T both still move and vote: 4 of 5 at 3/8 T.
            self.assertIn("| 0.375 × | 0.1414 | [0.1, 0.2] | bracketed |", r.stdout)

    def test_a_sweep_without_threshold_csv_is_read_the_same_way(self):
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.2, 0.4)
            os.remove(os.path.join(root, "threshold.csv"))
            r = run(root, "--fractions", "1")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("a sweep's fixed levels", r.stdout)
            self.assertIn("| 0.2 | 3/5 | 2840 | 0.0011 ± 0.00061 | 656 | 800 |", r.stdout)

    def test_early_verdict_savings_sums_the_members_past_each_deciding_prefix(self):
        # Every run costs 1 s (make_study). At its own cap each level is decided by its
        # first three members: 0.1 and 0.2 by three stopped, 0.4 by three moving, so two
        # members of each (6 of 15 s) ran past the decision.
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.2, 0.4)
            r = subprocess.run([sys.executable, os.path.join(BENCH, "early_verdict_savings.py"), root],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn(f"| {root} | 15 | 6 (40 %) |", r.stdout)

    def test_a_study_whose_records_disagree_with_its_result_is_refused(self):
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.1, 0.2)  # not what its runs give
            r = run(root)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("differs from threshold.csv", r.stderr)

    def test_a_fraction_outside_0_1_names_the_value_and_the_range(self):
        with tempfile.TemporaryDirectory() as root:
            make_study(root, 0.2, 0.4)
            r = run(root, "--fractions", "1,2")
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("--fractions: 2.0 is out of range", r.stderr)


if __name__ == "__main__":
    unittest.main()
