#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the packages, builds, and
# runs the demonstration on the bundled default robot.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
vdt=./build/apps/vdt/vdt
echo "== forward kinematics of the zero pose (tool length 110 mm)"
"$vdt" fk 0 0 0 0 0
echo "== inverse kinematics of a pose in front of the robot, hand pointing down"
"$vdt" ik 250 250 60 -90 0
echo "== a pose beyond reach (exit code 3 and the reason)"
"$vdt" ik 0 650 300 0 0 || echo "(exit code $?)"
