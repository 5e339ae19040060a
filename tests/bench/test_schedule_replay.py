"""bench/validation/schedule_replay.py on synthetic studies whose schedules are worked out by hand
(PERFORMANCE.md's table of how many cores one threshold search keeps busy).

    python3 tests/bench/test_schedule_replay.py BENCH_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BENCH = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "bench", "validation")
SCRIPT = os.path.join(BENCH, "schedule_replay.py")


def make_study(root, levels, settings=None):
    """levels: [(Θ, moving, [seconds of member 0, 1, ...])] in the order the search chose them."""
    study = {"members": len(levels[0][2]), "mobile_fraction": 0.5, "blowup": "mobile"}
    study.update(settings or {})
    with open(os.path.join(root, "study.json"), "w") as f:
        json.dump(study, f)
    rows = ["re_star,theta,member,seed,status,stopped,t_stop,t_end,q_star,wall_seconds,dir"]
    for theta, moving, seconds in levels:
        for m, s in enumerate(seconds):
            status = "moving" if moving else "stopped"
            rows.append(f"0.3,{theta},{m},{m + 1},{status},{str(not moving).lower()},,1,0,{s},runs/m{m}")
    with open(os.path.join(root, "runs.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")


def run(root, *args):
    return subprocess.run([sys.executable, SCRIPT, *args, root], capture_output=True, text=True)


EVEN = [(0.1, False, [1] * 5), (0.4, True, [1] * 5), (0.2, False, [1] * 5)]
# Level 0.1 is decided by members 0–2 at t = 2; its members 3 and 4 take 4 s each.
UNEVEN = [(0.1, False, [1, 1, 1, 4, 4]), (0.4, True, [1] * 5), (0.2, False, [1] * 5)]


class ScheduleReplay(unittest.TestCase):
    def test_even_runs_fill_five_slots_and_leave_ten_half_idle_at_the_end(self):
        # 5 slots: 0.1 in [0, 1], 0.4 in [1, 2], 0.2 (submitted once 0.4 is decided) in
        # [2, 3]: no slot waits. 10 slots: 0.1 and 0.4 together in [0, 1], then 0.2 alone
        # in [1, 2]: 15 s of work in 20 slot-seconds, 25 % waiting. One slot: the sum.
        with tempfile.TemporaryDirectory() as root:
            make_study(root, EVEN)
            r = run(root, "--slots", "1,5,10")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn(f"| {root} | 1 | 15 | 15 | 0 % |", r.stdout)
            self.assertIn(f"| {root} | 5 | 3 | 3 | 0 % |", r.stdout)
            self.assertIn(f"| {root} | 10 | 2 | 2 | 25 % |", r.stdout)

    def test_two_slots_wait_on_the_long_members_of_a_decided_level(self):
        # By hand (2 slots, FIFO): 0.1's members 3 and 4 hold both slots until t = 5 and 6,
        # 0.4 runs from 5 to 7 and decides at 7, 0.2 runs from 8 to 11: 21 s of work,
        # wall 11 (deferring 0.4's last member behind 0.2 ends at 11 too).
        with tempfile.TemporaryDirectory() as root:
            make_study(root, UNEVEN)
            r = run(root, "--slots", "2", "--defer")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn(f"| {root} | 2 | 10 | 11 | 5 % | 11 | +0.0 % |", r.stdout)

    def test_studies_it_cannot_replay_are_refused_by_name(self):
        with tempfile.TemporaryDirectory() as root:
            make_study(root, EVEN, {"early_verdict": True})
            r = run(root)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("study.early_verdict", r.stderr)
        with tempfile.TemporaryDirectory() as root:
            make_study(root, EVEN)
            r = run(root, "--slots", "2,0")
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("--slots: '2,0' holds a value below 1", r.stderr)


if __name__ == "__main__":
    unittest.main()
