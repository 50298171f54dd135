#!/usr/bin/env bash
# The snap-off regularisation (surface dashpot -reg_eta, spec section 9) must
# not change the result as it goes to zero: F_p and W change by less than 2e-5
# relative when eta is cut 10x and 100x from its default, and the unregularised
# index-1 DAE (-reg_eta 0, u algebraic, consistent du/dt(0) by a KSP solve)
# agrees as well (E1/E0 = 100 has no snap before final rupture, so eta = 0 is
# solvable). Expected from the model: the dashpot stress eta du/dt is, at the
# default eta = 1e-4 k0 min(tau_R, gc/vp), about 1e-4 of the stiffness of the
# slowest mode. Measured changes (Fp, W): eta/10 2.4e-7, 5.0e-7; eta/100
# 9.2e-8, 7.8e-7; eta = 0 1.0e-7, 6.3e-7 (at -ida_rtol 1e-8: the integration
# error, not eta, dominates). Tolerance 2e-5 = ~25x the largest (was 1e-3).
# Cheap scene: dx = 1/512 with -gc_lattice_rule, sls_maxwell, E1/E0 = 100, vp = 0.1.
# Usage: pull_eta.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -vp 0.1 -ida_rtol 1e-8 -quiet)
"$exe" "${args[@]}" -summary e1.json
eta=$(python3 -c 'import json; print(repr(json.load(open("e1.json"))["reg_eta"]))')
eta10=$(python3 -c "print(repr($eta / 10))")
eta100=$(python3 -c "print(repr($eta / 100))")
"$exe" "${args[@]}" -reg_eta "$eta10" -summary e10.json
"$exe" "${args[@]}" -reg_eta "$eta100" -summary e100.json
"$exe" "${args[@]}" -reg_eta 0 -summary e0.json
python3 - e1.json e10.json e100.json e0.json <<'PY'
import json, sys
ref = json.load(open(sys.argv[1]))
fail = 0
if not ref["reg_eta"] > 0:
    print("FAIL default reg_eta is not > 0"); fail = 1
for f, name in zip(sys.argv[2:], ("eta/10", "eta/100", "eta=0")):
    s = json.load(open(f))
    if s["status"] != "separated":
        print(f"FAIL {name}: status {s['status']}"); fail = 1
    for k in ("Fp", "W"):
        x, y = float(ref[k]), float(s[k])
        rel = abs(x - y) / abs(x)
        ok = rel < 2e-5
        fail |= not ok
        print(f"{'ok  ' if ok else 'FAIL'} {k}: default eta {x:.12g}, {name} {y:.12g}, rel. change {rel:.3g} (tol 2e-5)")
sys.exit(1 if fail else 0)
PY
