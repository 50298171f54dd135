#!/usr/bin/env bash
# -ida_eta_fixed_max (IDASetEtaFixedStepBounds): IDA keeps its step size
# unchanged while the error estimate allows a growth below this factor
# (IDA's default 2: a step doubles or stays). Below 2 the steps grow in
# smaller factors as soon as the error allows. On the R0 = 1 cylinder at
# v_p = 1e-3 with -pull_accuracy 1e-3 (issue 12's slowest row):
#   - the option reaches IDA: 1.2 takes fewer accepted steps than the
#     default (measured 2793 -> 2486 with MEASURE plans, -11 %; at least 5 %
#     fewer is required);
#   - both runs still meet the accuracy asked for, |F_p/F_p* - 1| and
#     |W/W* - 1| <= 1e-3 against the stored rtol 1e-11 reference of
#     tests/integration/pull_accuracy.sh (IDA at rtol 1e-11, checked against
#     IDA at 1e-10 and the Richardson extrapolation of explicit GFMD,
#     docs/convergence.md section 2).
# Usage: pull_eta_fixed.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
run=(-options_file "$src/options/cylinder-R1.opts" -mode pull -E1 100 -vp 1e-3 -quiet -pull_energy false -fftw_measure false
  -static_state ff.state -pull_accuracy 1e-3)
# IDA's Newton test in both (-pull_accuracy's default is carry, and with it
# eta 1.2: tests/integration/pull_newton_carry.sh); the bound given explicitly
"$exe" "${run[@]}" -ida_newton_test ida -ida_eta_fixed_max 2 -summary d.json
"$exe" "${run[@]}" -ida_newton_test ida -ida_eta_fixed_max 1.2 -summary e.json
python3 - <<'PY'
import json, sys
ref = {"Fp": 0.09817581578, "W": 0.01462005888}  # pull_accuracy.sh, v_p = 1e-3
d, e = json.load(open("d.json")), json.load(open("e.json"))
bad = 0
for name, s in (("default (2)", d), ("-ida_eta_fixed_max 1.2", e)):
    if s["status"] != "separated":
        print(f"FAIL {name}: status {s['status']}"); bad = 1; continue
    for k, r in ref.items():
        err = (float(s[k]) - r) / r
        ok = abs(err) <= 1e-3
        bad |= not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {k} {float(s[k]):.10g}, error {err:+.3e} (must be within 1e-3), {s['steps']} steps, "
              f"{s['newton_iters']} Newton iterations")
fewer = e["steps"] <= 0.95 * d["steps"]
bad |= not fewer
print(f"{'ok  ' if fewer else 'FAIL'} steps {d['steps']} -> {e['steps']} ({e['steps'] / d['steps'] - 1:+.1%}; must be at most -5 %)")
sys.exit(bad)
PY
