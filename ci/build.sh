#!/usr/bin/env bash
# Configures and builds Release in build/ (shared by test.sh, verify.sh and bench.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/ci/deps.sh"
jobs="${LBDEM_JOBS:-$(nproc)}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j "$jobs"
