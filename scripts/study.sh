#!/usr/bin/env bash
# The paper's parameter study (Hu & Bogy 1996, Figs 6-23) on the nutcracker-like slider:
# six quasi-static TOV sweeps with `liftoff sweep`, their tables in $OUT/<name>/sweep.{csv,json}
# and plots copied to docs/images/study_<name>.png (docs/study.md shows them), then a Monte Carlo
# tolerance study of crown and camber.
#   scripts/study.sh [GRID] [JOBS] [OUT]   (defaults: 129, 2, study-out; LIFTOFF=path/to/liftoff)
# A killed run resumes: rerunning skips the finished points of each sweep.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
grid="${1:-129}"
jobs="${2:-2}"
out="${3:-$root/study-out}"
lo="${LIFTOFF:-${LIFTOFF_BUILD_DIR:-$root/build}/apps/liftoff}"
case_file="$root/examples/nutcracker.toml"
images="$root/docs/images"
mkdir -p "$out" "$images"
declare -a sweeps=(
  "crown crown_nm=0:30:5"
  "camber camber_nm=5:25:5"
  "twist twist_nm=-10:10:5"
  "taper taper_angle_rad=0.005:0.03:0.005"   # taper length stays 200 um (a separate field)
  "sigma sigma_nm=2:6:1"
  "friction friction_coefficient=0.1:0.5:0.1"
)
for s in "${sweeps[@]}"; do
  name="${s%% *}"
  set_spec="${s#* }"
  echo "[study] $name: --set $set_spec at ${grid}x${grid}, $jobs jobs"
  "$lo" sweep "$case_file" --set "$set_spec" --nx "$grid" --ny "$grid" --jobs "$jobs" -o "$out/$name"
  cp "$out/$name/sweep.png" "$images/study_$name.png"
done
# Tolerance study: crown and camber spread around the design (40 samples at 65 x 65).
echo "[study] Monte Carlo: 40 samples, crown normal(15,2), camber uniform(5,15), seed 7, 65x65"
"$lo" sweep "$case_file" --monte-carlo 40 --vary 'crown_nm=normal(15,2)' --vary 'camber_nm=uniform(5,15)' \
  --seed 7 --nx 65 --ny 65 --jobs "$jobs" -o "$out/monte-carlo"
cp "$out/monte-carlo/monte_carlo.png" "$images/study_monte_carlo.png"
# Start-up histories for two values of each parameter (the paper's Figs 8, 11, 14, 17, 20, 23):
# hybrid take-off runs, 1 ms dynamic start-up, on a coarser grid (a dynamic point costs ~50x a
# quasi-static one). DYNAMIC=0 skips them.
if [ "${DYNAMIC:-1}" != "0" ]; then
  dgrid="${DYNAMIC_GRID:-49}"
  declare -a pairs=(
    "crown crown_nm=5,25"
    "camber camber_nm=5,25"
    "twist twist_nm=-10,10"
    "taper taper_angle_rad=0.005,0.03"
    "sigma sigma_nm=2,6"
    "friction friction_coefficient=0.1,0.5"
  )
  for s in "${pairs[@]}"; do
    name="${s%% *}"
    set_spec="${s#* }"
    echo "[study] start-up $name: --set $set_spec --dynamic at ${dgrid}x${dgrid}"
    "$lo" sweep "$case_file" --set "$set_spec" --dynamic --startup-ms 1 --nx "$dgrid" --ny "$dgrid" \
      --jobs "$jobs" -o "$out/startup-$name"
    cp "$out/startup-$name/startup.png" "$images/study_startup_$name.png"
  done
fi
echo "[study] tables in $out/*/sweep.csv, plots in $images/study_*.png"
