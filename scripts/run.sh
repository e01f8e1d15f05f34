#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job on the bundled
# default slider: its geometry, the take-off (results, plots, snapshots) and the movie frames.
# Results go to ${1:-liftoff-out}.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/liftoff-out}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" >/dev/null
lo="${LIFTOFF_BUILD_DIR:-$root/build}/apps/liftoff"
case_file="$root/examples/nutcracker.toml"   # the bundled default slider
echo "[run] $lo geometry $case_file -o $out"
"$lo" geometry "$case_file" -o "$out"
echo "[run] $lo takeoff $case_file -o $out"
rc=0
"$lo" takeoff "$case_file" -o "$out" || rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -ne 3 ]; then
  echo "[run] the take-off run stopped (exit $rc); what it wrote so far is in $out" >&2
  exit "$rc"
fi
if "$lo" render --help >/dev/null 2>&1 && [ -f "$out/snapshots.json" ]; then
  echo "[run] $lo render $out -o $out/frames-png"
  "$lo" render "$out" -o "$out/frames-png" --size 960x540 || echo "[run] rendering failed (see above); the results are complete" >&2
fi
echo "[run] results in $out"
exit "$rc"
