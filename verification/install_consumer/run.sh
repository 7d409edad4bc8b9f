#!/usr/bin/env bash
# install_consumer: installs the lbdem build BUILD into WORK/prefix, configures and builds the
# project CONSUMER against that prefix only, runs it on CONSUMER/channel.json and checks the
# printed lattice parameters against the values the scene implies:
#   δx = 1 mm / 32 = 3.125e-5 m, δt = (τ − ½) δx² / (3ν) = 0.1 · δx² / ν = 9.765625e-5 s.
# usage: run.sh BUILD WORK CONSUMER CXX CMAKE [CXX_FLAGS]
# CXX_FLAGS: the build's own CMAKE_CXX_FLAGS, so that a consumer of an instrumented build (the
# asan-ubsan preset, ci/sanitize.sh) compiles and links with the same sanitizer runtime; without
# them the installed static library's __asan_*/__ubsan_* references are undefined at link.
set -euo pipefail
build="$1" work="$2" consumer="$3" cxx="$4" cmake="$5" cxx_flags="${6:-}"
rm -rf "$work" && mkdir -p "$work"
t0=$(date +%s.%N)
"$cmake" --install "$build" --prefix "$work/prefix" >"$work/install.log"
for f in bin/lbdem include/lbdem/scene/scene.hpp; do
  [ -e "$work/prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
config="$(find "$work/prefix" -name lbdemConfig.cmake | head -1)"
[ -n "$config" ] || { echo "FAIL: no lbdemConfig.cmake installed"; exit 1; }
# Only the prefix on the search path, so the consumer cannot pick up the build tree.
"$cmake" -S "$consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON >"$work/configure.log" \
  || { cat "$work/configure.log"; echo "FAIL: find_package(lbdem) against the prefix"; exit 1; }
"$cmake" --build "$work/build" >"$work/build.log" 2>&1 || { cat "$work/build.log"; echo "FAIL: consumer build"; exit 1; }
out="$("$work/build/consumer" "$consumer/channel.json")"
echo "$out"
"$work/prefix/bin/lbdem" --version
fail=0
expect() {  # name value relative-tolerance
  local got
  got="$(awk -v k="$1" '$1 == k {print $2}' <<<"$out")"
  if awk -v g="$got" -v r="$2" -v t="$3" 'BEGIN {d = g - r; if (d < 0) d = -d; exit !(g != "" && d <= t * (r < 0 ? -r : r))}'; then
    echo "ok   $1 = $got (expected $2)"
  else
    echo "FAIL $1 = '$got' (expected $2 within $3 relative)"; fail=1
  fi
}
expect nx 32 0
expect ny 32 0
expect tau 0.8 1e-14
expect dx 3.125e-5 1e-14
expect dt 9.765625e-5 1e-12
echo "install + configure + build + run: $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}') s"
rm -rf "$work/build" "$work/prefix"
exit $fail
