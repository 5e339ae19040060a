#!/usr/bin/python3
"""The "every curve" figure of docs/EXTENSIONS.md, from a finished (or partly finished)
extensions section: Θc(Re*) in the textbook Re* for the study's model and with each effect
beyond it (the law of the wall and its lift, restitution by Stokes number, turbulence),
against the published Shields fits, with each curve's plateau and minimum printed.

    bench/validation/validation.sh extensions runs/validation     # the studies (1–2 h on 2 cores)
    /usr/bin/python3 examples/every_curve.py [OUT]                # OUT defaults to runs/validation

Reads OUT/extensions.csv (the table validation.sh writes beside its study folders) and
the fits of the first finished row's study; writes OUT/extensions-all.png and one figure
per effect (OUT/extensions-profile.png, -restitution, -stress, -field)."""
import glob
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1] if len(sys.argv) > 1 else "runs/validation"
table = os.path.join(out, "extensions.csv")
fits = sorted(glob.glob(os.path.join(out, "extensions", "*", "re_*", "shields_fits.csv")))
if not os.path.exists(table) or not fits:
    sys.exit(f"{table}: no finished extensions rows yet (run bench/validation/validation.sh extensions {out})")
subprocess.run([sys.executable, os.path.join(here, "..", "bench", "validation", "extensions_plot.py"), table, fits[0],
                out], check=True)
print(f"figures in {out}/extensions-*.png")
