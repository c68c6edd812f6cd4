#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the packages, builds, and
# teaches the bundled default scene (scenes/pick_and_place.json) from its
# recorded hand-sensor trace, then refines the taught program and exports it
# for the real robot. Results go to out/ (or the directory given as $1).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
vdt=./build/apps/vdt/vdt
out="${1:-out}"
mkdir -p "$out"
echo "== teach: the recorded trace through the teaching loop"
"$vdt" teach --scene scenes/pick_and_place.json --input scenes/pick_and_place.trace.jsonl \
  --out "$out/program.json" | tee "$out/teach-summary.json"
echo "== refine: remove redundant points (1 mm, 1 deg)"
"$vdt" refine "$out/program.json" -o "$out/refined.json"
echo "== export: MOVEMASTER drive-unit program"
"$vdt" export "$out/refined.json" --format movemaster -o "$out/program.txt"
echo "== kinematics: the zero pose, and a pose beyond reach (exit code 3 and the reason)"
"$vdt" fk 0 0 0 0 0
"$vdt" ik 0 650 300 0 0 || echo "(exit code $?)"
echo "results in $out/: program.json (taught), refined.json, program.txt (+ .meta.json)"
