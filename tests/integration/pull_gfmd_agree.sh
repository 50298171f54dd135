#!/usr/bin/env bash
# -integrator gfmd agrees with IDA within 1e-3 on F_p and W on the paper's scene
# (issue 4, "done when"): R0 = 1 cylinder, options/cylinder-R1.opts (dx = 1/1024,
# N = 4096, sls_maxwell), E1/E0 = 100, at v_p = 1e-2, 0.1 and 1.
#
# Expected values: a second method, IDA at -ida_rtol 1e-8. Its own error, measured
# against IDA at rtol 1e-11 by bench/convergence_study.py (docs/convergence.md), is
# <= 8e-6 in F_p and <= 1.9e-5 in W at these three velocities, 2 % of the tolerance.
#
# GFMD settings, chosen from the work-precision study (docs/convergence.md): the
# cheaper of the two variants at each v_p, low-pass filter -gfmd_lpf 0.5 (the
# scene's gain gamma = 1.12 at t = 0 needs lpf > 0.06), and a step dt with about
# half the tolerance as error; a second run at 2 dt for the step-halving checks:
#   v_p = 1e-2  paper        dt = 6.25e-5 (measured err F_p -2.5e-4, W -4.7e-4; 4.2e5 steps)
#   v_p = 0.1   exponential  dt = 2.5e-5  (measured -3.7e-4, -4.8e-4; 1.2e5 steps)
#   v_p = 1     exponential  dt = 6.25e-6 (measured -5.5e-5, +3.1e-4; 5.6e3 steps)
# Checks per v_p:
#  1. both GFMD runs separate;
#  2. |F_p(dt) - F_p(IDA)| and |W(dt) - W(IDA)| <= 1e-3 relative (the issue's bound);
#  3. first order: the error ratio e(2 dt)/e(dt) of W in [1.6, 2.4] (measured 1.9-2.0), and of
#     F_p where its error at dt exceeds 2e-5 (ten times the reference's own error);
#  4. Richardson extrapolation 2 X(dt) - X(2 dt) agrees with IDA to 1e-4 in F_p and W
#     (measured <= 1.4e-5 against IDA 1e-11 in the study, <= 1.9e-5 against IDA 1e-8
#     here): the two methods converge to the same solution, not merely to nearby ones.
# -gfmd_growth 1000: the run-time instability monitor's growth criterion (default 10)
# can stop the exponential variant at the start transient (3rd step) at small dt, a
# false alarm (docs/convergence.md); the 5-step criterion (-gfmd_osc_steps) stays on.
# -pull_energy false: the energies are not checked here and cost 5 FFT pairs per step.
# Cost: 186 s of CPU (measured; v_p = 1e-2 dominates: 6.3e5 GFMD steps): label long.
# Usage: pull_gfmd_agree.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
scene=(-options_file "$src/options/cylinder-R1.opts" -mode pull -E1 100 -quiet -pull_energy false)
gfmd=(-integrator gfmd -gfmd_lpf 0.5 -gfmd_growth 1000 -pull_max_steps 100000000)
# v_p variant dt
cases=("0.01 paper 6.25e-5" "0.1 exponential 2.5e-5" "1 exponential 6.25e-6")
for c in "${cases[@]}"; do
  read -r vp var dt <<<"$c"
  dt2=$(python3 -c "print('%g' % (2 * float('$dt')))")
  "$exe" "${scene[@]}" -vp "$vp" -ida_rtol 1e-8 -summary "ida_$vp.json"
  "$exe" "${scene[@]}" -vp "$vp" "${gfmd[@]}" -gfmd_variant "$var" -gfmd_dt "$dt" -summary "g1_$vp.json"
  "$exe" "${scene[@]}" -vp "$vp" "${gfmd[@]}" -gfmd_variant "$var" -gfmd_dt "$dt2" -summary "g2_$vp.json"
done
python3 - "${cases[@]}" <<'PY'
import json, sys
fail = 0
def check(ok, what):
    global fail
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {what}")
for c in sys.argv[1:]:
    vp, var, dt = c.split()
    ida = json.load(open(f"ida_{vp}.json"))
    g1, g2 = (json.load(open(f"g{i}_{vp}.json")) for i in (1, 2))
    check(ida["status"] == "separated", f"vp {vp}: IDA rtol 1e-8 separated")
    for s, lab in ((g1, f"dt {dt}"), (g2, "2 dt")):
        check(s["status"] == "separated", f"vp {vp}: gfmd {var} {lab} separated ({s['status']})")
    if ida["status"] != "separated" or g1["status"] != "separated" or g2["status"] != "separated":
        continue
    for k in ("Fp", "W"):
        x0 = float(ida[k])
        e1, e2 = (float(g1[k]) - x0) / x0, (float(g2[k]) - x0) / x0
        check(abs(e1) <= 1e-3, f"vp {vp} {k}: gfmd {var} dt {dt} vs IDA: rel. error {e1:+.3e} (tol 1e-3; at 2 dt {e2:+.3e})")
        if k == "W" or abs(e1) > 2e-5:
            ratio = e2 / e1 if e1 != 0 else float("inf")
            check(1.6 <= ratio <= 2.4, f"vp {vp} {k}: error ratio e(2dt)/e(dt) = {ratio:.3f} (first order: 2; accepted [1.6, 2.4])")
        rich = (2 * float(g1[k]) - float(g2[k]) - x0) / x0
        check(abs(rich) <= 1e-4, f"vp {vp} {k}: Richardson 2X(dt) - X(2dt) vs IDA {rich:+.3e} (tol 1e-4)")
sys.exit(1 if fail else 0)
PY
