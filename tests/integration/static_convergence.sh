#!/usr/bin/env bash
# Order of convergence of the static pull-off force F_p(0) in the grid
# spacing, g_c held fixed (spec section 1: same physics, other numerics).
# Convergence study: F_p at dx = 1/256, 1/512, 1/1024 for the R0 = 1 cylinder;
# observed order p = log2((F_256 - F_512)/(F_512 - F_1024)), F_p the saw-tooth
# average. Measured (docs/validation.md): p = 2.68 on 256-512-1024 and 2.42 on
# 512-1024-2048, with the differences shrinking monotonically.
# The test asserts monotone convergence and 1.8 <= p <= 3.2 (second order is
# what the smooth cohesive law and the exact spectral operator lead one to
# expect; the saw-tooth of lattice trapping adds noise of ~0.2 % at
# dx = 1/1024, spec section 9), and that the Richardson-extrapolated limit is
# within 0.2 % of the continuum short-range formula (a finite-range effect:
# Tabor parameter ~4).
# Usage: static_convergence.sh SNAPOFF SOURCE_DIR
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for n in 256 512 1024; do
  dx=$(python3 -c "print(1/$n)")
  "$exe" -options_file "$src/options/cylinder-R1.opts" -mode static -dx "$dx" -quiet -summary "$tmp/s$n.json"
done
python3 - "$tmp" <<'PY'
import json, math, sys
F = [json.load(open(f"{sys.argv[1]}/s{n}.json"))["Fp"] for n in (256, 512, 1024)]
Fth = (27 * math.pi * 0.01**2 / 16) ** (1 / 3)
d1, d2 = F[0] - F[1], F[1] - F[2]
fail = 0
print("Fp(dx) =", ", ".join(f"{f:.8g}" for f in F), f"; continuum {Fth:.8g}")
ok = d1 > 0 and d2 > 0 and abs(d2) < abs(d1)
fail |= not ok
print(("ok   " if ok else "FAIL ") + f"monotone: differences {d1:.4g}, {d2:.4g}")
p = math.log2(d1 / d2) if d1 > 0 and d2 > 0 else float("nan")
ok = 1.8 <= p <= 3.2
fail |= not ok
print(("ok   " if ok else "FAIL ") + f"observed order p = {p:.3f} (expected 1.8..3.2)")
Finf = F[2] - d2 / (2**p - 1) if ok else float("nan")
ok = abs(Finf / Fth - 1) < 2e-3
fail |= not ok
print(("ok   " if ok else "FAIL ") + f"Richardson limit {Finf:.8g}, rel. dev. from continuum {Finf / Fth - 1:+.4%} (tol 0.2 %)")
sys.exit(1 if fail else 0)
PY
