#!/usr/bin/env bash
# Sets up (install-deps), builds (Release, build/) and runs the main job on the
# default scene (options/cylinder-R1.opts): the viscoelastic pull-off of the
# R0 = 1 cylinder at E1/E0 = 100, v_p = 0.1 (-mode pull). Results: build/summary.json, build/series.csv.
# Extra arguments are passed on to snapoff (e.g. -quiet).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/install-deps.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
JOBS=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$JOBS" --target snapoff -- --no-print-directory >/dev/null
build/snapoff -options_file options/cylinder-R1.opts -mode pull -E1 100 -vp 0.1 -summary build/summary.json -output build/series.csv "$@"
