#!/usr/bin/env bash
# Makes a CUDA-13-compatible copy of Debian's Kokkos 3.4.1 source (issue #9):
#   1. Kokkos_Half.hpp: skip Cuda/Kokkos_Cuda_Half.hpp (its __half conversions do not compile with
#      CUDA 13); Kokkos then uses its float fallback for half_t (liftoff does not use half).
#   2. Kokkos_CudaSpace.cpp: cudaMemPrefetchAsync has a new signature in CUDA 13 (a
#      cudaMemLocation and flags); adapt the managed-memory prefetch hint.
#   3. bin/nvcc_wrapper defaults to sm_35, which CUDA 13 refuses: write nvcc_wrapper_liftoff
#      whose default is ${LIFTOFF_CUDA_ARCH:-sm_80}.
# Usage: kokkos-cuda-patch.sh SRC DST   (DST is replaced)
set -euo pipefail
src="$1"; dst="$2"
rm -rf "$dst"; cp -a "$src" "$dst"
half="$dst/core/src/Kokkos_Half.hpp"
grep -q '^#include <Cuda/Kokkos_Cuda_Half.hpp>' "$half"
sed -i 's|^#include <Cuda/Kokkos_Cuda_Half.hpp>|// liftoff: Cuda half support skipped for CUDA 13 (float fallback)|' "$half"
space="$dst/core/src/Cuda/Kokkos_CudaSpace.cpp"
grep -q 'cudaMemPrefetchAsync(ptr, bytes, space.cuda_device(),' "$space"
perl -0pi -e 's|CUDA_SAFE_CALL\(cudaMemPrefetchAsync\(ptr, bytes, space.cuda_device\(\),\s*space.cuda_stream\(\)\)\);|#if CUDA_VERSION >= 13000\n    cudaMemLocation liftoff_loc{};\n    liftoff_loc.type = cudaMemLocationTypeDevice;\n    liftoff_loc.id   = space.cuda_device();\n    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, liftoff_loc, 0, space.cuda_stream()));\n#else\n    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, space.cuda_device(), space.cuda_stream()));\n#endif|' "$space"
grep -q 'liftoff_loc' "$space"
wrap="$dst/bin/nvcc_wrapper_liftoff"
sed 's|^default_arch="sm_35"|default_arch="${LIFTOFF_CUDA_ARCH:-sm_80}"|' "$dst/bin/nvcc_wrapper" > "$wrap"
grep -q 'LIFTOFF_CUDA_ARCH' "$wrap"
chmod +x "$wrap"
echo "patched Kokkos source for CUDA 13 in $dst"
