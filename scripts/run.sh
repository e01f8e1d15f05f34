#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job on the bundled
# default slider. Results go to ${1:-liftoff-out}.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/liftoff-out}"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" >/dev/null
lo="${LIFTOFF_BUILD_DIR:-$root/build}/apps/liftoff"
case_file="$root/examples/nutcracker.toml"   # the bundled default slider
echo "[run] $lo geometry $case_file -o $out"
"$lo" geometry "$case_file" -o "$out"
# Until the take-off driver (issue #6) lands: the steady flying attitude at the design speed.
echo "[run] $lo fly $case_file -o $out"
"$lo" fly "$case_file" -o "$out"
echo "[run] results in $out"
