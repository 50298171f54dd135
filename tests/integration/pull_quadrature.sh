#!/usr/bin/env bash
# -pull_quadrature (issue 12 item 1): the integrals over each accepted step
# (W = vp int F dt, the dissipation E_diss) by the corrected trapezoid rule
# on the step ends (hermite, the default with IDA) against the 3-point
# Gauss-Legendre rule on the dense output (gauss3, the rule before session 8;
# a second quadrature of the same steps).
# Scene (as tests/integration/pull_energy.sh): dx = 1/512 (N = 2048),
# -gc_lattice_rule, E1/E0 = 100, v_p = 0.1, -ida_rtol 1e-7 (2228 steps,
# ~0.7 s per run).
# Checks:
#  1. the summary names the rule (auto -> hermite with ida);
#  2. the rule does not change the integration: same steps, F_p identical
#     (the maximum search does not depend on the rule);
#  3. the rules agree to within the integration error: W to 1e-5 relative
#     (measured 3.2e-7), E_diss to 5e-5 (measured 8.7e-7 since session 9,
#     when the step ends took IDA's own y_n, y'_n; 2.3e-6 before), t_rup to
#     1e-4 (measured 0);
#  4. the energy balance closes with both: |energy_balance_rel| <= 3e-5
#     (measured +3.4e-7 gauss3, -5.0e-7 hermite; their opposite signs show the
#     residual is quadrature error at kinks of F(t), where a point crosses
#     g_c, bracketed by the two rules);
#  5. hermite with the energies is refused with -integrator gfmd (no second
#     derivative of the dense output), with a message that names the option.
# Usage: pull_quadrature.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -vp 0.1 -ida_rtol 1e-7 -quiet -fftw_measure false -static_state ff.state)
"$exe" "${args[@]}" -summary A.json
"$exe" "${args[@]}" -pull_quadrature hermite -summary H.json
"$exe" "${args[@]}" -pull_quadrature gauss3 -summary G.json
fail=0
if "$exe" "${args[@]}" -integrator gfmd -pull_quadrature hermite -summary X.json > refuse.txt 2>&1; then
  echo "FAIL -integrator gfmd -pull_quadrature hermite was not refused"
  fail=1
elif grep -q -- "-pull_quadrature hermite" refuse.txt; then
  echo "ok   gfmd + hermite refused: $(grep -m1 -- '-pull_quadrature' refuse.txt | cut -c1-160)"
else
  echo "FAIL gfmd + hermite refused without naming the option:"
  cat refuse.txt
  fail=1
fi
python3 - <<'PY' || fail=1
import json, sys
A, H, G = (json.load(open(f)) for f in ("A.json", "H.json", "G.json"))
bad = 0
def check(ok, msg):
    global bad
    print(("ok   " if ok else "FAIL ") + msg)
    bad |= not ok
check(A["quadrature"] == "hermite" and H["quadrature"] == "hermite" and G["quadrature"] == "gauss3",
      f"quadrature keys: auto -> {A['quadrature']}, hermite -> {H['quadrature']}, gauss3 -> {G['quadrature']}")
check(A["W"] == H["W"], f"auto is hermite: W {A['W']!r} = {H['W']!r}")
for s, n in ((H, "hermite"), (G, "gauss3")):
    check(s["status"] == "separated", f"{n}: status {s['status']}")
check(H["steps"] == G["steps"], f"same steps: {H['steps']} and {G['steps']}")
check(abs(H["Fp"] / G["Fp"] - 1) <= 1e-12, f"F_p: {H['Fp']!r} and {G['Fp']!r}")
for k, tol in (("W", 1e-5), ("E_diss", 5e-5), ("t_rup", 1e-4)):
    d = abs(H[k] / G[k] - 1)
    check(d <= tol, f"{k}: hermite {H[k]:.12g}, gauss3 {G[k]:.12g}, rel. diff {d:.2e} (tol {tol:g})")
for s, n in ((H, "hermite"), (G, "gauss3")):
    b = s["energy_balance_rel"]
    check(abs(b) <= 3e-5, f"{n}: energy_balance_rel {b:+.2e} (tol 3e-5)")
sys.exit(bad)
PY
exit $fail
