#!/usr/bin/env bash
# `pip install .` as the README gives it, into a fresh virtual environment that sees
# Debian's packages: the installed `sedonset` imports, runs a bed, and finds its plotting
# package. SEDONSET_BUILD_DIR hands setup.py the build that `make` made, so the module is
# installed as built instead of compiled a second time.
#   tests/python/test_pip_install.sh SOURCE_DIR BUILD_DIR PYTHON
set -euo pipefail
src=$1 build=$2 python=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" -m venv --system-site-packages "$work/venv"
SEDONSET_BUILD_DIR=$build "$work/venv/bin/pip" install --no-build-isolation --no-deps -q "$src"
cd "$work"  # away from the source tree, so that only the installed package can be imported
"$work/venv/bin/python" - <<'PY'
import os
import sedonset
import sedonset_plots

assert sedonset.__version__ == "0.1.0", sedonset.__version__
assert os.path.dirname(sedonset.__file__).startswith(os.path.realpath(os.getcwd())), sedonset.__file__
e = sedonset.Engine(sedonset.Config("S-1-quick", {"system.n": 24, "system.fill_height": 2.0}))
e.step(10)
assert e.steps == 10 and len(e) == 24, (e.steps, len(e))
assert hasattr(sedonset_plots, "__file__")
print("pip install: ok", sedonset.__file__)
PY
