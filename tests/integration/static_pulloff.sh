#!/usr/bin/env bash
# Static (quasi-static) pull-off force of the paper's cylinder scene against
# the continuum short-range formula of spec section 7 (Barquins 1988):
#   F_p(0) = (27 pi dgamma^2 E* R0 / 16)^(1/3)  = 0.08093, 0.16187, 0.32374
# for R0 = 1, 8, 64 (E* = 1, dgamma = 0.01). The expected value is analytic;
# the tolerance is the issue's (0.5 %, 0.15 %, 0.1 %), which must cover the
# discretisation error of the grid the test runs on (dx = 1/1024 for R0 = 1;
# -dx 1/2048 for R0 = 8 and 64, where 1/1024 gives +0.16 % and +0.18 %:
# docs/static-pulloff.md section 4) and the finite range of the cohesive law. The program's own Fp_theory is checked
# against an independent evaluation of the formula here, too.
# With -static_start near_max among the extra options the continuation starts
# just before the maximum and stops past it (docs/static-pulloff.md): then the
# separation check is replaced by "F rose from the start and fell past the
# maximum"; the other checks are the same.
# Usage: static_pulloff.sh SNAPOFF SOURCE_DIR R0 REL_TOL [extra options]
set -euo pipefail
exe=$1 src=$2 R0=$3 tol=$4
shift 4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$exe" -options_file "$src/options/cylinder-R$R0.opts" -mode static -quiet -summary "$tmp/s.json" -output "$tmp/s.csv" "$@"
python3 - "$tmp/s.json" "$R0" "$tol" "$tmp/s.csv" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1])); R0 = float(sys.argv[2]); tol = float(sys.argv[3])
Fth = (27 * math.pi * 0.01**2 * 1.0 * R0 / 16) ** (1 / 3)
fail = 0
def check(name, ok, msg):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + name + ": " + msg)
check("Fp_theory", abs(s["Fp_theory"] - Fth) < 1e-12 * Fth, f"{s['Fp_theory']:.12g} vs independent {Fth:.12g}")
dev = (s["Fp"] - Fth) / Fth
check("Fp", abs(dev) < tol, f"Fp = {s['Fp']:.8g}, continuum {Fth:.8g}, rel. dev {dev:+.4%} (tol {tol:.2%})")
# the located tooth top refines the sampled series: not below its best point
rows = [l.split(",") for l in open(sys.argv[4]) if not l.startswith("#")]
F = [float(r[2]) for r in rows[1:]]
check("Fp_tooth >= sampled max", s["Fp_tooth"] >= max(F) - 1e-12, f"located {s['Fp_tooth']:.10g}, best sampled {max(F):.10g}")
# the average lies below the tooth top, by less than one tooth height, and the
# tooth height is the spec's "about 0.2 %" or less (spec section 9)
th = s["tooth_height"]
check("envelope below tooth top", s["Fp_tooth"] - th <= s["Fp"] <= s["Fp_tooth"], f"Fp = {s['Fp']:.8g}, Fp_tooth = {s['Fp_tooth']:.8g}, tooth height {th:.3g}")
check("tooth height", 0 <= th < 5e-3 * Fth, f"{th / Fth:.3%} of F_p (< 0.5 %)")
if s.get("static_start", "forcefree") == "forcefree":
    check("separated", F[-1] == 0.0, f"last F = {F[-1]}")
else:  # -static_start near_max stops once F has fallen past the maximum
    check("stopped past the maximum", 0.0 < F[-1] < max(F) and F[0] < max(F), f"first F = {F[0]:.8g}, last F = {F[-1]:.8g}, best {max(F):.8g}")
# half-width at the maximum near the continuum b_c (the g = gc/2 points sit
# slightly outside the contact of a short-range law): within 10 %
bc = (2 * 0.01 * R0**2 / math.pi) ** (1 / 3)
check("b_at_Fp", abs(s["b_at_Fp"] / bc - 1) < 0.1, f"b = {s['b_at_Fp']:.6g}, continuum b_c = {bc:.6g}")
sys.exit(1 if fail else 0)
PY
