#!/usr/bin/env bash
# Exact IDA restart (issue 13 item 3; docs/robustness.md section 6): a pull
# stopped after k accepted steps (-pull_stop_after_steps k: checkpoint,
# "interrupted" summary, exit 143, as on SIGTERM), then continued with
# -pull_restart, gives the uninterrupted run's summary: every number but the
# timings within 1e-10 relative (measured: identical, counters included) and
# the same step, Newton and Krylov counts; the CSV rows are the same bytes.
# The expected values are the uninterrupted run's (the same command without
# the stop). Cases:
#  1. R0 = 1 (options/cylinder-R1.opts, v_p = 1e-2; the nystrom type leaves
#     this run to fourier), stopped at k = 700 (before the force maximum)
#     and k = 2100 (after it); and a checkpoint written with -ida_linsol
#     spgmr (k = 700) restarted with the default gmres, SPGMR's arithmetic;
#  2. R0 = 8, dx = 1/128 (v_p = 0.1): nystrom builds box bases and
#     factorises (measured 8 and 14 times), k = 500; the same with
#     -contact_pc_type woodbury (factors reused between set-ups);
#  3. two interruptions: stopped at k = 300, restarted into the same
#     checkpoint file and stopped again at k = 800, restarted again;
#  1b. the same at R0 = 1 with -ida_eta_fixed_max 1.2 (the controller's
#     bound is part of the checkpoint's IDA record), stopped at k = 500;
#  1c. the same with -ida_newton_test carry as well (what -pull_accuracy
#     chooses): the Newton rate carried from step to step is in the record,
#     stopped at k = 400;
#  4. on 2 ranks (if mpiexec runs): case 2 stopped at k = 500, restarted on 2
#     ranks, equal to the uninterrupted 2-rank run (and to the 1-rank run:
#     1 and 2 ranks take the same steps, docs/robustness.md section 10).
# Usage: pull_restart_ida.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
mpiexec=${MPIEXEC:-mpiexec}
r1=(-options_file "$src/options/cylinder-R1.opts" -mode pull -vp 1e-2 -quiet -fftw_measure false)
r8=(-mode pull -R0 8 -L 32 -dx 0.0078125 -gc_lattice_rule -vp 0.1 -quiet -fftw_measure false)

# same FULL.json RESTART.json FULL.csv RESTART.csv LABEL: the comparison
same() {
  python3 - "$@" <<'PY'
import csv, json, sys
fa, fb, ca, cb, label = sys.argv[1:6]
a, b = json.load(open(fa)), json.load(open(fb))
timing = {"wall_s", "cpu_s", "wall_static_s", "forcefree_wall_s", "forcefree_cpu_s", "forcefree_solve_wall_s", "forcefree_solve_cpu_s", "program"}
# nystrom's block cache is not in the checkpoint: the restarted run recomputes
# blocks the uninterrupted one reused (each block is a function of the basis
# and its zone list alone: the same numbers, docs/robustness.md section 6), so
# the split of its work counters may differ, their sum may not
cache = {"pc_blocks_recomputed", "pc_blocks_reused"}
fail = []
if all(k in a and k in b for k in cache):
    if sum(a[k] for k in cache) != sum(b[k] for k in cache) or b["pc_blocks_recomputed"] < a["pc_blocks_recomputed"]:
        fail.append(f"nystrom blocks recomputed + reused {b['pc_blocks_recomputed']} + {b['pc_blocks_reused']}, "
                    f"uninterrupted {a['pc_blocks_recomputed']} + {a['pc_blocks_reused']} (same sum, no fewer recomputed)")
    timing |= cache
if set(a) != set(b):
    fail.append(f"summary keys differ: {set(a) ^ set(b)}")
worst, wk = 0.0, None
for k in a:
    if k in timing or k not in b:
        continue
    x, y = a[k], b[k]
    if isinstance(x, (int, float)) and not isinstance(x, bool):
        r = 0.0 if x == y else abs(x - y) / max(abs(x), 1e-300)
        if r > worst:
            worst, wk = r, k
    elif x != y:
        fail.append(f"{k} = {y!r}, uninterrupted {x!r}")
if worst > 1e-10:
    fail.append(f"largest difference {worst:.2e} in {wk} ({a[wk]!r} against {b[wk]!r})")
for k in ("steps", "rejected_steps", "newton_iters", "krylov_iters", "pc_setups", "pc_solves", "residual_evals"):
    if a.get(k) != b.get(k):
        fail.append(f"{k} = {b.get(k)}, uninterrupted {a.get(k)}")
if b.get("status") != "separated":
    fail.append(f"status {b.get('status')}")
rows = lambda f: [l for l in open(f) if not l.startswith("#")]
if rows(ca) != rows(cb):
    fail.append(f"CSV rows differ ({len(rows(cb))} rows, uninterrupted {len(rows(ca))})")
if fail:
    print(f"FAIL {label}: " + "; ".join(fail))
    sys.exit(1)
print(f"ok   {label}: summary equal (largest relative difference {worst:.1e}), Fp = {b['Fp']:.10g}, W = {b['W']:.10g}, "
      f"d at Fp = {b['d_max']:.10g}, {b['steps']} steps, {b['newton_iters']} Newton, {b['krylov_iters']} Krylov, "
      f"{len(rows(cb)) - 1} rows identical")
PY
}

# stopped NAME K RUNNER ARGS...: the run stopped after K steps; checks exit
# 143 (not under mpiexec, whose status is its own: WANT_RC=any) and "interrupted"
stopped() {
  local name=$1 k=$2 rc=0
  shift 2
  "$@" -summary "$name.json" -output "$name.csv" -pull_checkpoint "$name.ck" -pull_stop_after_steps "$k" 2> "$name.err" || rc=$?
  [[ ${WANT_RC:-143} == any || $rc -eq 143 ]] || { echo "FAIL $name: exit status $rc after -pull_stop_after_steps $k, not 143"; cat "$name.err"; exit 1; }
  [[ -s $name.ck ]] || { echo "FAIL $name: no checkpoint"; exit 1; }
  python3 -c "import json,sys; s=json.load(open('$name.json')); sys.exit(0 if s['status']=='interrupted' and s['steps']==$k else 1)" ||
    { echo "FAIL $name: the stopped run's summary is not 'interrupted' after $k steps"; exit 1; }
}

# 1. R0 = 1
"$exe" "${r1[@]}" -summary r1_full.json -output r1_full.csv
for k in 700 2100; do
  stopped "r1_$k" "$k" "$exe" "${r1[@]}"
  "$exe" "${r1[@]}" -summary "r1_$k.rs.json" -output "r1_$k.rs.csv" -pull_restart "r1_$k.ck"
  same r1_full.json "r1_$k.rs.json" r1_full.csv "r1_$k.rs.csv" "R0 = 1, v_p = 1e-2, restarted after $k steps"
done
# a checkpoint of -ida_linsol spgmr restarts with the default gmres (the same arithmetic: pull_gmres_lean)
stopped r1_spgmr 700 "$exe" "${r1[@]}" -ida_linsol spgmr
"$exe" "${r1[@]}" -summary r1_spgmr.rs.json -output r1_spgmr.rs.csv -pull_restart r1_spgmr.ck
same r1_full.json r1_spgmr.rs.json r1_full.csv r1_spgmr.rs.csv "R0 = 1, v_p = 1e-2, checkpoint of -ida_linsol spgmr restarted with gmres"

# a non-default step-size controller (-ida_eta_fixed_max, in the checkpoint's record) restarts step for step
"$exe" "${r1[@]}" -ida_eta_fixed_max 1.2 -summary r1_etafull.json -output r1_etafull.csv
stopped r1_eta 500 "$exe" "${r1[@]}" -ida_eta_fixed_max 1.2
"$exe" "${r1[@]}" -ida_eta_fixed_max 1.2 -summary r1_eta.rs.json -output r1_eta.rs.csv -pull_restart r1_eta.ck
same r1_etafull.json r1_eta.rs.json r1_etafull.csv r1_eta.rs.csv "R0 = 1, v_p = 1e-2, -ida_eta_fixed_max 1.2, restarted after 500 steps"
python3 -c "import json,sys; a=json.load(open('r1_full.json')); b=json.load(open('r1_etafull.json')); sys.exit(0 if b['steps'] < a['steps'] else 1)" ||
  { echo "FAIL -ida_eta_fixed_max 1.2 took no fewer steps than the default (the case would not test a controller of its own)"; exit 1; }

# the Newton test that carries its rate across steps (its state, nt_ss, is in the record)
rc=(-ida_eta_fixed_max 1.2 -ida_newton_test carry)
"$exe" "${r1[@]}" "${rc[@]}" -summary r1_carryfull.json -output r1_carryfull.csv
stopped r1_carry 400 "$exe" "${r1[@]}" "${rc[@]}"
"$exe" "${r1[@]}" "${rc[@]}" -summary r1_carry.rs.json -output r1_carry.rs.csv -pull_restart r1_carry.ck
same r1_carryfull.json r1_carry.rs.json r1_carryfull.csv r1_carry.rs.csv "R0 = 1, v_p = 1e-2, -ida_newton_test carry, restarted after 400 steps"
python3 -c "import json,sys; a=json.load(open('r1_etafull.json')); b=json.load(open('r1_carryfull.json')); sys.exit(0 if b['newton_iters'] < a['newton_iters'] else 1)" ||
  { echo "FAIL -ida_newton_test carry took no fewer Newton iterations than IDA's test (the case would not test a state of its own)"; exit 1; }

# 2. R0 = 8: nystrom (the DAE's default; its real path) and woodbury (the
# static solver keeps its fourier default unless -contact_pc_type is given)
for pc in nystrom woodbury; do
  opt=()
  [[ $pc == nystrom ]] || opt=(-contact_pc_type "$pc")
  "$exe" "${r8[@]}" "${opt[@]}" -summary "r8$pc.json" -output "r8$pc.csv"
  stopped "r8${pc}_500" 500 "$exe" "${r8[@]}" "${opt[@]}"
  "$exe" "${r8[@]}" "${opt[@]}" -summary "r8${pc}_500.rs.json" -output "r8${pc}_500.rs.csv" -pull_restart "r8${pc}_500.ck"
  same "r8$pc.json" "r8${pc}_500.rs.json" "r8$pc.csv" "r8${pc}_500.rs.csv" "R0 = 8, -contact_pc_type $pc, restarted after 500 steps"
done
python3 -c "import json,sys; s=json.load(open('r8nystrom.json')); sys.exit(0 if s['pc_basis_builds']>=2 and s['pc_factorisations']>=2 and s['pc_fallbacks']==0 else 1)" ||
  { echo "FAIL R0 = 8: nystrom did not build bases and factorise (the case would not test its state)"; exit 1; }

# 3. two interruptions into the same checkpoint file
stopped twice 300 "$exe" "${r8[@]}"
rc=0
"$exe" "${r8[@]}" -summary twice.json -output twice.csv -pull_restart twice.ck -pull_checkpoint twice.ck -pull_stop_after_steps 800 2> /dev/null || rc=$?
[[ $rc -eq 143 ]] || { echo "FAIL second interruption: exit status $rc, not 143"; exit 1; }
"$exe" "${r8[@]}" -summary twice.rs.json -output twice.rs.csv -pull_restart twice.ck
same r8nystrom.json twice.rs.json r8nystrom.csv twice.rs.csv "R0 = 8, stopped after 300 and 800 steps, restarted twice"

# 4. two ranks
if "$mpiexec" -n 2 true > /dev/null 2>&1; then
  "$mpiexec" -n 2 "$exe" "${r8[@]}" -summary np2.json -output np2.csv
  WANT_RC=any stopped np2_500 500 "$mpiexec" -n 2 "$exe" "${r8[@]}"
  "$mpiexec" -n 2 "$exe" "${r8[@]}" -summary np2.rs.json -output np2.rs.csv -pull_restart np2_500.ck
  same np2.json np2.rs.json np2.csv np2.rs.csv "2 ranks, R0 = 8, restarted after 500 steps"
  same r8nystrom.json np2.rs.json r8nystrom.csv np2.rs.csv "2-rank restart against the 1-rank uninterrupted run"
else
  echo "skip 2 ranks: $mpiexec -n 2 does not run"
fi
