#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the packages, builds,
# runs the paper's three experiments end to end (virtual operator, teaching,
# refinement, verification, MOVEMASTER export, storyboard pictures; experiment
# 2 with the by-eye sweep), and the
# bundled default scene's teach / refine / verify / export cycle. Results go to
# out/ (or the directory given as $1).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
vdt=./build/apps/vdt/vdt
out="${1:-out}"
mkdir -p "$out"
status=0
for n in 1 2 3; do
  echo "== experiment $n (10 trials): $out/experiment$n/"
  # Experiment 2 also sweeps the operator's judgement error and stopping-short
  # bias (24 settings x 2 conditions x 10 trials; sweep.png).
  extra=()
  if [ "$n" = 2 ]; then extra=(--sweep); fi
  "$vdt" experiment "$n" "${extra[@]}" --out "$out/experiment$n" >/dev/null || status=1
  cat "$out/experiment$n/summary.md"
  echo
done
echo "== the default scene: teach from its recorded trace, refine, verify, export"
"$vdt" teach --scene scenes/pick_and_place.json --input scenes/pick_and_place.trace.jsonl \
  --out "$out/program.json" --quiet >"$out/teach-summary.json"
"$vdt" refine "$out/program.json" -o "$out/refined.json"
"$vdt" verify "$out/refined.json" --report "$out/verify.json" >/dev/null && echo "verify: ok"
"$vdt" export "$out/refined.json" --format movemaster -o "$out/program.txt"
"$vdt" render --scene scenes/pick_and_place.json -o "$out/pick_and_place.png" >/dev/null
echo
echo "results: $out/experimentN/summary.md (with the storyboard story_*.png), $out/experimentN/trialK/"
echo "(trace, programs, verification report, MOVEMASTER program), and $out/program.txt for the default scene"
exit $status
