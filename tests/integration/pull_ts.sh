#!/usr/bin/env bash
# -integrator ts (PETSc TS on the same SnapDAE residual/Jacobian/preconditioner
# as IDA) against -integrator ida on the cheap scene of pull_forms.sh
# (dx = 1/512, N = 2048, -gc_lattice_rule, sls_maxwell, E1/E0 = 100, vp = 0.1).
# Expected values are not hard-coded: the reference is an independent
# integration of the same DAE by SUNDIALS IDA (variable-order BDF, its own
# error control) at -ida_rtol 1e-9, whose own error is ~1e-7 (pull_forms.sh:
# the two forms of the standard solid agree to 2e-8 at that tolerance).
#  1. TSBDF (order 2, the default) at -ts_rtol 1e-8 agrees with it on F_p and
#     W to 1e-4 relative (the requirement; measured 5e-6 and 1.1e-5), and the
#     run ends at complete separation (status separated, F_last = 0 exactly,
#     every g >= gc).
#  2. ARKIMEX L2 (L-stable SDIRK, fully implicit) at -ts_rtol 1e-6 also
#     completes and agrees to 1e-3: a tolerance 1000x the requested one,
#     because TS's error control at rtol 1e-6 is looser than IDA's (BDF2 at
#     1e-6 is off by 3e-4 on this scene, measured); L2 itself measured 1e-6.
#  3. Types that cannot work are refused with a clear one-line error:
#     explicit euler (no RHS function), arkimex without fully implicit mode.
# About 15 s in all.
# Usage: pull_ts.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -vp 0.1 -rheology sls_maxwell -quiet)
"$exe" "${args[@]}" -integrator ida -ida_rtol 1e-9 -summary ida.json
"$exe" "${args[@]}" -integrator ts -ts_rtol 1e-8 -summary bdf.json
"$exe" "${args[@]}" -integrator ts -ts_rtol 1e-6 -ts_type arkimex -ts_arkimex_fully_implicit -ts_arkimex_type l2 -summary l2.json
fail=0
for bad in "-ts_type euler" "-ts_type arkimex"; do
  rc=0
  # shellcheck disable=SC2086
  "$exe" "${args[@]}" -integrator ts $bad -summary bad.json > out.txt 2>&1 || rc=$?
  if [[ $rc -ne 0 ]] && grep -q "not allowed\|needs -ts_arkimex_fully_implicit" out.txt; then
    echo "ok   $bad refused: $(grep -m1 error out.txt | cut -c1-120)"
  else
    echo "FAIL: $bad: exit $rc, output:"
    cat out.txt
    fail=1
  fi
done
python3 - ida.json bdf.json l2.json "$fail" <<'PY'
import json, sys
ref, bdf, l2 = (json.load(open(f)) for f in sys.argv[1:4])
fail = int(sys.argv[4])
for name, s, tol in (("ts bdf (rtol 1e-8)", bdf, 1e-4), ("ts arkimex l2 (rtol 1e-6)", l2, 1e-3)):
    if s["integrator"] != "ts":
        print(f"FAIL {name}: integrator {s['integrator']}")
        fail = 1
    if s["status"] != "separated" or float(s["F_last"]) != 0.0:
        print(f"FAIL {name}: status {s['status']}, F_last {s['F_last']} (want separated, 0)")
        fail = 1
    else:
        print(f"ok   {name}: separated, F_last = 0, {s['steps']} steps")
    for k in ("Fp", "W"):
        x, y = float(ref[k]), float(s[k])
        rel = abs(x - y) / max(abs(x), abs(y), 1e-300)
        ok = rel <= tol
        fail |= not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name} {k}: ida {x:.10g}, ts {y:.10g}, rel. diff {rel:.3g} (tol {tol:g})")
sys.exit(1 if fail else 0)
PY
