#!/usr/bin/env bash
# The quick check: installs missing packages, builds Release, runs `ctest -L fast`.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/ci/build.sh"
cd "$root/build"
rm -rf results && mkdir -p results
# ctest runs two cases at a time on the two cores: each case gets one OpenMP thread unless it
# asks for more itself (the thread-equivalence tests), and idle threads sleep instead of
# spinning so that oversubscription does not stall the run.
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
ctest -L fast --output-on-failure -j "${LBDEM_CTEST_JOBS:-2}" "$@"
