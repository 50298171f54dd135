#!/usr/bin/env bash
# Sphere scene (-geometry sphere, 2-D interface; docs/sphere.md): the
# viscoelastic pull-off runs to separation with IDA at the paper's parameters
# (options/sphere-R1.opts: R0 = 1, E1/E0 = 100, dgamma = 2e-4, gc = 1.473e-3)
# on short grids, L = 0.5: 128 x 128 (dx = 3.9e-3) and 256 x 256
# (dx = 1.95e-3), v_p = 0.01. About 6 + 17 s CPU. Checks and where the
# expected numbers come from:
#  1. status "separated", every CSV value finite, last row F = 0, dim = 2,
#     N = points per side, Fp_static_theory = JKR (3/2) pi dgamma R0 exactly
#     (spec section 7).
#  2. energy balance W = dE_el + dE_int + E_diss (spec section 6; exact for
#     the continuous model, the residual is time-integration + quadrature
#     error): |energy_balance_rel| <= 1e-3, the tolerance of pull_energy.sh
#     (measured 7e-6 and 9e-6).
#  3. initial (force-free, relaxed) contact radius along x, a_0, against the
#     JKR zero-load radius a_0 = (9 pi dgamma R0^2/(2 E0))^(1/3) = 0.14140
#     (analytic): within 3 % (finite Tabor parameter ~2 and the grid; measured
#     +0.005 % on 128^2, +0.95 % on 256^2); and the contact is round: the
#     area #{g < gc/2} dx^2 equals pi a_0^2 within 4 dx/a_0 (pixelation of the
#     boundary; measured 1.7 %, 1.2 %).
#  4. bounds on F_p: above the JKR (adiabatic, infinite Tabor parameter) value
#     1.5 pi dgamma R0: viscoelastic loss only raises F_p, and a finite Tabor
#     parameter raises the adiabatic F_p above JKR toward DMT (2 pi dgamma R0);
#     below the cohesive bound sigma_c * contact area at t_max (spec
#     section 7, in its 2-D form; measured F_p = 0.54 sigma_c A).
#  5. grid convergence at this v_p: F_p and W on 128^2 and 256^2 agree within
#     1e-3 and 3e-3 relative (measured 3.4e-4 and 9.0e-4): the 2-D model
#     converges in dx at the paper's parameters (docs/sphere.md has the
#     512^2 and 1024^2 values).
#  6. snapshots are the cut y = 0 through the tip axis: N rows, x from -L/2
#     in steps of dx, and at t = 0 the relaxed equilibrium sigma_el =
#     sigma_int holds on the cut to 1e-9 sigma_c (the 2-D operator inside the
#     run: sigma_el there is F^-1[|q| E0/2 u~] + <V'>).
#  7. -contact_pc_type deflation (1-D only) is refused with an error naming the option.
# Usage: sphere_pull.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-options_file "$src/options/sphere-R1.opts" -mode pull -vp 0.01 -quiet -pull_output_dd 1e-4)
"$exe" "${args[@]}" -dx 0.00390625 -summary A.json -output A.csv -pull_snapshots snapA
"$exe" "${args[@]}" -dx 0.001953125 -summary B.json -output B.csv
refused=0
if "$exe" "${args[@]}" -dx 0.00390625 -contact_pc_type deflation > refuse.out 2> refuse.err; then refused=1; fi
python3 - "$refused" <<'PY'
import csv, json, math, sys
fail = 0
def check(ok, msg):
    global fail
    print(("ok   " if ok else "FAIL ") + msg)
    fail |= not ok
def table(path):
    rows = [r for r in csv.reader(l for l in open(path) if not l.startswith("#"))]
    col = {n: i for i, n in enumerate(rows[0])}
    return col, [[float(x) for x in r] for r in rows[1:]]
S = {}
for f in ("A", "B"):
    s = S[f] = json.load(open(f + ".json"))
    R0, dg, gc, E0, L, dx = s["R0"], s["dgamma"], s["gc"], s["E0"], s["L"], s["dx"]
    FJKR = 1.5 * math.pi * dg * R0
    a0JKR = (9 * math.pi * dg * R0 ** 2 / (2 * E0)) ** (1 / 3)
    check(s["status"] == "separated" and s.get("dim") == 2 and s["N"] == round(L / dx),
          f"{f}: status {s['status']}, dim {s.get('dim')}, N = {s['N']} per side")
    check(s["Fp_static_theory"] == FJKR, f"{f}: Fp_static_theory = {s['Fp_static_theory']:.10g} = 1.5 pi dgamma R0 = {FJKR:.10g}")
    col, data = table(f + ".csv")
    check(all(math.isfinite(x) for r in data for x in r) and len(data) > 10, f"{f}.csv: {len(data)} rows, all finite")
    check(data[-1][col["F"]] == 0.0, f"{f}.csv: last row F = 0")
    bal = s["energy_balance_rel"]
    check(abs(bal) <= 1e-3, f"{f}: energy_balance_rel = {bal:.3g} (tol 1e-3), W = {s['W']:.6g}, E_diss = {s['E_diss']:.6g}")
    a0 = s["a_0"]
    check(abs(a0 / a0JKR - 1) <= 0.03, f"{f}: a_0 = {a0:.6g}, JKR zero-load radius {a0JKR:.6g}, rel. dev. {a0 / a0JKR - 1:+.3g} (tol 3 %)")
    ar = s["area_0"] / (math.pi * a0 ** 2) - 1
    check(abs(ar) <= 4 * dx / a0, f"{f}: area_0 / (pi a_0^2) - 1 = {ar:+.3g} (tol 4 dx/a_0 = {4 * dx / a0:.3g})")
    Fp, ub = s["Fp"], s["sigma_c_area_at_max"]
    check(FJKR < Fp <= ub, f"{f}: JKR {FJKR:.6g} < F_p = {Fp:.6g} <= sigma_c * area at t_max = {ub:.6g} (F_p/ub = {Fp / ub:.3g})")
a, b = S["A"], S["B"]
for k, tol in (("Fp", 1e-3), ("W", 3e-3)):
    rel = abs(a[k] / b[k] - 1)
    check(rel <= tol, f"grid 128^2 vs 256^2: {k} = {a[k]:.8g} vs {b[k]:.8g}, rel. diff {rel:.3g} (tol {tol:g})")
sc = math.pi * a["dgamma"] / (2 * a["gc"])
for snap in ("t0", "tmax", "rup"):
    try:
        col, data = table(f"snapA_{snap}.csv")
    except OSError as e:
        check(False, f"snapshot {snap}: {e}")
        continue
    xs = [r[col["x"]] for r in data]
    okx = len(data) == a["N"] and all(abs(x - (-0.5 * a["L"] + i * a["dx"])) <= 1e-12 for i, x in enumerate(xs))
    check(okx, f"snapA_{snap}.csv: {len(data)} rows (N = {a['N']}), x = -L/2 + i dx (cut y = 0)")
    if snap == "t0":
        dev = max(abs(r[col["sigma_el"]] - r[col["sigma_int"]]) for r in data)
        check(dev <= 1e-9 * sc, f"snapA_t0.csv: relaxed equilibrium on the cut, max |sigma_el - sigma_int| = {dev:.3g} (tol 1e-9 sigma_c)")
err = open("refuse.err").read().strip().splitlines()
check(sys.argv[1] == "0" and any("-contact_pc_type" in l for l in err), f"-contact_pc_type deflation refused: {err[:1]}")
sys.exit(1 if fail else 0)
PY
