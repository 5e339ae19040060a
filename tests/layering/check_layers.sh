#!/usr/bin/env bash
# The layering of docs/ARCHITECTURE.md, checked on the sources: each folder of src/ may
# include only its own headers and those of the layers it is allowed to use. A new
# include that breaks it (a cycle such as core ↔ fluid) fails this test.
set -euo pipefail
src=${1:?usage: check_layers.sh SRC_DIR}
declare -A allowed=(
  [fluid]="fluid"
  [core]="core fluid"
  [protocol]="protocol core fluid"
  [io]="io protocol core fluid"
  [run]="run io protocol core fluid"
  [analysis]="analysis core fluid"
  [study]="study run io analysis protocol core fluid"
)
status=0
for dir in "$src"/*/; do
  layer=$(basename "$dir")
  [ -n "${allowed[$layer]:-}" ] || { echo "layering: src/$layer has no row here (and none in docs/ARCHITECTURE.md?)"; status=1; }
done
for layer in "${!allowed[@]}"; do
  while IFS= read -r line; do
    file=${line%%:*}
    used=$(echo "$line" | sed -E 's/.*#include "([a-z_]+)\/.*/\1/')
    if ! [[ " ${allowed[$layer]} " == *" $used "* ]]; then
      echo "layering: $file includes $used/ (src/$layer may use: ${allowed[$layer]})"
      status=1
    fi
  done < <(grep -H '#include "[a-z_]*/' "$src/$layer"/*.?pp || true)
done
[ "$status" = 0 ] && echo "layering holds: $(ls "$src" | tr '\n' ' ')"
exit "$status"
