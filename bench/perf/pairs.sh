#!/bin/bash
# The loop that bench/perf/fixed_ab.sh and bench/perf/steady_ab.sh share (source it, do not run it):
#
#   alternate_pairs OLD NEW PAIRS RATIO UNIT MEASURE ARGS...
#
# PAIRS times: `MEASURE OLD ARGS...`, then `MEASURE NEW ARGS...` (MEASURE prints one
# number, in UNIT); prints both and their ratio, RATIO "old/new" (times) or "new/old"
# (rates), so that above 1 is faster; then the median ratio and its range. Needs $py, a
# Python 3 interpreter.

alternate_pairs() {
  local old=$1 new=$2 pairs=$3 ratio=$4 unit=$5 measure=$6
  shift 6
  local ratios=() a b r k
  for ((k = 1; k <= pairs; ++k)); do
    a=$("$measure" "$old" "$@")
    b=$("$measure" "$new" "$@")
    r=$(awk -v a="$a" -v b="$b" -v d="$ratio" 'BEGIN {printf "%.3f", d == "old/new" ? a / b : b / a}')
    ratios+=("$r")
    printf 'pair %d: old %.4g %s, new %.4g %s, %s %s\n' "$k" "$a" "$unit" "$b" "$unit" "$ratio" "$r"
  done
  "${py:?bench/perf/pairs.sh needs py, a Python 3}" -c "import statistics, sys
v = [float(x) for x in sys.argv[2:]]
print('median %s %.3f (min %.3f, max %.3f, %d pairs)' % (sys.argv[1], statistics.median(v), min(v), max(v), len(v)))" \
    "$ratio" "${ratios[@]}"
}
