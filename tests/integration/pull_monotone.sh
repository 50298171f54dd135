#!/usr/bin/env bash
# Spec section 7 and the paper's Fig. 2/3: the pull-off force F_p(v_p) of the
# viscoelastic solid rises monotonically with the pull-off velocity, starting
# above the quasi-static F_p(0) (viscoelastic dissipation can only add to the
# adiabatic work of adhesion: G(v) >= G0), and stays below the cohesive bound
# sigma_c w at the force maximum (F = integral of V' <= sigma_c times the
# width where the interface pulls; quasi-uniform bond breaking saturates it).
# The expected relations are analytic inequalities; F_p(0) comes from the
# static solver (a second method) on the same scene.
# Cheap scene: dx = 1/512 with -gc_lattice_rule, E1/E0 = 100.
# Usage: pull_monotone.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
scene=(-dx 0.001953125 -gc_lattice_rule -E1 100 -quiet)
"$exe" "${scene[@]}" -mode static -summary static.json
for vp in 0.01 0.1 1 10; do
  "$exe" "${scene[@]}" -mode pull -vp "$vp" -summary "pull_$vp.json"
done
python3 - <<'PY'
import json, math
st = json.load(open("static.json"))
gc = math.sqrt(10 * math.pi * 0.01 * 0.001953125 / 1.0)   # -gc_lattice_rule (spec section 1)
sigma_c = math.pi * 0.01 / (2 * gc)                          # peak of V' (spec section 1)
fail, prev = 0, st["Fp_tooth"]
print(f"static F_p(0): saw-tooth average {st['Fp']:.6g}, highest tooth {st['Fp_tooth']:.6g}")
for vp in ("0.01", "0.1", "1", "10"):
    s = json.load(open(f"pull_{vp}.json"))
    Fp, w = s["Fp"], s["w_at_max"]
    ok = s["status"] == "separated" and Fp > prev
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + f"vp = {vp}: F_p = {Fp:.6g} > previous {prev:.6g}")
    ok = Fp <= sigma_c * w
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + f"vp = {vp}: F_p = {Fp:.6g} <= sigma_c w = {sigma_c * w:.6g} (w = {w:.5g})")
    prev = Fp
raise SystemExit(1 if fail else 0)
PY
