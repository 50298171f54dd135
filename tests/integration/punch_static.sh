#!/usr/bin/env bash
# Flat punches (-geometry line_punch, circular_punch; docs/punch.md): the
# relaxed quasi-static pull-off (-mode static) against the closed forms of
# src/geometry/punch.c, and the theory hooks in -mode theory. About 15 s CPU.
# Where the expected numbers and tolerances come from:
#  1. -mode theory: the line punch's periodic-cell P_p = sqrt(2 E* dgamma L
#     tan(pi rho0/L)), d = P_p (2/(pi E*)) ln(1/sin(pi rho0/L)), W = P_p d/2
#     and the circular punch's isolated (Kendall) F_p = sqrt(8 pi E* dgamma
#     rho0^3), d = F_p/(2 rho0 E*), recomputed here (to 1e-12); both limits
#     (relaxed, instantaneous modulus) give the same W.
#  2. line punch, L = 4, rho0 ~ 0.1 (rho0/dx a half-integer, so the discrete
#     face is exactly [-rho0, rho0]: face_area = 2 rho0 exactly), g_c by the
#     lattice rule at dx = 1/1024 (A: g_c = 0.0175) and 1/4096 (B: 0.00876).
#     The remaining deviation from the continuum is the cohesive zone's, of
#     relative size l_cz/rho0 with l_cz = 4 E* g_c^2/(pi^2 dgamma) (13 dx by
#     the lattice rule), so it falls 4x per halving of g_c^2, i.e. per 4x in
#     dx here. Measured (docs/punch.md, grid study): F_p -4.42 % (A), -1.17 %
#     (B), -0.31 % (dx = 1/16384); d_max -0.57 %, -0.06 %; W -4.15 %, -1.01 %.
#     Checks: F_p below the continuum (a finite zone opens before the
#     maximum: lowers F_p) by at most 6 % (A) and 1.6 % (B); the deviation
#     falls at least 3x from A to B (ratio 4 expected, 3.8 measured); the
#     Richardson extrapolation in g_c^2, F_B + (F_B - F_A)/3, within 0.3 % of
#     the closed form (measured -0.08 %); d_max within 1 % (A) and 0.2 % (B);
#     W, the work up to the snap, within 6 % (A) and 1.5 % (B), extrapolated
#     within 0.5 %.
#  3. the start is the exact force-free state: z0 = 0 (no search); at F_p
#     the contact is the whole face but for the cohesive zones at its edges
#     (the g = g_c/2 tips lie within l_cz/2 of the edges: measured 4.5 dx =
#     0.35 l_cz at both grids; the crack starts only at the maximum) and the
#     pull-off is one snap (separated within one continuation step).
#  4. refusals, before anything is written: a cell below the punch rule
#     (line L < 24 rho0), -static_forcefree load with a punch, -rho0 <= 0,
#     -rho0 given to the cylinder (unused option).
#  5. circular punch at 128^2 and 256^2: F_p below the closed form, the
#     deviation falling >= 1.4x per halving of dx (measured 1.61x; -37 % and
#     -23 %: these grids are pre-asymptotic, docs/punch.md section 3), the
#     discrete face within 1 % of pi rho0^2.
# Usage: punch_static.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
"$exe" -mode theory -geometry line_punch -rho0 0.1 -L 4 -E1 100 -summary TL.json -quiet
"$exe" -mode theory -geometry circular_punch -rho0 0.125 -L 1 -E1 100 -summary TC.json -quiet
"$exe" -mode static -geometry line_punch -L 4 -dx 0.0009765625 -rho0 0.10009765625 -summary A.json -quiet
"$exe" -mode static -geometry line_punch -L 4 -dx 0.000244140625 -rho0 0.0999755859375 -gc_lattice_rule -summary B.json -quiet
"$exe" -mode static -geometry circular_punch -rho0 0.125 -L 1 -dx 0.0078125 -gc_lattice_rule -summary C1.json -quiet
"$exe" -mode static -geometry circular_punch -rho0 0.125 -L 1 -dx 0.00390625 -gc_lattice_rule -summary C2.json -quiet
refuse() { # name, then the arguments: must fail with one line naming the option, and write nothing
  local name=$1 opt=$2
  shift 2
  if "$exe" "$@" -summary "R_$name.json" > "R_$name.out" 2> "R_$name.err"; then echo "FAIL $name: accepted"; return 1; fi
  if [ -e "R_$name.json" ]; then echo "FAIL $name: wrote its summary"; return 1; fi
  if ! grep -q -- "$opt" "R_$name.err"; then echo "FAIL $name: stderr does not name $opt:"; cat "R_$name.err"; return 1; fi
  echo "ok   refused $name: $(head -c 200 "R_$name.err" | head -1)"
}
rc=0
refuse small_cell "-L" -mode static -geometry line_punch -rho0 0.2 -L 4 || rc=1
refuse forcefree_load "-static_forcefree" -mode static -geometry line_punch -rho0 0.1 -L 4 -static_forcefree load || rc=1
refuse rho0_negative "-rho0" -mode static -geometry circular_punch -rho0 -1 -L 1 -dx 0.03125 || rc=1
refuse rho0_cylinder "-rho0" -mode static -geometry cylinder -rho0 0.1 || rc=1
python3 - "$rc" <<'PY'
import json, math, sys
fail = int(sys.argv[1])
def check(ok, msg):
    global fail
    print(("ok   " if ok else "FAIL ") + msg)
    fail |= not ok
def close(a, b, tol):
    return abs(a - b) <= tol * abs(b)
# 1. theory
t = json.load(open("TL.json"))
r0, L, dg = 0.1, 4.0, 0.01
for sfx, E in (("_relaxed", 1.0), ("_instant", 100.0)):
    x = math.pi * r0 / L
    P = math.sqrt(2 * E * dg * L * math.tan(x))
    d = P * 2 / (math.pi * E) * math.log(1 / math.sin(x))
    check(close(t["Fp_theory" + sfx], P, 1e-12) and close(t["d_max_theory" + sfx], d, 1e-12) and close(t["W_theory" + sfx], P * d / 2, 1e-12),
          f"theory line{sfx}: P_p {t['Fp_theory' + sfx]:.10g} = {P:.10g}, d {t['d_max_theory' + sfx]:.10g} = {d:.10g}, W = P d/2")
    Pi = math.sqrt(2 * math.pi * E * dg * r0)
    check(close(t["Fp_isolated" + sfx], Pi, 1e-12), f"theory line{sfx}: isolated P_p {t['Fp_isolated' + sfx]:.10g} = sqrt(2 pi E dgamma rho0) = {Pi:.10g}")
check(close(t["W_theory_relaxed"], t["W_theory_instant"], 1e-12), "theory line: W(v_p -> 0) = W(v_p -> inf)")
t = json.load(open("TC.json"))
r0 = 0.125
for sfx, E in (("_relaxed", 1.0), ("_instant", 100.0)):
    F = math.sqrt(8 * math.pi * E * dg * r0 ** 3)
    check(close(t["Fp_isolated" + sfx], F, 1e-12) and close(t["d_max_isolated" + sfx], F / (2 * r0 * E), 1e-12),
          f"theory circular{sfx}: Kendall F_p {t['Fp_isolated' + sfx]:.10g} = {F:.10g}, d = F/(2 rho0 E*) = {F / (2 * r0 * E):.10g}")
check(close(t["W_theory_relaxed"], t["W_theory_instant"], 1e-12), "theory circular: W(v_p -> 0) = W(v_p -> inf)")
# 2. line punch static against the periodic-cell closed form
A, B = json.load(open("A.json")), json.load(open("B.json"))
for n, s, tF, td, tW in (("A", A, 0.06, 0.01, 0.06), ("B", B, 0.016, 0.002, 0.015)):
    dF, dd, dW = s["Fp_rel_dev"], s["d_max_rel_dev"], s["W_rel_dev"]
    check(-tF <= dF < 0, f"{n}: F_p = {s['Fp']:.8g}, theory {s['Fp_theory']:.8g}, rel. dev. {dF:+.4g} in [-{tF}, 0)")
    check(abs(dd) <= td, f"{n}: d_max = {s['d_max']:.8g}, theory {s['d_max_theory']:.8g}, rel. dev. {dd:+.4g} (tol {td})")
    check(abs(dW) <= tW, f"{n}: W = {s['W_static']:.8g}, theory {s['W_theory']:.8g}, rel. dev. {dW:+.4g} (tol {tW})")
    check(s["face_area"] == 2 * s["rho0"], f"{n}: face_area {s['face_area']:.12g} = 2 rho0 (rho0/dx a half-integer)")
    check(s["z0"] == 0 and s.get("F_start", 0) == 0, f"{n}: force-free start z0 = {s['z0']}")
    lcz = 4 * s["E0"] * s["gc"] ** 2 / (math.pi ** 2 * s["dgamma"])
    inset = (2 * s["rho0"] - s["w_at_Fp"]) / 2
    check(0 <= inset <= lcz / 2, f"{n}: the g = g_c/2 tips at F_p lie {inset:.4g} inside the face edges, within the cohesive zone (<= l_cz/2 = {lcz / 2:.4g})")
    check(s["d_sep"] >= s["d_max"] and s["d_sep"] - s["d_max"] <= s["d_max"] / 40 * 1.0001,
          f"{n}: separated within one step after the maximum (d_sep {s['d_sep']:.6g}, d_max {s['d_max']:.6g})")
ratio = A["Fp_rel_dev"] / B["Fp_rel_dev"]
check(ratio >= 3, f"F_p deviation falls {ratio:.3g}x from g_c = {A['gc']:.4g} to {B['gc']:.4g} (>= 3; ~ g_c^2 gives 4)")
for k, kth, tol in (("Fp", "Fp_theory", 0.003), ("W_static", "W_theory", 0.005)):
    # extrapolate in g_c^2 (B has g_c^2 / 4): x_inf = x_B + (x_B - x_A)/3, relative to each run's own theory
    ra, rb = A[k] / A[kth], B[k] / B[kth]
    ext = rb + (rb - ra) / 3 - 1
    check(abs(ext) <= tol, f"{k}: Richardson extrapolation in g_c^2: rel. dev. {ext:+.4g} (tol {tol})")
# 5. circular punch, 2-D, 128^2 and 256^2 (rho0 = 16 and 32 dx, L = 8 rho0):
# far from the closed form on these grids (zone l_cz/rho0 = 0.8, 0.4), but
# converging toward it (docs/punch.md section 3: -37 %, -23 %, -13 %, -7.4 %
# at 128^2 ... 1024^2)
C1, C2 = json.load(open("C1.json")), json.load(open("C2.json"))
for n, s in (("C1", C1), ("C2", C2)):
    check(s["z0"] == 0 and s["Fp"] < s["Fp_theory"] and abs(s["face_area"] / s["face_area_nominal"] - 1) <= 0.01,
          f"{n}: z0 = 0, F_p {s['Fp']:.6g} < periodic closed form {s['Fp_theory']:.6g}, face_area/pi rho0^2 - 1 = {s['face_area'] / s['face_area_nominal'] - 1:+.3g} (tol 1 %)")
r = C1["Fp_rel_dev"] / C2["Fp_rel_dev"]
check(r >= 1.4, f"circular F_p deviation {C1['Fp_rel_dev']:+.4g} (128^2) -> {C2['Fp_rel_dev']:+.4g} (256^2): falls {r:.3g}x (>= 1.4; measured 1.61)")
sys.exit(1 if fail else 0)
PY
