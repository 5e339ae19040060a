#!/usr/bin/env bash
# Every config key the code names as a string ("fluid.theta" in cfg.real("fluid.theta"),
# in key lists, in overrides) must be a key of the schema (`sedonset keys`): a misspelt
# key then fails here, in a test, instead of as an out_of_range at run time.
# Literals that name files (onset.csv, study.json, …) are not keys.
# Usage: check_keys.sh SRC_DIR APPS_DIR SEDONSET_BINARY
set -euo pipefail
src=$1 apps=$2 bin=$3
sections='system|contact|grain|fluid|run|output|onset|study|physical'
used=$(grep -rhoE "\"($sections)\.[a-z_0-9]+\"" "$src" "$apps" --include=*.cpp --include=*.hpp |
  tr -d '"' | grep -vE '\.(csv|json|toml|xyz|png|svg|ckpt|txt|part)$' | sort -u)
known=$("$bin" keys | grep -oE '^\| `[a-z_]+\.[a-z_0-9]+`' | sed 's/^| `//; s/`$//' | sort -u)
unknown=$(comm -23 <(echo "$used") <(echo "$known"))
if [ -n "$unknown" ]; then
  echo "string literals that look like config keys but are not in the schema:" >&2
  for k in $unknown; do
    echo "  $k: $(grep -rlF "\"$k\"" "$src" "$apps" | tr '\n' ' ')" >&2
  done
  exit 1
fi
echo "$(echo "$used" | wc -l) key names in the code, every one in the schema"
