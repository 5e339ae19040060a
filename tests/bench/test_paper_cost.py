"""bench/validation/paper_cost.py on cases worked out by hand (docs/USAGE.md "Paper-size
studies": the cost of a paper-size map from measured runs).

    python3 tests/bench/test_paper_cost.py BENCH_DIR
"""
import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

BENCH = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "bench", "validation")
SCRIPT = os.path.join(BENCH, "paper_cost.py")
spec = importlib.util.spec_from_file_location("paper_cost", SCRIPT)
pc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pc)

RUNS = """setting,re_star,theta,theta_c,status,t_end,wall_seconds
S-1,1,0.3,0.2,moving,100,100
S-1,1,0.4,0.2,moving,100,400
S-1,1,0.15,0.2,stopped,10,10
S-1,1,0.05,0.2,stopped,1,1
S-1,100,0.3,0.2,moving,100,1000
S-1,100,0.1,0.2,stopped,10,10
"""
LEVELS = """re_star,theta,members,moving,stopped,failed,fraction_moving
1,0.05,2,0,2,0,0
1,0.5,2,2,0,0,1
"""
THRESHOLD = """re_star,theta_c
1,0.2
"""


class PaperCost(unittest.TestCase):
    def test_interpolation_is_linear_in_logs_and_held_beyond(self):
        pts = [(1.0, 1.0), (100.0, 100.0)]
        self.assertAlmostEqual(pc.interpolate(pts, 10.0), 10.0, places=12)
        self.assertEqual(pc.interpolate(pts, 0.1), 1.0)
        self.assertEqual(pc.interpolate(pts, 1e4), 100.0)

    def test_member_costs_follow_the_measured_runs(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "runs.csv")
            open(path, "w").write(RUNS)
            runs = pc.read_runs(path, "S-1")
        # Mobile at Re* = 1: 100 s at Θ/Θc = 1.5, 400 s at 2; at √3 ≈ 1.73 (between, in logs):
        # 100 · 4^(ln(√3/1.5)/ln(2/1.5)) = 100 · 4^0.5 = 200 s.
        r = 1.5 * (2.0 / 1.5) ** 0.5
        self.assertAlmostEqual(pc.member_cost(runs, 1.0, r, True), 200.0, places=9)
        self.assertAlmostEqual(pc.member_cost(runs, 1.0, 5.0, True), 400.0)  # held beyond the last
        # Re* = 10, halfway in log Re* between 1 (400 s at r = 2) and 100 (1000 s, held):
        # √(400 · 1000) s.
        self.assertAlmostEqual(pc.member_cost(runs, 10.0, 2.0, True), (400.0 * 1000.0) ** 0.5, places=9)
        # Stopped: the nearest measured r at each Re*.
        self.assertEqual(pc.member_cost(runs, 1.0, 0.7, False), 10.0)
        self.assertEqual(pc.member_cost(runs, 1.0, 0.26, False), 1.0)

    def test_wall_time_replays_the_searches_on_the_slots(self):
        # Two searches of 3 levels of 2 members, 1 s each. On 2 slots the first two levels
        # of both (8 members) take 4 s; search A's third level, queued at t = 2 behind B's,
        # runs 4–5 and B's 5–6: 6 s. With many slots each step takes 1 s: 2 s.
        s = [[[1.0, 1.0]] * 3, [[1.0, 1.0]] * 3]
        self.assertAlmostEqual(pc.wall_time(s, 2), 6.0)
        self.assertAlmostEqual(pc.wall_time(s, 100), 2.0)

    def test_a_map_from_a_template(self):
        with tempfile.TemporaryDirectory() as d:
            open(os.path.join(d, "runs.csv"), "w").write(RUNS)
            open(os.path.join(d, "q-levels.csv"), "w").write(LEVELS)
            open(os.path.join(d, "q-threshold.csv"), "w").write(THRESHOLD)
            r = subprocess.run([sys.executable, SCRIPT, "--runs", os.path.join(d, "runs.csv"), "--setting", "S-1",
                                "--template", os.path.join(d, "q-levels.csv"), "--members", "2", "--re-star-min", "1",
                                "--re-star-max", "1", "--re-star-points", "1", "--cores", "1"],
                               capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        # tol 0.05 from [0.05, 0.5]: 2 + ceil(log2(ln 10 / ln 1.05)) = 8 levels. Θ = 0.05
        # (r = 0.25): 2 stopped, 1 s each; Θ = 0.5 (r = 2.5): 2 mobile, 400 s each; six more at
        # Θc (r = 1): one mobile (held at 100 s) and one stopped (nearest r = 0.75: 10 s) each.
        # 2 + 800 + 6 · 110 = 1462 s.
        self.assertIn("8 levels, 16 runs", r.stdout)
        self.assertIn(f"work: {1462 / 3600:.1f} core-hours", r.stdout)
        self.assertIn(f"on   1 cores: {1462 / 3600:6.1f} h wall", r.stdout)


if __name__ == "__main__":
    unittest.main()
