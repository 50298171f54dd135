#!/usr/bin/env bash
# The sphere pull (options/sphere-R1.opts, 2-D interface) with the
# distributed transform (-spectral_distributed auto: FFTW-MPI slabs, no rank
# holding a whole field; src/spectral.c) on 1, 2 and 3 ranks, coarse grid
# 64 x 64 (dx = 1/128), v_p = 0.01, -fftw_measure false (ESTIMATE: the same
# plans in every run without a wisdom file). Expected values and why:
#  1. 1 against 2 ranks, default preconditioner (nystrom, which leaves R0 = 1
#     to fourier: the zone is a quarter of the cell): the reproducibility
#     rule of docs/robustness.md section 10 - the same accepted and rejected
#     steps, Newton and Krylov iterations, F_p, W, z0, d_max, a_0 to 1e-10
#     relative, the same CSV rows (the transform is bit-identical on any
#     number of ranks: rows, transpose, columns with the same 1-D plans;
#     every reduction rank-independent). Measured: every non-timing key
#     bit-identical.
#  2. the same on 3 ranks (oversubscribed; 22/22/20 rows, 11/11/11 mode
#     columns): the same numbers as 1 rank.
#  3. the zone preconditioners, which gather only the zone (woodbury: the
#     zone's kernel offsets; nystrom: the box values), on 2 ranks against 1:
#     the same steps and numbers (1e-10).
#  4. exact restart on 2 ranks (the mode arrays of the DAE and of the
#     preconditioners are local in 2-D: SnapCheckpointModes stores each
#     rank's part): stopped after 400 steps (-pull_stop_after_steps),
#     continued with -pull_restart, against the uninterrupted 2-rank run:
#     every non-timing key identical (1e-10 asserted), default and woodbury.
#  5. a second method: the replicated serial r2c_2d path
#     (-spectral_distributed no) on 1 rank: F_p within 1e-6 and W within
#     1e-4 relative (other rounding of the transform, so IDA takes other
#     steps: the rtol-level scatter; measured 2e-14 and 3.4e-6, and 1e-13
#     and 1.3e-5 after the merge of session 7's IDA changes).
# Usage: sphere_mpi.sh SNAPOFF_BINARY SOURCE_DIR   (MPIEXEC overrides mpiexec)
set -euo pipefail
exe=$1
src=$2
mpiexec=${MPIEXEC:-mpiexec}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
oversub=()
if "$mpiexec" --version 2>&1 | grep -qE 'Open MPI|OpenRTE'; then oversub=(--oversubscribe); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
compare() { # compare A.json B.json tol "real keys" "integer keys" label
  python3 - "$@" <<'PY' || fail=1
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
tol, label = float(sys.argv[3]), sys.argv[6]
fail = 0
for k in sys.argv[4].split():
    x, y = float(a[k]), float(b[k])
    rel = abs(x - y) / max(abs(x), abs(y), 1e-300)
    ok = rel <= tol
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {label} {k}: {x:.17g} vs {y:.17g}, rel. diff {rel:.3g} (tol {tol:g})")
for k in sys.argv[5].split():
    ok = a[k] == b[k]
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {label} {k}: {a[k]} vs {b[k]}")
ok = a["status"] == b["status"] == "separated"
fail |= not ok
print(f"{'ok  ' if ok else 'FAIL'} {label} status {a['status']}, {b['status']}")
timing = {"wall_s", "cpu_s", "wall_static_s", "forcefree_wall_s", "forcefree_cpu_s", "forcefree_solve_wall_s", "forcefree_solve_cpu_s", "program"}
diff = [k for k in a if k not in timing and repr(a[k]) != repr(b.get(k))]
print(f"     {label}: {len(diff)} of {len(a)} keys not bit-identical" + (f" ({', '.join(diff)})" if diff else ""))
sys.exit(fail)
PY
}
args=(-options_file "$src/options/sphere-R1.opts" -mode pull -vp 0.01 -dx 0.0078125 -fftw_measure false -quiet)
same="Fp W z0 d_max a_0"
counts="steps rejected_steps newton_iters krylov_iters"
"$exe" "${args[@]}" -summary A1.json -output A1.csv
"$mpiexec" "${oversub[@]}" -n 2 "$exe" "${args[@]}" -summary A2.json -output A2.csv
"$mpiexec" "${oversub[@]}" -n 3 "$exe" "${args[@]}" -summary A3.json -output A3.csv
compare A1.json A2.json 1e-10 "$same" "$counts" "1 vs 2 ranks"
compare A1.json A3.json 1e-10 "$same" "$counts" "1 vs 3 ranks"
for n in 2 3; do
  if cmp -s <(tail -n +3 A1.csv) <(tail -n +3 A$n.csv); then echo "ok   1 vs $n ranks: CSV rows byte-identical ($(wc -l < A1.csv) lines)"; else
    echo "FAIL 1 vs $n ranks: CSV rows differ"
    fail=1
  fi
done
for pc in woodbury nystrom; do
  extra=(-contact_pc_type $pc)
  if [ $pc = nystrom ]; then extra+=(-contact_nystrom_max_fraction 1); fi # the zone basis itself, not the fourier hand-over
  "$exe" "${args[@]}" "${extra[@]}" -summary P1.json
  "$mpiexec" "${oversub[@]}" -n 2 "$exe" "${args[@]}" "${extra[@]}" -summary P2.json
  compare P1.json P2.json 1e-10 "$same" "$counts pc_factorisations pc_fallbacks" "$pc 1 vs 2 ranks"
done
for pc in default woodbury; do
  extra=()
  if [ $pc = woodbury ]; then extra=(-contact_pc_type woodbury); fi
  "$mpiexec" "${oversub[@]}" -n 2 "$exe" "${args[@]}" "${extra[@]}" -summary F.json
  rc=0
  "$mpiexec" "${oversub[@]}" -n 2 "$exe" "${args[@]}" "${extra[@]}" -pull_checkpoint ck.bin -pull_stop_after_steps 400 -summary S.json > /dev/null 2>&1 || rc=$?
  if [ $rc -ne 143 ]; then echo "FAIL $pc: the stop after 400 steps exited with $rc, not 143"; fail=1; fi
  "$mpiexec" "${oversub[@]}" -n 2 "$exe" "${args[@]}" "${extra[@]}" -pull_restart ck.bin -summary R.json
  compare F.json R.json 1e-10 "$same" "$counts" "$pc 2 ranks: restart after 400 steps vs uninterrupted"
  rm -f ck.bin
done
"$exe" "${args[@]}" -spectral_distributed no -summary R1.json
python3 - <<'PY' || fail=1
import json
a, b = json.load(open("A1.json")), json.load(open("R1.json"))
fail = 0
for k, tol in (("Fp", 1e-6), ("W", 1e-4)):
    rel = abs(a[k] / b[k] - 1)
    ok = rel <= tol
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} distributed vs replicated r2c_2d: {k} {a[k]:.12g} vs {b[k]:.12g}, rel. diff {rel:.3g} (tol {tol:g})")
raise SystemExit(fail)
PY
exit $fail
