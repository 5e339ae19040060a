#!/usr/bin/env bash
# Replaces the configuration table in docs/CONFIG.md with the output of `sedonset keys`
# (the schema in src/io/config_schema.cpp). Config.ConfigDocHoldsTheCurrentReferenceTable
# fails until this has been run after a schema change.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/sedonset}
table=$("$bin" keys)
python3 - "$table" <<'PY'
import sys
table = sys.argv[1].rstrip("\n").split("\n")
lines = open("docs/CONFIG.md", encoding="utf-8").read().split("\n")
start = lines.index("| key | unit | default | allowed | meaning |")
end = start
while end < len(lines) and lines[end].startswith("|"):
    end += 1
lines[start:end] = table
open("docs/CONFIG.md", "w", encoding="utf-8").write("\n".join(lines))
PY
