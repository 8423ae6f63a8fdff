#!/usr/bin/env bash
# The variation table of docs/results.md ("Drifting target, 300 s"): the two drift examples with
# one value changed each (sed on copies in OUTDIR), flown, and P_300 of each printed.
# Usage: tools/drift-variations.sh OUTDIR [CASTAWAY]   (CASTAWAY defaults to build/castaway)
set -uo pipefail
out=${1:?usage: tools/drift-variations.sh OUTDIR [CASTAWAY]}
cli=$(realpath "${2:-build/castaway}")
mkdir -p "$out"
out=$(realpath "$out")
cd "$(dirname "$0")/.."
pod() {
  [ -f "$1/summary.json" ] || { echo "-"; return; }
  /usr/bin/python3 -c "import json, sys; print('%.4f' % json.load(open(sys.argv[1]))['result']['final_cumulative_pod'])" \
    "$1/summary.json"
}
# row NAME SED: both examples with SED applied (greedy only where SED applies to it: a planner key of
# the receding horizon makes the greedy copy invalid, and its value is that of the row "none").
row() {
  local name=$1 edit=$2
  sed -e "$edit" examples/paper-drift-greedy.yaml >"$out/$name-greedy.yaml"
  sed -e "$edit" examples/paper-drift-receding.yaml >"$out/$name-receding.yaml"
  "$cli" run "$out/$name-greedy.yaml" --out "$out/$name-greedy" --quiet --force >/dev/null 2>&1
  "$cli" run "$out/$name-receding.yaml" --out "$out/$name-receding" --quiet --force >/dev/null 2>&1 ||
    echo "$name: the receding run failed" >&2
  echo "$name greedy $(pod "$out/$name-greedy") receding $(pod "$out/$name-receding")"
}
mttd='s/^planner:/planner:\n  objective: mean_time_to_detection/'
row none 's/^$//'
for d in 0 45 135 180 225 270 315; do row "towards$d" "s/drift_towards_deg: 90/drift_towards_deg: $d/"; done
for sd in 3 7 15 20 22.5; do row "sd$sd" "s/direction_sd_deg: 10 /direction_sd_deg: $sd /"; done
for seed in 2 3 4 5 6 7 8; do row "seed$seed" "s/seed: 1 /seed: $seed /"; done
for seed in 1 2 3 4 5 6 7 8; do row "mttd-seed$seed" "s/seed: 1 /seed: $seed /;$mttd"; done
for d in 0 45 135 180 225 270 315; do row "mttd-towards$d" "s/drift_towards_deg: 90/drift_towards_deg: $d/;$mttd"; done
row evaluations1000 's/max_evaluations: [0-9]* /max_evaluations: 1000 /'
row exact-rollouts 's/planning_cell_factor: 2 /planning_cell_factor: 1 /;s/^planner:/planner:\n  planning_threshold: 0/'
row horizon4x10 's/parameters: 3 /parameters: 4 /'
row horizon6x10 's/parameters: 3 /parameters: 6 /'
row horizon3x20 's/steps_per_parameter: 10 /steps_per_parameter: 20 /'
row leeway1.2 's/leeway: 1.0 /leeway: 1.2 /'
