#!/usr/bin/env bash
# -ida_newton_test carry and the step control -pull_accuracy chooses
# (src/integrator/ida.c, NewtonTestCarry; docs/convergence.md 7.2). IDA's
# Newton test resets its convergence-rate estimate whenever the step size
# changes (and at every preconditioner set-up), which forces a second Newton
# iteration; carry keeps the rate last measured. With -ida_eta_fixed_max 1.2
# the step changes at almost every step, so the two go together: that pair
# is -pull_accuracy's default. On the R0 = 1 cylinder (E1/E0 = 100,
# -pull_accuracy 1e-3) at v_p = 1e-2 and 1e-3, four runs each:
#   A  -ida_newton_test ida -ida_eta_fixed_max 2  (IDA's behaviour; the rule
#      before session 18)
#   B  -ida_newton_test ida                        (eta 1.2 alone)
#   C  the default of -pull_accuracy               (carry, eta 1.2)
#   D  -ida_newton_test carry -ida_eta_fixed_max 2 (carry alone)
# Checks:
#   - every run meets the accuracy asked for: |F_p/F_p* - 1|, |W/W* - 1|
#     <= 1e-3 against the stored rtol 1e-11 references of
#     tests/integration/pull_accuracy.sh (IDA at rtol 1e-11, checked against
#     IDA at 1e-10 and the Richardson extrapolation of explicit GFMD,
#     docs/convergence.md section 2; v_p = 1e-2 from the same study);
#   - carry removes the forced second iteration: C's Newton iterations per
#     attempted step <= 0.8 x B's (measured 1.00 against 1.64-1.66, ratio
#     0.61);
#   - the default does less Newton work than IDA's behaviour: C's Newton
#     iterations <= 0.8 x A's (measured with these options 0.62 at 1e-3, 0.70
#     at 1e-2), and carry alone never more: D <= A (measured 0.71, 0.75).
# Usage: pull_newton_carry.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
for vp in 1e-2 1e-3; do
  run=(-options_file "$src/options/cylinder-R1.opts" -mode pull -E1 100 -vp "$vp" -quiet -pull_energy false -fftw_measure false
    -static_state ff.state -pull_accuracy 1e-3)
  "$exe" "${run[@]}" -ida_newton_test ida -ida_eta_fixed_max 2 -summary "A_$vp.json"
  "$exe" "${run[@]}" -ida_newton_test ida -summary "B_$vp.json"
  "$exe" "${run[@]}" -summary "C_$vp.json"
  "$exe" "${run[@]}" -ida_newton_test carry -ida_eta_fixed_max 2 -summary "D_$vp.json"
done
python3 - <<'PY'
import json, sys
ref = {"1e-2": (0.1463013107, 0.02959940872), "1e-3": (0.09817581578, 0.01462005888)}
bad = 0
def check(ok, msg):
    global bad
    bad |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {msg}")
for vp, (Fr, Wr) in ref.items():
    s = {k: json.load(open(f"{k}_{vp}.json")) for k in "ABCD"}
    for k, r in s.items():
        if r["status"] != "separated":
            check(False, f"v_p = {vp} run {k}: status {r['status']}"); continue
        eF, eW = r["Fp"] / Fr - 1, r["W"] / Wr - 1
        check(abs(eF) <= 1e-3 and abs(eW) <= 1e-3,
              f"v_p = {vp} run {k}: F_p error {eF:+.2e}, W error {eW:+.2e} (both within 1e-3); {r['steps']} steps "
              f"({r['rejected_steps']} rejected), {r['newton_iters']} Newton iterations")
    per = {k: r["newton_iters"] / (r["steps"] + r["rejected_steps"]) for k, r in s.items()}
    check(per["C"] <= 0.8 * per["B"], f"v_p = {vp}: Newton per attempted step {per['C']:.2f} (carry) against {per['B']:.2f} (IDA's test), "
          f"ratio {per['C'] / per['B']:.2f} (must be <= 0.8)")
    n = {k: r["newton_iters"] for k, r in s.items()}
    check(n["C"] <= 0.8 * n["A"], f"v_p = {vp}: Newton iterations {n['C']} (default) against {n['A']} (IDA's behaviour), ratio "
          f"{n['C'] / n['A']:.2f} (must be <= 0.8)")
    check(n["D"] <= n["A"], f"v_p = {vp}: Newton iterations {n['D']} (carry alone) against {n['A']} (must be no more)")
sys.exit(bad)
PY
