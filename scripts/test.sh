#!/usr/bin/env bash
# The one command that sets up and runs the whole test suite:
#   1. installs the Debian packages (scripts/install-deps.sh; quiet if present),
#   2. Sanitize build (ASan + UBSan) in build-asan/ and `ctest -L fast` there,
#   3. Release build (-Werror) in build/ and the whole default suite
#      `ctest -LE 'long|matrix'`, last, so the output ends with its summary.
# A failing Sanitize stage does not stop the Release stage (one run shows
# everything); the exit status is non-zero if anything failed in either.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/install-deps.sh

# OpenMPI refuses to run as root (CI containers) and to start more ranks than
# cores unless told.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
JOBS=$(nproc 2>/dev/null || echo 2)

# ---- Sanitize build: ASan + UBSan (see CMAKE_C_FLAGS_SANITIZE in CMakeLists.txt).
# OpenMPI and PETSc keep allocations alive until exit (and OpenMPI's own
# leak reports are not ours): leak detection off, everything else on.
echo "==> Sanitize build (build-asan/) and ctest -L fast"
asan_status=0
( # (errexit does not apply inside a subshell tested with ||: chain with &&)
  export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:halt_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Sanitize -DSNAPOFF_WERROR=ON >/dev/null &&
    cmake --build build-asan -j "$JOBS" -- --no-print-directory >/dev/null &&
    cd build-asan &&
    ctest --output-on-failure -L fast -j "$JOBS"
) || asan_status=$?
if [[ $asan_status -ne 0 ]]; then
  echo "==> Sanitize stage FAILED (status $asan_status); going on with the Release stage"
fi

# ---- Release build with -Werror, then the whole default suite, last.
echo "==> Release build (build/) and ctest -LE 'long|matrix'"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSNAPOFF_WERROR=ON >/dev/null
cmake --build build -j "$JOBS" -- --no-print-directory >/dev/null
cd build
release_status=0
ctest --output-on-failure -LE 'long|matrix' || release_status=$?
# nothing is printed after ctest's summary: the status tells both stages
if [[ $release_status -ne 0 ]]; then exit "$release_status"; fi
exit "$asan_status"
