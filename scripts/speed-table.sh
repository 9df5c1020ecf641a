#!/usr/bin/env bash
# The speed table of docs/speed.md, rerun: writes the seeded instances of every family with
# `pickmilp bench` (seed 1), then solves each instance alone, one at a time, in the default mode
# (Hard, fast exact mode, HiGHS one thread) and writes one CSV row per solve.
#
# usage: scripts/speed-table.sh PICKMILP OUT_DIR [SOLVER [ONLY]]
#   PICKMILP  the release binary (cargo build --release -p pickmilp-cli: target/release/pickmilp)
#   SOLVER    highs (default) or microlp
#   ONLY      solve only the instances whose names match this extended regex (grep -E), say
#             '^(d2-i00[0-9]|d3-i00[0-4]|g2-d2-i00[0-4])-' for microlp's table
# Medians per family: see the end of this script's output (or OUT_DIR/times.csv).
set -euo pipefail
bin=${1:?usage: speed-table.sh PICKMILP OUT_DIR [SOLVER]}
out=${2:?usage: speed-table.sh PICKMILP OUT_DIR [SOLVER]}
solver=${3:-highs}
only=${4:-}
mkdir -p "$out/instances"

# family: deliveries, instances, grippers, N_stp per delivery
families=(
  "2 20 1 15" "3 10 1 15" "4 10 1 15" "5 5 1 15" "6 3 1 15"
  "2 10 2 10" "3 5 2 10" "4 3 2 10"
)
for f in "${families[@]}"; do
  read -r d n g s <<<"$f"
  # The bench writes each instance's scene before it solves; a tiny limit keeps that quick.
  "$bin" bench --deliveries "$d" --instances "$n" --grippers "$g" --steps-per-delivery "$s" \
    --seed 1 --models hard --variants fixed --time-limit 0.01 --out "$out/gen-$d-$g" >/dev/null 2>&1
  cp "$out/gen-$d-$g"/instances/*.json "$out/instances/"
done

csv="$out/times.csv"
echo "instance,status,seconds,completion,objective" >"$csv"
for scene in "$out"/instances/*.json; do
  name=$(basename "$scene" .json)
  if [ -n "$only" ] && ! grep -qE "$only" <<<"$name"; then continue; fi
  case $name in d6*) limit=120 ;; *) limit=60 ;; esac
  # Exit 0 (a verified plan) and 4 (none within the limit) are measurements; anything else
  # (invalid input, "infeasible" for an instance that has plans, a refused plan, a backend
  # failure) is a failure of the table, not a row of it.
  code=0
  log=$("$bin" solve "$scene" --solver "$solver" --time-limit "$limit" --threads 1 --out /dev/null 2>&1) || code=$?
  status=$(grep -o "status [a-z_]*" <<<"$log" | head -1 | cut -d' ' -f2)
  if { [ "$code" != 0 ] && [ "$code" != 4 ]; } || [ -z "$status" ]; then
    echo "speed-table: $name: pickmilp solve exited $code:" >&2
    echo "$log" >&2
    exit 1
  fi
  secs=$(grep -o "solve [0-9.]* s" <<<"$log" | head -1 | cut -d' ' -f2)
  completion=$(grep -o "([0-9]* of" <<<"$log" | head -1 | tr -d '(' | cut -d' ' -f1)
  objective=$(grep -o "objective [0-9.]*" <<<"$log" | head -1 | cut -d' ' -f2)
  echo "$name,$status,$secs,$completion,$objective" | tee -a "$csv"
done

# Medians per family (instance names without their index).
awk -F, 'NR > 1 && $3 != "" {
  fam = $1; sub(/-i[0-9]+.*/, "", fam)
  n[fam]++; t[fam, n[fam]] = $3; if ($2 == "optimal") opt[fam]++
}
END {
  for (f in n) {
    m = n[f]
    for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (t[f, j] < t[f, i]) { x = t[f, i]; t[f, i] = t[f, j]; t[f, j] = x }
    med = (m % 2) ? t[f, (m + 1) / 2] : (t[f, m / 2] + t[f, m / 2 + 1]) / 2
    printf "%s: %d solves, %d optimal, median %.3f s, max %.3f s\n", f, m, opt[f] + 0, med, t[f, m]
  }
}' "$csv" | sort
