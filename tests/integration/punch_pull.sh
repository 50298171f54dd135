#!/usr/bin/env bash
# Flat punch pulls (docs/punch.md section 4): the two limits of W(v_p) for
# the line punch (-geometry line_punch, rho0 = 160.5 dx = 0.1567, L = 4,
# dx = 1/1024, E1/E0 = 10), each against a second method on the same grid.
# About 8 s CPU. Expected values and tolerances:
#  1. elastic pull (the DAE, -rheology elastic) against the static solver
#     (continuation, fold located by bisection), at E0 (P0, S0) and at
#     E* = E1 = 10 (P1, S1): F_p to 1e-4 (measured 9e-6, 5e-6); W to 5e-3:
#     the pull's regularised snap adds a little work beyond the fold
#     (measured 8e-4, 1.7e-3).
#  2. v_p -> 0: the viscoelastic pull at v_p = 1e-6 against the elastic E0
#     pull: F_p to 1e-3, W to 2 % (measured 1.6e-4 and 6.7e-3; the excess
#     falls ~4-6x per decade of v_p: 3.8e-2 at 1e-5, 0.15 at 1e-4).
#  3. v_p -> inf: v_p = 1e3 against the elastic E1 pull: F_p to 1e-4, W to
#     5e-3 (measured 3.6e-5, 1.0e-3).
#  4. in between, v_p = 0.03: W at least 2x both limits (measured 3.0x,
#     3.6x): the maximum of W(v_p) of the supplement's argument.
#  5. every pull separated, energy balance |energy_balance_rel| <= 1e-3 (the
#     tolerance of pull_energy.sh), the summary carries the adiabatic theory
#     of both limits with W_theory_relaxed = W_theory_instant (E*-free).
# On this grid the zone at E1 (l_cz/rho0 = 0.79) is not short: the two
# elastic W differ by 17 %; the continuum equality of the limits is shown
# on the finer scene of docs/punch.md (scripts/punch-sweep.sh).
# Usage: punch_pull.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
g=(-geometry line_punch -rho0 0.15673828125 -L 4 -dx 0.0009765625 -quiet)
"$exe" "${g[@]}" -mode static -summary S0.json
"$exe" "${g[@]}" -mode pull -rheology elastic -summary P0.json
"$exe" "${g[@]}" -mode static -E0 10 -E1 10 -summary S1.json
"$exe" "${g[@]}" -mode pull -rheology elastic -E0 10 -E1 10 -summary P1.json
"$exe" "${g[@]}" -mode pull -E1 10 -vp 1e-6 -summary Vs.json
"$exe" "${g[@]}" -mode pull -E1 10 -vp 0.03 -summary Vm.json
"$exe" "${g[@]}" -mode pull -E1 10 -vp 1e3 -summary Vf.json
python3 - <<'PY'
import json, math, sys
fail = 0
def check(ok, msg):
    global fail
    print(("ok   " if ok else "FAIL ") + msg)
    fail |= not ok
J = {n: json.load(open(n + ".json")) for n in ("S0", "P0", "S1", "P1", "Vs", "Vm", "Vf")}
for n in ("P0", "P1", "Vs", "Vm", "Vf"):
    s = J[n]
    check(s["status"] == "separated" and abs(s["energy_balance_rel"]) <= 1e-3,
          f"{n}: {s['status']}, energy_balance_rel {s['energy_balance_rel']:.3g} (tol 1e-3), F_p {s['Fp']:.7g}, W {s['W']:.7g}")
    check(all(math.isfinite(s[k]) and s[k] > 0 for k in ("Fp_theory_relaxed", "Fp_theory_instant", "W_theory_relaxed", "W_theory_instant", "face_area")),
          f"{n}: theory of both limits in the summary (W_theory {s['W_theory_relaxed']:.6g})")
    check(abs(s["W_theory_relaxed"] / s["W_theory_instant"] - 1) <= 1e-12, f"{n}: W_theory_relaxed = W_theory_instant")
def rel(a, b):
    return a / b - 1
for p, st, tF, tW in (("P0", "S0", 1e-4, 5e-3), ("P1", "S1", 1e-4, 5e-3)):
    dF, dW = rel(J[p]["Fp"], J[st]["Fp"]), rel(J[p]["W"], J[st]["W_static"])
    check(abs(dF) <= tF and abs(dW) <= tW, f"elastic pull {p} vs static {st}: F_p {dF:+.3g} (tol {tF}), W {dW:+.3g} (tol {tW})")
for v, e, tF, tW, what in (("Vs", "P0", 1e-3, 2e-2, "v_p = 1e-6 vs elastic E0"), ("Vf", "P1", 1e-4, 5e-3, "v_p = 1e3 vs elastic E1")):
    dF, dW = rel(J[v]["Fp"], J[e]["Fp"]), rel(J[v]["W"], J[e]["W"])
    check(abs(dF) <= tF and abs(dW) <= tW, f"{what}: F_p {dF:+.3g} (tol {tF}), W {dW:+.3g} (tol {tW})")
m = J["Vm"]["W"]
check(m >= 2 * J["Vs"]["W"] and m >= 2 * J["Vf"]["W"],
      f"W(0.03) = {m:.6g} >= 2 x W(1e-6) = {2 * J['Vs']['W']:.6g} and 2 x W(1e3) = {2 * J['Vf']['W']:.6g}")
sys.exit(1 if fail else 0)
PY
