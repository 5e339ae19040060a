"""bench/validation/extensions_plot.py on synthetic curves whose summary is worked out by
hand: a curve with a minimum (its lowest point with a point on each side whose bracket
lies wholly above it), a broad one (two low points whose brackets overlap), two without, and a point that is not bracketed (left out), and the figures it writes.

    python3 tests/bench/test_extensions_plot.py BENCH_DIR
"""
import os
import subprocess
import sys
import tempfile
import unittest

BENCH = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "bench", "validation")
SCRIPT = os.path.join(BENCH, "extensions_plot.py")

ROWS = [
    # base: falls monotonically from 0.235 to 0.048, no minimum
    ("base", 3, 0.235), ("base", 10, 0.189), ("base", 30, 0.092), ("base", 100, 0.056), ("base", 300, 0.048),
    # a curve with a minimum at Re* = 30 of 0.03, 0.6 × its 0.05 at Re* = 300
    ("field turbulence", 3, 0.11), ("field turbulence", 10, 0.06), ("field turbulence", 30, 0.03),
    ("field turbulence", 100, 0.045), ("field turbulence", 300, 0.05),
    # a broad minimum: the two lowest points' brackets overlap (0.0400 ± 3 % and 0.0390 ±
    # 3 %), so neither lies below both neighbours; the lowest, at Re* = 30, is still a
    # minimum: Re* = 3 and Re* = 100 lie wholly above it. 0.0390/0.052 = 0.75.
    ("all together", 3, 0.22), ("all together", 10, 0.040), ("all together", 30, 0.039),
    ("all together", 100, 0.050), ("all together", 300, 0.052),
    # lowest at the end: no minimum, however the points fall
    ("restitution by St", 3, 0.22), ("restitution by St", 30, 0.20), ("restitution by St", 300, 0.05),
]


class ExtensionsPlot(unittest.TestCase):
    def run_script(self):
        d = tempfile.mkdtemp()
        src = os.path.join(d, "extensions.csv")
        with open(src, "w") as f:
            f.write("setting,re_star,theta_c,theta_lo,theta_hi,state,runs,core_seconds\n")
            for name, re, tc in ROWS:
                f.write(f'"{name}",{re},{tc},{tc * 0.97},{tc * 1.03},bracketed,25,100\n')
            f.write('"wall profile",3,0.05,0.05,0.05,below_range,5,10\n')
        fits = os.path.join(d, "fits.csv")
        with open(fits, "w") as f:
            f.write('fit,label,re_star,theta_c\nsoulsby1997,"Soulsby & Whitehouse (1997)",1,0.2\n'
                    'soulsby1997,"Soulsby & Whitehouse (1997)",1000,0.05\n')
        out = os.path.join(d, "img")
        text = subprocess.run([sys.executable, SCRIPT, src, fits, out], check=True, capture_output=True,
                              text=True).stdout
        return text, out

    def test_summary_rows(self):
        text, out = self.run_script()
        rows = {line.split("|")[1].strip(): line for line in text.splitlines() if line.startswith("| ")}
        self.assertIn("| base | 0.235 (Re* = 3) | none | 0.048 (Re* = 300) | above 0.12 ± 0.03 |", text)
        self.assertIn("at Re* = 30: Θc = 0.03, 0.60 × the value at Re* = 300", rows["field turbulence"])
        self.assertIn("within 0.12 ± 0.03", rows["field turbulence"])
        self.assertIn("at Re* = 30: Θc = 0.039, 0.75 × the value at Re* = 300", rows["all together"])
        self.assertIn("| none |", rows["restitution by St"])
        self.assertNotIn("wall profile", rows)  # its only point is not bracketed
        for key in ("profile", "restitution", "stress", "field", "all"):
            self.assertTrue(os.path.getsize(os.path.join(out, f"extensions-{key}.png")) > 1000, key)


    def test_the_example_draws_from_a_section_folder(self):
        # examples/every_curve.py: OUT/extensions.csv and a row's shields_fits.csv.
        d = tempfile.mkdtemp()
        with open(os.path.join(d, "extensions.csv"), "w") as f:
            f.write("setting,re_star,theta_c,theta_lo,theta_hi,state,runs,core_seconds\n")
            for name, re, tc in ROWS:
                f.write(f'"{name}",{re},{tc},{tc * 0.97},{tc * 1.03},bracketed,25,100\n')
        row = os.path.join(d, "extensions", "base", "re_3")
        os.makedirs(row)
        with open(os.path.join(row, "shields_fits.csv"), "w") as f:
            f.write('fit,label,re_star,theta_c\nx,"A fit",1,0.2\nx,"A fit",1000,0.05\n')
        example = os.path.join(BENCH, "..", "..", "examples", "every_curve.py")
        text = subprocess.run([sys.executable, example, d], check=True, capture_output=True, text=True).stdout
        self.assertIn("| base | 0.235 (Re* = 3) | none |", text)
        self.assertTrue(os.path.getsize(os.path.join(d, "extensions-all.png")) > 1000)


if __name__ == "__main__":
    unittest.main()
