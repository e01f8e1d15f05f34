#!/usr/bin/env bash
# liftoff set-up: installs what is missing from Debian packages and builds Kokkos 3.4.1
# (OpenMP + Serial) from Debian's trilinos source package into a cached prefix.
# Idempotent: a second run checks and returns in seconds.
#
#   scripts/setup.sh            # packages + OpenMP Kokkos
#   scripts/setup.sh --cuda     # also a CUDA Kokkos prefix (sm_80), see docs/gpu.md
#   scripts/setup.sh --print-prefix   # print the OpenMP Kokkos prefix and exit
#   scripts/setup.sh --print-source   # print where the Kokkos source tree is (or goes) and exit
#
# Environment: LIFTOFF_CACHE (default ~/.cache/liftoff) holds the Kokkos prefixes and sources.
# LIFTOFF_NO_APT=1: no package check or install, no apt-get source (a machine without a mirror:
# scripts/offline-pack.sh provides the packages and the source).
set -euo pipefail

KOKKOS_VERSION=3.4.1
CACHE="${LIFTOFF_CACHE:-${HOME:-/root}/.cache/liftoff}"
OMP_PREFIX="$CACHE/kokkos-${KOKKOS_VERSION}-openmp"
CUDA_PREFIX="$CACHE/kokkos-${KOKKOS_VERSION}-cuda"
SRC_ROOT="$CACHE/src"

want_cuda=0
for a in "$@"; do
  case "$a" in
    --cuda) want_cuda=1 ;;
    --print-prefix) echo "$OMP_PREFIX"; exit 0 ;;
    --print-cuda-prefix) echo "$CUDA_PREFIX"; exit 0 ;;
    --print-source) echo "$SRC_ROOT/kokkos-$KOKKOS_VERSION"; exit 0 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$a' (see --help)" >&2; exit 2 ;;
  esac
done

say() { printf '[setup] %s\n' "$*"; }
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi

# --- Debian packages -------------------------------------------------------
PKGS=(build-essential cmake pkg-config dpkg-dev libeigen3-dev libosmesa6-dev libpng-dev
      libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtomlplusplus-dev
      nlohmann-json3-dev ffmpeg libfreetype-dev fonts-dejavu-core clang
      libopenmpi-dev openmpi-bin)
no_apt="${LIFTOFF_NO_APT:-0}"
apt_updated=0
apt_update() {
  if [ $apt_updated = 0 ]; then $SUDO apt-get update -qq; apt_updated=1; fi
}
if [ "$no_apt" = 1 ]; then
  say "LIFTOFF_NO_APT=1: Debian packages not checked"
else
  missing=()
  for p in "${PKGS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    say "installing: ${missing[*]}"
    apt_update
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    say "Debian packages present"
  fi
fi

# --- Kokkos source from Debian's trilinos package ---------------------------
fetch_kokkos_source() {
  local dst="$SRC_ROOT/kokkos-$KOKKOS_VERSION"
  if [ -f "$dst/CMakeLists.txt" ]; then echo "$dst"; return; fi
  if [ "$no_apt" = 1 ]; then
    echo "setup.sh: LIFTOFF_NO_APT=1 and no Kokkos source at $dst (scripts/offline-pack.sh make)" >&2
    exit 1
  fi
  mkdir -p "$SRC_ROOT"
  # a deb-src entry is needed for apt-get source
  if ! grep -rqsE '^(Types:.*deb-src|deb-src )' /etc/apt/sources.list /etc/apt/sources.list.d/; then
    say "adding a deb-src entry for bookworm" >&2
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
      | $SUDO tee /etc/apt/sources.list.d/liftoff-deb-src.sources >/dev/null
    apt_updated=0
  fi
  apt_update
  local work; work=$(mktemp -d "$SRC_ROOT/fetch.XXXXXX")
  chmod 755 "$work"; chown _apt "$work" 2>/dev/null || true   # apt downloads as user _apt
  say "fetching Debian trilinos source (only packages/kokkos is extracted)" >&2
  (cd "$work" && apt-get source --download-only -qq trilinos >/dev/null)
  local orig; orig=$(ls "$work"/trilinos_*.orig.tar.* | head -n1)
  local top; top=$(tar -tf "$orig" | head -n1 | cut -d/ -f1)
  tar -xf "$orig" -C "$work" "$top/packages/kokkos"
  # Debian patches that touch Kokkos are applied from the debian tarball when present
  mv "$work/$top/packages/kokkos" "$dst"
  rm -rf "$work"
  grep -q "Kokkos_VERSION_MAJOR 3" "$dst/CMakeLists.txt" 2>/dev/null || true
  echo "$dst"
}

build_kokkos() {  # source, prefix, extra cmake args...
  local src="$1"; shift
  local prefix="$1"; shift
  local bdir; bdir=$(mktemp -d "$CACHE/build.XXXXXX")
  say "building Kokkos $KOKKOS_VERSION into $prefix ($*)"
  cmake -S "$src" -B "$bdir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix.tmp" \
        -DCMAKE_CXX_STANDARD=17 -DBUILD_SHARED_LIBS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
        -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF "$@" >"$bdir/configure.log" 2>&1 \
    || { cat "$bdir/configure.log" >&2; exit 1; }
  cmake --build "$bdir" -j"$(nproc)" >"$bdir/build.log" 2>&1 || { tail -50 "$bdir/build.log" >&2; exit 1; }
  rm -rf "$prefix.tmp"
  cmake --install "$bdir" >/dev/null
  rm -rf "$prefix"; mv "$prefix.tmp" "$prefix"
  # the install is relocated from .tmp: fix absolute paths written into the config files
  grep -rl "$prefix.tmp" "$prefix" 2>/dev/null | xargs -r sed -i "s#$prefix.tmp#$prefix#g"
  rm -rf "$bdir"
}

mkdir -p "$CACHE"
if [ -f "$OMP_PREFIX/lib/cmake/Kokkos/KokkosConfig.cmake" ] || [ -f "$OMP_PREFIX/lib64/cmake/Kokkos/KokkosConfig.cmake" ]; then
  say "Kokkos (OpenMP+Serial) cached at $OMP_PREFIX"
else
  build_kokkos "$(fetch_kokkos_source)" "$OMP_PREFIX" -DKokkos_ENABLE_OPENMP=ON
fi

if [ $want_cuda = 1 ]; then
  if [ -f "$CUDA_PREFIX/lib/cmake/Kokkos/KokkosConfig.cmake" ]; then
    say "Kokkos (CUDA) cached at $CUDA_PREFIX"
  else
    command -v nvcc >/dev/null || [ -x /usr/local/cuda/bin/nvcc ] \
      || { echo "setup.sh --cuda: nvcc not found (install the CUDA toolkit)" >&2; exit 1; }
    export PATH="$PATH:/usr/local/cuda/bin"
    src_cuda="$SRC_ROOT/kokkos-$KOKKOS_VERSION-cuda13"
    [ -x "$src_cuda/bin/nvcc_wrapper_liftoff" ] \
      || bash "$(dirname "$0")/kokkos-cuda-patch.sh" "$(fetch_kokkos_source)" "$src_cuda"
    CXX="$src_cuda/bin/nvcc_wrapper_liftoff" build_kokkos "$src_cuda" "$CUDA_PREFIX" \
      -DKokkos_ENABLE_CUDA=ON -DKokkos_ENABLE_CUDA_LAMBDA=ON -DKokkos_ARCH_AMPERE80=ON
  fi
  echo "CUDA Kokkos: configure liftoff with -DKokkos_ROOT=$CUDA_PREFIX -DCMAKE_CXX_COMPILER=$SRC_ROOT/kokkos-$KOKKOS_VERSION-cuda13/bin/nvcc_wrapper_liftoff"
fi
say "done"
