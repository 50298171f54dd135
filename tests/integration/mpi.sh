#!/usr/bin/env bash
# 1 and 2 MPI ranks take the same steps and give the same numbers (issue 13
# item 4, docs/robustness.md section 10): the spectral operator is applied
# redundantly to the gathered field, and every reduction over a grid field
# (dot products, norms, sums: src/reduce.c) adds fixed chunks of the grid in
# a fixed order, whatever the ranks own. Coarse grid (dx = 1/256, N = 1024),
# -fftw_measure false (FFTW_ESTIMATE: the same plans in both runs without a
# wisdom file).
#  1. static pull-off: Fp, d_max, z0, b_at_Fp agree to 1e-10 relative;
#  2. pull (v_p = 0.1, IDA): the same steps (accepted, rejected, Newton,
#     Krylov) and Fp, W, z0, d_max to 1e-10 relative; the same CSV rows.
# Measured on both: bit-identical summaries (every key but the timings).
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
fail=0
compare() { # compare A.json B.json "real keys" "integer keys"
  python3 - "$@" <<'PY' || fail=1
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
fail = 0
for k in sys.argv[3].split():
    x, y = float(a[k]), float(b[k])
    rel = abs(x - y) / max(abs(x), abs(y), 1e-300)
    ok = rel <= 1e-10
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {a['mode']} {k}: 1 rank {x:.17g}, 2 ranks {y:.17g}, rel. diff {rel:.3g} (tol 1e-10)")
for k in sys.argv[4].split():
    ok = a[k] == b[k]
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {a['mode']} {k}: 1 rank {a[k]}, 2 ranks {b[k]}")
timing = {"wall_s", "cpu_s", "wall_static_s", "forcefree_wall_s", "forcefree_cpu_s", "forcefree_solve_wall_s", "forcefree_solve_cpu_s",
          "steps_cpu_s", "observe_cpu_s", "cpu_us_per_step", "cpu_us_per_later_step", "observe_share"}  # the last five: -pull_step_timing
diff = [k for k in a if k not in timing and repr(a[k]) != repr(b.get(k))]
print(f"     {a['mode']}: {len(diff)} of {len(a)} keys not bit-identical" + (f" ({', '.join(diff)})" if diff else ""))
sys.exit(fail)
PY
}
args=(-mode static -dx 0.00390625 -fftw_measure false -quiet)
"$exe" "${args[@]}" -summary A.json
"$mpiexec" "${oversub[@]}" -n 2 "$exe" "${args[@]}" -summary B.json
compare A.json B.json "Fp d_max z0 b_at_Fp" ""
args=(-mode pull -dx 0.00390625 -gc_lattice_rule -vp 0.1 -fftw_measure false -quiet)
"$exe" "${args[@]}" -summary C.json -output C.csv
"$mpiexec" "${oversub[@]}" -n 2 "$exe" "${args[@]}" -summary D.json -output D.csv
compare C.json D.json "Fp W z0 d_max" "steps rejected_steps newton_iters krylov_iters"
if cmp -s <(tail -n +3 C.csv) <(tail -n +3 D.csv); then echo "ok   pull: CSV rows byte-identical ($(wc -l < C.csv) lines)"; else
  echo "FAIL pull: CSV rows differ"
  fail=1
fi
exit $fail
