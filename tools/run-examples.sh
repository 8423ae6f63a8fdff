#!/usr/bin/env bash
# Flies every scenario in examples/ with the given castaway and writes each one's outputs to
# OUTDIR/<example>/, for comparing builds with tools/compare-summaries.py.
# Usage: tools/run-examples.sh OUTDIR [CASTAWAY]   (CASTAWAY defaults to build/castaway)
set -euo pipefail
out=${1:?usage: tools/run-examples.sh OUTDIR [CASTAWAY]}
cli=$(realpath "${2:-build/castaway}")
mkdir -p "$out"
out=$(realpath "$out")
# From the repository root, so that each summary names its scenario as examples/<file>.
cd "$(dirname "$0")/.."
for scenario in examples/*.yaml; do
  name=$(basename "$scenario" .yaml)
  echo "$name" >&2
  "$cli" run "$scenario" --out "$out/$name" --quiet --force
done
