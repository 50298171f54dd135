#!/usr/bin/env bash
# The static pull-off gives the same result on 1 and 2 MPI ranks: the spectral
# operator is applied redundantly to the gathered field, so only the order of
# the global reductions differs. Coarse grid (dx = 1/256, N = 1024) to keep
# it short. Fp, d_max, z0, b_at_Fp must agree to 1e-9 relative.
# Usage: mpi.sh SNAPOFF_BINARY SOURCE_DIR   (MPIEXEC overrides mpiexec)
set -euo pipefail
exe=$1
mpiexec=${MPIEXEC:-mpiexec}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
oversub=()
if "$mpiexec" --version 2>&1 | grep -qE 'Open MPI|OpenRTE'; then oversub=(--oversubscribe); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-mode static -dx 0.00390625 -quiet)
"$exe" "${args[@]}" -summary A.json
"$mpiexec" "${oversub[@]}" -n 2 "$exe" "${args[@]}" -summary B.json
python3 - A.json B.json <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
b = json.load(open(sys.argv[2]))
fail = 0
for k in ("Fp", "d_max", "z0", "b_at_Fp"):
    x, y = float(a[k]), float(b[k])
    rel = abs(x - y) / max(abs(x), abs(y), 1e-300)
    ok = rel <= 1e-9
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {k}: 1 rank {x:.17g}, 2 ranks {y:.17g}, rel. diff {rel:.3g} (tol 1e-9)")
sys.exit(1 if fail else 0)
PY
