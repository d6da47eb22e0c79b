#!/usr/bin/env bash
# Installs the Debian packages Ridgeline needs, skipping what is already there.
# Idempotent; runs as root with no prompt (or through sudo when not root).
set -euo pipefail
packages=(cmake ninja-build g++ git
          libbullet-dev liboctomap-dev libtbb-dev nlohmann-json3-dev libeigen3-dev
          libgtest-dev libgmock-dev libbenchmark-dev
          python3-jsonschema libboost-math-dev chromium
          libgdal-dev libpng-dev
          gdal-bin)  # gdal_translate, for scripts/make-example-terrain.py
# OpenTURNS 1.20: the reference implementation in the estimator tests
# (tests/results/openturns_reference_test.cc).
packages+=(libopenturns-dev)
# Checks (docs/reliability.md): clang 14 with libFuzzer and the sanitizer
# runtimes, clang-tidy, clang-format, cppcheck; dpkg-source (dpkg-dev) unpacks Debian's
# onetbb source package for the TSan-instrumented TBB (scripts/build-tbb-tsan.sh).
packages+=(clang-14
           libclang-rt-14-dev
           clang-tidy-14
           clang-format-14
           cppcheck
           dpkg-dev)
# The report's charting libraries and browser-test driver come from npm;
# Debian's nodejs/npm only when no node is installed (nodesource's conflicts).
command -v npm > /dev/null 2>&1 || packages+=(nodejs npm)
missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
else
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# npm packages pinned by lock files: results/report (vega, vega-lite,
# vega-embed inlined into report.html; playwright-core drives Debian's
# chromium), deploy/kubernetes (the Kubernetes schema validator) and tests/ulog
# (@foxglove/ulog, the independent ULog reader of the ULog round-trip test).
root_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
for npm_dir in results/report deploy/kubernetes tests/ulog; do
  if [ ! -f "$root_dir/$npm_dir/node_modules/.package-lock.json" ] || \
     [ "$root_dir/$npm_dir/package-lock.json" -nt "$root_dir/$npm_dir/node_modules/.package-lock.json" ]; then
    echo "setup: npm ci in $npm_dir"
    npm ci --prefix "$root_dir/$npm_dir" --no-audit --no-fund --loglevel=error
  else
    echo "setup: $npm_dir npm packages already installed"
  fi
done
