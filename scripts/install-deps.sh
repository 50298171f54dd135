#!/usr/bin/env bash
# Installs the Debian 12 packages snapoff needs to build and test (see
# CMakeLists.txt): a C toolchain, CMake, PETSc 3.18 (which brings OpenMPI),
# SUNDIALS 6.4, FFTW 3.3 (serial and MPI), the MPI build of HDF5 (the headers
# of PETSc's HDF5 viewer; petsc-dev depends on it), and python3 for the test
# scripts.
# Idempotent: when every package is installed it prints nothing and does not
# touch apt. Otherwise it runs apt-get update and installs the missing ones
# (needs root, or sudo when available).
# --figures: also install gnuplot-nox (PNG output via its pngcairo terminal),
# which scripts/figures.sh needs; without the flag nothing changes.
set -euo pipefail

# (libc6-dev is only a Recommends of gcc, and recommends are not installed.)
# Not installed: libopenblas0-serial (Debian's optimised BLAS, which the
# alternatives system would load in place of the reference BLAS). It makes
# nystrom's dense zone algebra ~12x faster (docs/performance.md, session 6),
# but its FMA kernels round PETSc's VecAXPY differently from snapoff's own
# loops, which breaks the bit-for-bit checks of pull_lean_vec (and the
# reproducibility guarantees rest on the reference BLAS's plain loops).
PACKAGES=(pkg-config cmake make gcc libc6-dev git petsc-dev libhdf5-mpi-dev libsundials-dev libfftw3-dev libfftw3-mpi-dev python3)
for arg in "$@"; do
  case $arg in
    --figures) PACKAGES+=(gnuplot-nox) ;;
    *) echo "install-deps.sh: unknown argument $arg (only --figures)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo)
  else
    echo "install-deps.sh: missing packages (${missing[*]}) and not root (no sudo): install them as root" >&2
    exit 1
  fi
fi

echo "install-deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
