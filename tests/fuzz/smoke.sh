#!/usr/bin/env bash
# Short libFuzzer smoke run of both case readers (CI). Usage: smoke.sh BUILD_DIR SECONDS
# Builds the library and the fuzz targets with clang (coverage + ASan) into BUILD_DIR.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bdir="$1"; secs="${2:-20}"
CXX=clang++ CC=clang cmake -S "$root" -B "$bdir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIFTOFF_FUZZ=ON \
  -DLIFTOFF_ENABLE_TESTS=OFF -DLIFTOFF_ENABLE_PERF=OFF -DLIFTOFF_ENABLE_RENDER=OFF \
  -DLIFTOFF_ENABLE_MPI=OFF >"$bdir.configure.log" 2>&1 || { cat "$bdir.configure.log"; exit 1; }
cmake --build "$bdir" -j"${LIFTOFF_JOBS:-$(nproc)}" --target fuzz_cml fuzz_toml
c1="$bdir/corpus-cml"; c2="$bdir/corpus-toml"
mkdir -p "$c1" "$c2"
cp "$root/examples/own-cml/rail.dat" "$c1/rail"
cp "$root/examples/own-cml/run.dat" "$c1/run"
{ cat "$root/examples/own-cml/run.dat"; printf '\0'; cat "$root/examples/own-cml/rail.dat"; } > "$c1/pair"
cp "$root"/examples/*.toml "$c2/"
export OMP_PROC_BIND=false
for t in cml toml; do
  corpus="$bdir/corpus-$t"
  echo "fuzz_$t: ${secs} s"
  "$bdir/tests/fuzz/fuzz_$t" -max_total_time="$secs" -max_len=20000 "$corpus" 2>"$bdir/fuzz_$t.log" \
    || { tail -40 "$bdir/fuzz_$t.log"; echo "fuzz_$t found a crash (see $bdir/fuzz_$t.log)"; exit 1; }
  grep -E "^Done [0-9]+ runs" "$bdir/fuzz_$t.log" || tail -2 "$bdir/fuzz_$t.log"
done
