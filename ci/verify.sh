#!/usr/bin/env bash
# The verification suite: installs missing packages, builds Release, runs the verification
# cases (label fast by default; --full adds the slow studies) and renders report/REPORT.md with
# its plots from the results the cases wrote. --coupling NAME runs the coupled cases (ctest label
# coupled) for the one coupling scheme NAME (coupling.scheme of a scene: bounce_back_non_shell,
# galilean_invariant, psm, ladd_shell): the cases read it from LBDEM_COUPLING_SCHEME (coupling_schemes,
# cylinder_dfg, settling).
# For CI pipelines it also writes report/results.json (every figure of every case, see
# ci/report.py) and report/junit.xml (ctest --output-junit, one testcase per ctest test). It exits
# non-zero when a ctest test fails or when a checked (non-informative) figure fails, even if
# every ctest test passed.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
labels="fast"
scheme=""
while [ $# -gt 0 ]; do
  case "$1" in
    --full) labels="fast|slow" ;;
    --coupling)
      [ $# -ge 2 ] || { echo "--coupling needs a scheme name" >&2; exit 2; }
      scheme="$2"; shift ;;
    --coupling=*) scheme="${1#--coupling=}" ;;
    -h|--help) echo "usage: ci/verify.sh [--full] [--coupling NAME]"; exit 0 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
# One coupling scheme: only the coupled cases, each running its per-scheme tests for it.
if [ -n "$scheme" ]; then
  export LBDEM_COUPLING_SCHEME="$scheme"
  labels="coupled"
fi
"$root/ci/build.sh" || exit 1
py="$("$root/ci/python.sh")" || exit 1
cd "$root/build"
rm -rf results && mkdir -p results
# ctest runs two cases at a time on the two cores: each case gets one OpenMP thread unless it
# asks for more itself (the thread-equivalence tests), and idle threads sleep instead of
# spinning so that oversubscription does not stall the run.
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
mkdir -p "$root/report"
# --output-junit is relative to the build directory unless absolute.
ctest -L "$labels" --output-on-failure -j "${LBDEM_CTEST_JOBS:-2}" -O ctest.log \
  --output-junit "$root/report/junit.xml"
status=$?
"$py" "$root/verification/accuracy_cost/committed.py" "$root/build/results"  # slow study not run: its committed table
"$py" "$root/ci/report.py" --results "$root/build/results" --out "$root/report" \
  --labels "$labels" --ctest-log "$root/build/ctest.log" || status=1
echo "report: $root/report/REPORT.md, $root/report/results.json, $root/report/junit.xml"
exit $status
