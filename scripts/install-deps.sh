#!/usr/bin/env bash
# Installs the Debian 12 packages vdt needs to build, test and render. Idempotent:
# packages already present are left alone, and nothing is fetched outside apt.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libfcl-dev libccd-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  libglfw3-dev libimgui-dev libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
  libgbm-dev libstb-dev
  libspnav-dev python3
  libassimp-dev liburdfdom-dev libmujoco-dev
  xvfb xauth
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
