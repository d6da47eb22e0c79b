#!/usr/bin/env bash
# oneTBB built with ThreadSanitizer for the tsan preset (docs/reliability.md).
# Debian's libtbb12 is not instrumented, so TSan cannot see the happens-before
# edges of TBB's scheduler and reports false races in the TBB code inlined into
# our binaries. This builds the same TBB from Debian's own source package (the
# version of the installed libtbb-dev, Debian patches applied) with
# clang 14 -fsanitize=thread, the tbb library only (no tbbmalloc, no tbbbind,
# no tests), installed in build/tbb-tsan.
#
# Idempotent: skips when build/tbb-tsan holds a build of that version.
# apt uses a private sources file, list and cache directory under
# build/tbb-tsan-work, so the system's apt lists are neither read nor changed.
# Nothing downloaded leaves build/ (gitignored).
#   scripts/build-tbb-tsan.sh            JOBS=N sets the build jobs (default 1)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
jobs="${JOBS:-1}"
version="$(dpkg-query -W -f='${Version}' libtbb-dev)"
prefix="$root/build/tbb-tsan"
stamp="$prefix/built-from-onetbb-$version"
if [ -f "$stamp" ]; then
  echo "tbb-tsan: onetbb $version already built in build/tbb-tsan"
  exit 0
fi
start=$(date +%s)
work="$root/build/tbb-tsan-work"
rm -rf "$work" "$prefix"
mkdir -p "$work/apt/lists/partial" "$work/apt/cache/archives/partial" "$work/source"
# The system's sources with their deb entries turned into deb-src (same
# mirrors, suites and keyring); the .sources suffix tells apt the deb822 format.
system_sources=/etc/apt/sources.list.d/debian.sources
if [ ! -f "$system_sources" ]; then
  echo "tbb-tsan: $system_sources not found (Debian's deb822 sources are needed to fetch onetbb)" >&2
  exit 1
fi
sed 's/^Types: deb$/Types: deb-src/' "$system_sources" > "$work/apt/debian.sources"
apt_options=(-o "Dir::Etc::SourceList=$work/apt/debian.sources"
             -o Dir::Etc::SourceParts=/dev/null
             -o "Dir::State::Lists=$work/apt/lists"
             -o "Dir::Cache=$work/apt/cache"
             -o APT::Sandbox::User=root)
echo "tbb-tsan: fetching Debian source package onetbb $version"
apt-get -qq "${apt_options[@]}" update
(cd "$work/source" && apt-get -qq "${apt_options[@]}" source --download-only "onetbb=$version")
dsc="$work/source/onetbb_${version#*:}.dsc"
# apt checked the files against the signed Sources index; dpkg-source checks
# them against the .dsc and applies Debian's patches (its gpgv warning, no
# Debian maintainer keyring for the .dsc signature, goes to the log).
dpkg-source -x "$dsc" "$work/source/onetbb" > "$work/dpkg-source.log" 2>&1 \
  || { cat "$work/dpkg-source.log" >&2; exit 1; }
echo "tbb-tsan: building (clang 14, -fsanitize=thread, -j $jobs)"
cmake -S "$work/source/onetbb" -B "$work/build" -G Ninja \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS="-fno-omit-frame-pointer" \
  -DTBB_SANITIZE=thread \
  -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBB4PY_BUILD=OFF \
  -DTBBMALLOC_BUILD=OFF -DTBBMALLOC_PROXY_BUILD=OFF \
  -DTBB_DISABLE_HWLOC_AUTOMATIC_SEARCH=ON \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib \
  > "$work/configure.log"
cmake --build "$work/build" -j "$jobs"
cmake --install "$work/build" > "$work/install.log"
touch "$stamp"
echo "tbb-tsan: onetbb $version installed in build/tbb-tsan ($(( $(date +%s) - start )) s)"
