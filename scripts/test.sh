#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, and run the whole test suite:
#  1. the Release build and every ctest test (unit, cli, perf at small sizes);
#  2. an ASan+UBSan build of the parser and geometry tests;
#  3. a short libFuzzer smoke run of the case readers (when clang is present);
#  4. the CUDA compile check of the library, CLI, tests and benchmarks (when nvcc is present;
#     no GPU needed: scripts/cuda-check.sh, docs/gpu.md).
# Set LIFTOFF_QUICK=1 to run step 1 only.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${LIFTOFF_JOBS:-$(nproc)}"
bash "$root/scripts/setup.sh"

echo "== [1/4] Release build and full ctest"
bash "$root/scripts/build.sh"
bdir="${LIFTOFF_BUILD_DIR:-$root/build}"
(cd "$bdir" && ctest --output-on-failure -j"$jobs" --timeout 900)
[ "${LIFTOFF_QUICK:-0}" = 1 ] && exit 0

echo "== [2/4] sanitizer build (ASan + UBSan): parser and geometry tests"
sdir="$root/build-sanitize"
san_targets=$(grep -ohE 'liftoff_add_test\((test_(case|cml|errors|grid|geometry)[a-z_0-9]*)' "$root/tests/CMakeLists.txt" | sed 's/.*(//' | sort -u)
LIFTOFF_BUILD_DIR="$sdir" cmake -S "$root" -B "$sdir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIFTOFF_SANITIZE=ON \
  -DLIFTOFF_ENABLE_PERF=OFF -DLIFTOFF_ENABLE_RENDER=OFF -DLIFTOFF_ENABLE_MPI=OFF >"$sdir.configure.log" 2>&1 \
  || { cat "$sdir.configure.log"; exit 1; }
cmake --build "$sdir" -j"$jobs" --target $san_targets
regex=$(echo $san_targets | tr ' ' '|')
(cd "$sdir" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j"$jobs" -R "^($regex)\$")

echo "== [3/4] fuzz smoke run"
if command -v clang++ >/dev/null && [ -f "$root/tests/fuzz/CMakeLists.txt" ]; then
  bash "$root/tests/fuzz/smoke.sh" "$root/build-fuzz" "${LIFTOFF_FUZZ_SECONDS:-20}"
else
  echo "skipped: clang++ or tests/fuzz not available"
fi
echo "== [4/4] CUDA compile check (Kokkos CUDA backend, sm_80)"
if command -v nvcc >/dev/null || [ -x /usr/local/cuda/bin/nvcc ]; then
  bash "$root/scripts/cuda-check.sh" "$root/build-cuda"
else
  echo "skipped: nvcc not found (install the CUDA toolkit to compile-check the GPU backend)"
fi
echo "== all test stages passed"
