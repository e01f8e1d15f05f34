#!/usr/bin/env bash
# Compile check of the whole library, CLI, tests and benchmarks for Kokkos' CUDA backend (issue #9).
# Needs nvcc (no GPU): builds the CUDA Kokkos prefix with setup.sh --cuda, then builds liftoff
# with nvcc_wrapper into ${1:-build-cuda}. Running needs a GPU: see perf/gpu-check.sh.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bdir="${1:-$root/build-cuda}"
arch="${LIFTOFF_CUDA_ARCH:-sm_80}"
export PATH="$PATH:/usr/local/cuda/bin"
bash "$root/scripts/setup.sh" --cuda >/dev/null
prefix=$(bash "$root/scripts/setup.sh" --print-cuda-prefix)
wrapper="$(dirname "$(dirname "$prefix")")/liftoff/src/kokkos-3.4.1-cuda13/bin/nvcc_wrapper_liftoff"
[ -x "$wrapper" ] || wrapper="${LIFTOFF_CACHE:-$HOME/.cache/liftoff}/src/kokkos-3.4.1-cuda13/bin/nvcc_wrapper_liftoff"
export LIFTOFF_CUDA_ARCH="$arch"
cmake -S "$root" -B "$bdir" -DCMAKE_BUILD_TYPE=Release -DKokkos_ROOT="$prefix" \
  -DCMAKE_CXX_COMPILER="$wrapper" -DLIFTOFF_ENABLE_RENDER=OFF -DLIFTOFF_ENABLE_MPI=OFF "${@:2}" >"$bdir.configure.log" 2>&1 \
  || { cat "$bdir.configure.log"; exit 1; }
grep -E "Kokkos +:" "$bdir.configure.log" | sed 's/^-- //'
cmake --build "$bdir" -j"${LIFTOFF_JOBS:-$(nproc)}"
echo "CUDA compile check ($arch): OK"
