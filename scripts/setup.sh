#!/usr/bin/env bash
# Idempotent set-up for a fresh Debian bookworm machine:
#   1. Debian packages the build needs (apt-get, only when one is missing);
#   2. Kokkos with OpenMP + Serial, built from Debian's own trilinos source package,
#      checksum-verified, installed to a cache prefix outside the tree and reused when present.
# Usage: scripts/setup.sh            (prints the Kokkos prefix on its last line)
# Env:   DEM_KOKKOS_BACKENDS  openmp (default: OpenMP + Serial), serial (Serial only) or
#                             threads (C++ threads + Serial: the `threads` preset)
#        DEM_KOKKOS_PREFIX    install prefix (default: $HOME/.cache/dem/kokkos-3.4.01-<backends>)
#        DEM_KOKKOS_SOURCE    a Kokkos source tree (e.g. a kokkos/kokkos 4.x checkout) to build
#                             instead of the trilinos tarball; the default prefix is then
#                             $HOME/.cache/dem/kokkos-<version read from the tree>-<backends>
#                             (see docs/backends.md, "Kokkos 4"); CI leaves it unset
set -euo pipefail

PKGS=(build-essential cmake ninja-build pkg-config dpkg-dev
      libeigen3-dev libhdf5-dev hdf5-tools libgtest-dev libgmock-dev libbenchmark-dev
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libcairo2-dev
      python3-dev pybind11-dev python3-numpy python3-h5py python3-pytest python3-matplotlib
      libopenmpi-dev openmpi-bin)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing Debian packages: ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

CACHE="$HOME/.cache/dem"
BACKENDS="${DEM_KOKKOS_BACKENDS:-openmp}"
case "$BACKENDS" in
  openmp) KOPTS=(-DKokkos_ENABLE_OPENMP=ON -DKokkos_ENABLE_SERIAL=ON); TAG=omp ;;
  serial) KOPTS=(-DKokkos_ENABLE_OPENMP=OFF -DKokkos_ENABLE_SERIAL=ON); TAG=serial ;;
  threads) KOPTS=(-DKokkos_ENABLE_OPENMP=OFF -DKokkos_ENABLE_PTHREAD=ON -DKokkos_ENABLE_SERIAL=ON); TAG=threads ;;
  *) echo "[setup] ERROR: DEM_KOKKOS_BACKENDS=$BACKENDS; allowed: openmp, serial, threads" >&2; exit 2 ;;
esac
# Configure, build and install the Kokkos source tree $1 into $PREFIX with $KOPTS (work dir $WORK,
# removed afterwards); the marker file says the prefix is complete.
build_kokkos() {
  cmake -S "$1" -B "$WORK/build" -G Ninja \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$PREFIX" \
    -DCMAKE_CXX_STANDARD=17 -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
    "${KOPTS[@]}" \
    -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF >&2
  cmake --build "$WORK/build" -j"$(nproc)" >&2
  cmake --install "$WORK/build" >&2
  touch "$PREFIX/.dem-kokkos-ok"
  rm -rf "$WORK"
}

if [ -n "${DEM_KOKKOS_SOURCE:-}" ]; then
  KSRC="$DEM_KOKKOS_SOURCE"
  kv() { sed -n "s/^ *set *( *Kokkos_VERSION_$1 \+\([0-9]\+\) *).*/\1/Ip" "$KSRC/CMakeLists.txt" | head -n 1; }
  KMAJ=$(kv MAJOR 2>/dev/null || true); KMIN=$(kv MINOR 2>/dev/null || true); KPAT=$(kv PATCH 2>/dev/null || true)
  [ -n "$KMAJ" ] && [ -n "$KMIN" ] && [ -n "$KPAT" ] || {
    echo "[setup] ERROR: DEM_KOKKOS_SOURCE=$KSRC: no Kokkos_VERSION_MAJOR/MINOR/PATCH in its CMakeLists.txt" >&2; exit 1; }
  KVER=$(printf '%d.%d.%02d' "$KMAJ" "$KMIN" "$KPAT")
  # Kokkos 3.6 renamed Kokkos_ENABLE_PTHREAD to Kokkos_ENABLE_THREADS (4.x ignores the old name).
  if [ "$BACKENDS" = threads ] && [ $((KMAJ * 10000 + KMIN * 100 + KPAT)) -ge 30600 ]; then
    KOPTS=(-DKokkos_ENABLE_OPENMP=OFF -DKokkos_ENABLE_THREADS=ON -DKokkos_ENABLE_SERIAL=ON)
  fi
  PREFIX="${DEM_KOKKOS_PREFIX:-$CACHE/kokkos-$KVER-$TAG}"
  if [ -f "$PREFIX/.dem-kokkos-ok" ]; then
    echo "$PREFIX"
    exit 0
  fi
  WORK="$CACHE/kokkos-build.$$"
  rm -rf "$WORK"; mkdir -p "$WORK"
  echo "[setup] building Kokkos $KVER ($BACKENDS) from $KSRC into $PREFIX" >&2
  build_kokkos "$KSRC"
  echo "$PREFIX"
  exit 0
fi

PREFIX="${DEM_KOKKOS_PREFIX:-$CACHE/kokkos-3.4.01-$TAG}"
if [ -f "$PREFIX/.dem-kokkos-ok" ]; then
  echo "$PREFIX"
  exit 0
fi

# Debian bookworm trilinos 13.2.0-4 source tarball (Kokkos 3.4.01 lives in packages/kokkos).
TARBALL=trilinos_13.2.0.orig.tar.gz
SHA256=0ddb47784ba7b8a6b9a07a4822b33be508feb4ccd54301b2a5d10c9e54524b90
SRC="$CACHE/src"
mkdir -p "$SRC"
if [ ! -f "$SRC/$TARBALL" ] || ! echo "$SHA256  $SRC/$TARBALL" | sha256sum -c --status; then
  if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/ && \
     ! grep -rqs "^Types:.*deb-src" /etc/apt/sources.list.d/; then
    echo "[setup] adding a deb-src entry for bookworm" >&2
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
      | $SUDO tee /etc/apt/sources.list.d/dem-src.sources >/dev/null
    $SUDO apt-get update -qq
  fi
  echo "[setup] downloading Debian's trilinos source package (166 MB)" >&2
  (cd "$SRC" && apt-get source --download-only trilinos >&2)
fi
echo "$SHA256  $SRC/$TARBALL" | sha256sum -c --status || {
  echo "[setup] ERROR: checksum mismatch for $SRC/$TARBALL (expected $SHA256)" >&2; exit 1; }

WORK="$CACHE/kokkos-build.$$"
rm -rf "$WORK"; mkdir -p "$WORK"
echo "[setup] extracting packages/kokkos" >&2
tar -xzf "$SRC/$TARBALL" -C "$WORK" --wildcards '*/packages/kokkos/*'
KSRC=$(find "$WORK" -maxdepth 3 -type d -path '*/packages/kokkos' | head -n 1)
[ -n "$KSRC" ] || { echo "[setup] ERROR: packages/kokkos not found in $TARBALL" >&2; exit 1; }

echo "[setup] building Kokkos ($BACKENDS) into $PREFIX" >&2
build_kokkos "$KSRC"
echo "$PREFIX"
