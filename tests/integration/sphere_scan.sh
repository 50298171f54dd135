#!/usr/bin/env bash
# Sphere scene, the paper's claim (supplement, "Hertzian contact geometry";
# spec section 8, last bullet): at small v_p, F_p and W exceed their adiabatic
# values by an amount that grows "roughly like sqrt(v_p)".
#
# Runs, on the grid given (default 128 x 128, L = 0.5, options/sphere-R1.opts
# otherwise):
#   - the adiabatic reference F_p(0), W(0): -mode static (quasi-static
#     pull-off of the relaxed solid, E0, on the same grid: its Fp is the
#     saw-tooth average, W_static = int F dd to separation);
#   - -mode pull at v_p = 1e-4, 3e-4, 1e-3, 3e-3 (IDA, default tolerances;
#     v_p = 1e-2 is left out: there the result depends on the cell size L,
#     docs/sphere.md section 4; below 1e-4 the excess is comparable to the
#     static saw-tooth on these grids);
# prints the table and the least-squares slope of log(F_p - F_p(0)) and of
# log(W - W(0)) against log(v_p) over the scan, and checks:
#   1. every run separated, energy balance |rel| <= 1e-3 (pull_energy.sh);
#   2. F_p and W rise monotonically with v_p and exceed the static values
#      (viscoelastic loss only adds resistance);
#   3. the static reference against JKR (analytic, spec section 7): F_p(0)
#      between 1.5 and 2.0 pi dgamma R0 (the Maugis-Dugdale pull-off lies
#      between the JKR and DMT limits for every Tabor parameter) - on coarse
#      grids lattice trapping adds to it, see docs/sphere.md;
#   4. the verdict: both exponents within [0.35, 0.75], "roughly 1/2". The
#      band is the claim's "roughly", fixed before the scan; measured
#      exponents are in docs/sphere.md (they are not tuned here): 128^2
#      0.600 (F) and 0.581 (W), 256^2 0.588 and 0.561.
# Cost: 66 s CPU measured on 128^2 (the static reference dominated before the
# static solver was sped up: then 3 min); on 256^2 (ARGS
# 0.001953125) at most 5 min CPU (sum of the runs in docs/sphere.md).
# Usage: sphere_scan.sh SNAPOFF_BINARY SOURCE_DIR [DX]
set -euo pipefail
exe=$1
src=$2
dx=${3:-0.00390625}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
opts=(-options_file "$src/options/sphere-R1.opts" -dx "$dx" -quiet)
vps=(1e-4 3e-4 1e-3 3e-3)
"$exe" "${opts[@]}" -mode static -summary static.json
for v in "${vps[@]}"; do
  "$exe" "${opts[@]}" -mode pull -vp "$v" -summary "pull_$v.json"
done
python3 - "${vps[@]}" <<'PY'
import json, math, sys
fail = 0
def check(ok, msg):
    global fail
    print(("ok   " if ok else "FAIL ") + msg)
    fail |= not ok
st = json.load(open("static.json"))
F0, W0 = st["Fp"], st["W_static"]
dg, R0 = st["dgamma"], st["R0"]
FJKR = 1.5 * math.pi * dg * R0
check(1.5 * math.pi * dg * R0 <= F0 <= 2.0 * math.pi * dg * R0,
      f"static F_p(0) = {F0:.6g} = {F0 / FJKR:.4f} JKR, within [JKR, DMT] = [1, 4/3] JKR; W(0) = {W0:.6g}")
rows = []
for v in sys.argv[1:]:
    s = json.load(open(f"pull_{v}.json"))
    check(s["status"] == "separated" and abs(s["energy_balance_rel"]) <= 1e-3,
          f"v_p = {v}: {s['status']}, energy_balance_rel = {s['energy_balance_rel']:.2g}")
    rows.append((float(v), s["Fp"], s["W"], s["a_at_max"], s["v_at_max"], s["steps"], s["fft_pairs"]))
print(f"N = {st['N']}^2, dx = {st['dx']:.6g}, L = {st['L']:g}; F_p(0) = {F0:.6g}, W(0) = {W0:.6g}")
print("v_p        F_p          F_p/F_p(0)  W            W/W(0)   a_at_max  v_at_max   steps  fft_pairs")
for v, F, W, a, vt, n, p in rows:
    print(f"{v:<10.3g} {F:<12.6g} {F / F0:<11.4f} {W:<12.6g} {W / W0:<8.3f} {a:<9.4f} {vt:<10.3g} {n:<6d} {p:g}")
check(all(b[1] > a[1] and b[2] > a[2] for a, b in zip(rows, rows[1:])) and rows[0][1] > F0 and rows[0][2] > W0,
      "F_p and W rise monotonically with v_p, above F_p(0), W(0)")
def slope(xs, ys):
    n = len(xs); mx = sum(xs) / n; my = sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs); sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    b = sxy / sxx
    res = [y - my - b * (x - mx) for x, y in zip(xs, ys)]
    se = math.sqrt(sum(r * r for r in res) / (n - 2) / sxx) if n > 2 else float("nan")
    return b, se
lv = [math.log(r[0]) for r in rows]
if all(r[1] > F0 and r[2] > W0 for r in rows):
    bF, sF = slope(lv, [math.log(r[1] - F0) for r in rows])
    bW, sW = slope(lv, [math.log(r[2] - W0) for r in rows])
    # local exponents between neighbours
    loc = lambda i, j: [(math.log(rows[k + 1][i] - j) - math.log(rows[k][i] - j)) / (lv[k + 1] - lv[k]) for k in range(len(rows) - 1)]
    print("local exponents F:", " ".join(f"{x:.3f}" for x in loc(1, F0)), "  W:", " ".join(f"{x:.3f}" for x in loc(2, W0)))
    check(0.35 <= bF <= 0.75, f"F_p - F_p(0) ~ v_p^{bF:.3f} (+- {sF:.3f}); 'roughly sqrt' band [0.35, 0.75]")
    check(0.35 <= bW <= 0.75, f"W - W(0) ~ v_p^{bW:.3f} (+- {sW:.3f}); 'roughly sqrt' band [0.35, 0.75]")
sys.exit(1 if fail else 0)
PY
