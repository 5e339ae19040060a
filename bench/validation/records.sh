# shellcheck shell=bash
# Shared by bench/validation/validation_maps.sh and bench/validation/validation_studies.sh (sourced, not run):
# keeping a study's CSV files in docs/data/validation and summing its runs' wall time.
record=docs/data/validation

# keep_record FILE NAME: copy FILE to $record/NAME, never leaving half a file.
keep_record() {
  mkdir -p "$record"
  cp "$1" "$record/$2.part" && mv "$record/$2.part" "$record/$2"
}

# core_seconds RUNS_CSV: the summed wall_seconds column of a runs.csv.
core_seconds() {
  awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) if ($k == "wall_seconds") c = k } NR > 1 { s += $c } END { printf "%.0f", s }' "$1"
}
