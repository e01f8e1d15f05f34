#!/usr/bin/env bash
# perf/gpu-check.sh [OUT_DIR] — the GPU check of issue #9, for a machine with an NVIDIA GPU.
#  1. builds the OpenMP variant (build-gpucheck-omp) and the CUDA variant (build-gpucheck-cuda, via
#     scripts/cuda-check.sh) with all cores;
#  2. runs the CUDA build's unit tests (ctest -L unit) on the GPU;
#  3. runs the Reynolds (steady pico solve), contact (table kernel) and take-off (start-up steps)
#     benchmarks at 257^2, 513^2, 1025^2 and 2049^2 on the GPU and on 2 OpenMP threads;
#  4. prints one table: OpenMP 2-thread time, GPU time, ratio, and the relative difference of
#     the answers (air force of the Reynolds solve, contact force).
# Everything it prints is also kept in OUT_DIR (default gpu-check-out/).
#
# Offline machines (no package mirror): the Kokkos sources must already be in the setup cache.
# Point LIFTOFF_CACHE at a carried folder whose src/ holds them (kokkos-3.4.1 and/or
# kokkos-3.4.1-cuda13); setup.sh then builds the OpenMP and CUDA prefixes from them without apt.
# setup.sh installs only what is missing, so a machine that has the Debian packages (Eigen, CLI11,
# toml++, ...) needs no mirror.
# Time budget: 8 minutes of GPU-machine time with 16 cores; each run has its own timeout.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/gpu-check-out}"
mkdir -p "$out"
jobs="${LIFTOFF_JOBS:-$(nproc)}"
sizes="${GPU_CHECK_SIZES:-257,513,1025,2049}"
log() { echo "[gpu-check] $*" | tee -a "$out/summary.txt"; }
: >"$out/summary.txt"

command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader \
  | sed 's/^/[gpu-check] GPU: /' | tee -a "$out/summary.txt" || log "nvidia-smi not found: is there a GPU?"
export PATH="$PATH:/usr/local/cuda/bin"
command -v nvcc >/dev/null || { log "nvcc not found"; exit 1; }

# 1. builds (OpenMP first: the CUDA build reuses nothing of it, but a failure there is cheaper)
t0=$(date +%s)
omp="$root/build-gpucheck-omp"
cuda="$root/build-gpucheck-cuda"
bash "$root/scripts/setup.sh" >"$out/setup.log" 2>&1 || { log "setup.sh failed (see $out/setup.log)"; exit 1; }
cmake -S "$root" -B "$omp" -DCMAKE_BUILD_TYPE=Release -DLIFTOFF_ENABLE_RENDER=OFF -DLIFTOFF_ENABLE_MPI=OFF \
  >"$out/omp-configure.log" 2>&1 || { log "OpenMP configure failed (see $out/omp-configure.log)"; exit 1; }
cmake --build "$omp" -j"$jobs" --target perf_reynolds perf_contact perf_takeoff >"$out/omp-build.log" 2>&1 \
  || { log "OpenMP build failed (see $out/omp-build.log)"; exit 1; }
log "OpenMP build: $(( $(date +%s) - t0 )) s"
t1=$(date +%s)
LIFTOFF_JOBS="$jobs" bash "$root/scripts/cuda-check.sh" "$cuda" >"$out/cuda-build.log" 2>&1 \
  || { log "CUDA build failed (see $out/cuda-build.log)"; exit 1; }
log "CUDA build (library, CLI, tests, benchmarks): $(( $(date +%s) - t1 )) s"

# 2. unit tests on the GPU
t2=$(date +%s)
(cd "$cuda" && timeout 300 ctest -L unit -j4 --timeout 240 >"$out/cuda-ctest.log" 2>&1)
rc=$?
log "CUDA unit tests: exit $rc, $(grep -E 'tests passed|tests failed' "$out/cuda-ctest.log" | tail -1) ($(( $(date +%s) - t2 )) s)"

# 3. benchmarks: the same command on both builds (OpenMP: 2 threads)
run_both() {  # name, timeout, args...
  local name="$1" limit="$2"; shift 2
  OMP_NUM_THREADS=2 OMP_PROC_BIND=false timeout "$limit" "$omp/perf/$name" "$@" >"$out/$name.omp.txt" 2>&1 \
    || log "$name (OpenMP) exit $?"
  timeout "$limit" "$cuda/perf/$name" "$@" >"$out/$name.cuda.txt" 2>&1 || log "$name (CUDA) exit $?"
}
run_both perf_reynolds 240 --threads 2 --sizes "$sizes" --eigen-max 0 --relax-max-sweeps 1
run_both perf_contact 120 --sizes "$sizes"
run_both perf_takeoff 180 --threads 2 --grids "$sizes" --steps 20

# 4. the table
python3 - "$out" <<'PY' | tee -a "$out/summary.txt"
import re, sys, os
out = sys.argv[1]
def read(name, kind):
    p = os.path.join(out, f"{name}.{kind}.txt")
    return open(p).read() if os.path.exists(p) else ""
rows = []
# Reynolds: "steady N^2 multigrid: T s ..." and "steady N^2 air force F N ..." lines
pat = re.compile(r"steady (\d+)\^2 multigrid: ([0-9.eE+-]+) s")
paf = re.compile(r"steady (\d+)\^2 air force ([0-9.eE+-]+) N")
def reyn(text):
    f = {int(m.group(1)): float(m.group(2)) for m in paf.finditer(text)}
    return {int(m.group(1)): (float(m.group(2)), f.get(int(m.group(1)), float("nan"))) for m in pat.finditer(text)}
a, b = reyn(read("perf_reynolds", "omp")), reyn(read("perf_reynolds", "cuda"))
for n in sorted(set(a) | set(b)):
    ta, fa = a.get(n, (float("nan"),) * 2)
    tb, fb = b.get(n, (float("nan"),) * 2)
    rows.append(("steady Reynolds (pico)", n, ta, tb, abs(fb / fa - 1) if fa == fa and fb == fb and fa else float("nan")))
# Contact: "  N^2 all-in-table (...) cells/s: table+reduce X (T ms)" and "table force F N"
pc = re.compile(r"^\s+(\d+)\^2 all-in-table .*?table\+reduce [0-9.eE+-]+ \(([0-9.eE+-]+) ms\)", re.M)
pf = re.compile(r"n = (\d+): table force ([0-9.eE+-]+) N")
def cont(text):
    t = {}
    for m in pc.finditer(text):
        t.setdefault(int(m.group(1)), float(m.group(2)) * 1e-3)
    f = {}
    for m in pf.finditer(text):
        f.setdefault(int(m.group(1)), float(m.group(2)))
    return t, f
(ta_, fa_), (tb_, fb_) = cont(read("perf_contact", "omp")), cont(read("perf_contact", "cuda"))
for n in sorted(set(ta_) | set(tb_)):
    fa, fb = fa_.get(n, float("nan")), fb_.get(n, float("nan"))
    rows.append(("contact table+reduce", n, ta_.get(n, float("nan")), tb_.get(n, float("nan")),
                 abs(fb / fa - 1) if fa == fa and fb == fb and fa else float("nan")))
# Take-off: "  NxN   ms/step ..." lines
pt = re.compile(r"^\s*(\d+)x(\d+)\s+([0-9.]+)\s", re.M)
def tk(text):
    return {int(m.group(1)): float(m.group(3)) * 1e-3 for m in pt.finditer(text)}
a, b = tk(read("perf_takeoff", "omp")), tk(read("perf_takeoff", "cuda"))
for n in sorted(set(a) | set(b)):
    rows.append(("take-off start-up step", n, a.get(n, float("nan")), b.get(n, float("nan")), float("nan")))
print(f"{'benchmark':26s} {'n^2':>6s} {'OpenMP x2 (s)':>14s} {'GPU (s)':>12s} {'speed-up':>9s} {'rel. diff':>10s}")
for name, n, ta, tb, d in rows:
    sp = ta / tb if tb == tb and tb > 0 else float("nan")
    print(f"{name:26s} {n:6d} {ta:14.4g} {tb:12.4g} {sp:9.2f} {d:10.2e}")
print("goal (issue #9): the 1025^2 steady Reynolds solve >= 10x faster on the GPU, same answer within 1e-6")
PY
log "total $(( $(date +%s) - t0 )) s; outputs in $out"
