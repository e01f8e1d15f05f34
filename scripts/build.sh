#!/usr/bin/env bash
# Configure and build liftoff (Release) into ${LIFTOFF_BUILD_DIR:-build}. Used by run.sh and test.sh.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bdir="${LIFTOFF_BUILD_DIR:-$root/build}"
jobs="${LIFTOFF_JOBS:-$(nproc)}"
cmake -S "$root" -B "$bdir" -DCMAKE_BUILD_TYPE=Release "$@" >"$bdir.configure.log" 2>&1 \
  || { cat "$bdir.configure.log" >&2; exit 1; }
sed -n '/liftoff .* configuration/,/shared data/p' "$bdir.configure.log" | sed 's/^-- //'
cmake --build "$bdir" -j"$jobs"
