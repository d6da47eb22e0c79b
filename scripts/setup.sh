#!/usr/bin/env bash
# Installs the Debian packages Ridgeline needs, skipping what is already there.
# Idempotent; runs as root with no prompt (or through sudo when not root).
set -euo pipefail
packages=(cmake ninja-build g++ git
          libbullet-dev liboctomap-dev libtbb-dev nlohmann-json3-dev libeigen3-dev
          libgtest-dev libgmock-dev libbenchmark-dev
          libgdal-dev libpng-dev)
missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
