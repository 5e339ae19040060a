#!/usr/bin/env bash
# Prints the path of a python3 that imports what sedonset's scripts and tests need
# (numpy, matplotlib, ase). Debian's python3-* packages are seen by /usr/bin/python3,
# which need not be the first python3 on PATH. Exit 1 if none does.
for py in "${SEDONSET_PYTHON:-}" /usr/bin/python3 "$(command -v python3)" /usr/local/bin/python3; do
  [ -n "$py" ] && [ -x "$py" ] || continue
  if "$py" -c "import numpy, matplotlib, ase" >/dev/null 2>&1; then
    echo "$py"
    exit 0
  fi
done
echo "find-python: no python3 with numpy, matplotlib and ase; run scripts/install-deps.sh" >&2
exit 1
