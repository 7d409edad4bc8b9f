#!/usr/bin/env bash
# The quick check: installs missing packages, builds Release, runs `ctest -L fast`.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/ci/build.sh"
cd "$root/build"
rm -rf results && mkdir -p results
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-2}"
ctest -L fast --output-on-failure -j "${LBDEM_CTEST_JOBS:-2}" "$@"
