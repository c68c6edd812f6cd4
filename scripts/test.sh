#!/usr/bin/env bash
# Runs the whole test suite on a fresh Debian 12 machine: installs the packages,
# builds, and runs every test with CTest. With --sanitize, builds into
# build-asan with AddressSanitizer and UndefinedBehaviorSanitizer instead, as a
# Debug build (assertions on) at -O1.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
if [ "${1:-}" = "--sanitize" ]; then
  export VDT_BUILD_DIR=build-asan VDT_BUILD_TYPE=Debug
  # With the long tests (the 300-seed differential test, label "long").
  ./scripts/build.sh -DVDT_SANITIZE=ON -DVDT_BUILD_BENCHMARKS=OFF -DVDT_LONG_TESTS=ON
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp"
else
  export VDT_BUILD_DIR=build
  ./scripts/build.sh
fi
ctest --test-dir "$VDT_BUILD_DIR" --output-on-failure -j "$(nproc)"
