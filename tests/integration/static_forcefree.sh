#!/usr/bin/env bash
# -static_forcefree load (the default: one solve under load control at F = 0,
# include/snapoff/static.h) against the second method, -static_forcefree
# bracket (displacement control, F(z) = 0 by bracketing and regula falsi, the
# method of releases <= 0.5). Where both land on the same lattice-trapped
# equilibrium they must agree to the static tolerance: z0 and the initial
# energies E_el_0, E_int_0 to 1e-8 relative (measured: 7e-11 at R0 = 1,
# 5e-10 at R0 = 8 on dx = 1/256), F_p of the pull that follows to 1e-7
# (measured 3e-9); and each must be force free: |F(t = 0)| <= 1e-9 x the
# continuum pull-off force (measured 2e-11). Scenes: the R0 = 1 scene of the
# regression references (options/cylinder-R1.opts) and R0 = 8 on a coarse
# grid (dx = 1/256, gc by the lattice rule). On the R0 = 8 scene at
# dx = 1/1024 the two methods land on neighbouring lattice-trapped minima
# (z0 differs by 0.2 %; docs/numerics.md section 6): not a case for this test.
# Cost: about 4 s.
# Usage: static_forcefree.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() { # name method scene...
  local name=$1 method=$2
  shift 2
  (cd "$src" && "$exe" "$@" -mode pull -vp 10 -fftw_measure 0 -static_forcefree "$method" -quiet -output "$tmp/$name.csv" -summary "$tmp/$name.json")
}
for m in load bracket; do
  run "r1_$m" "$m" -options_file options/cylinder-R1.opts
  run "r8_$m" "$m" -R0 8 -L 32 -dx 0.00390625 -gc_lattice_rule -E1 100
done
python3 - "$tmp" <<'PY'
import json, sys, csv
tmp = sys.argv[1]
fail = 0
def check(ok, what):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + what)
def F0(name):
    rows = [r for r in open(f"{tmp}/{name}.csv") if not r.startswith("#")]
    rd = csv.DictReader(rows)
    return float(next(rd)["F"])
for sc in ("r1", "r8"):
    a, b = (json.load(open(f"{tmp}/{sc}_{m}.json")) for m in ("load", "bracket"))
    for k, tol in (("z0", 1e-8), ("E_el_0", 1e-8), ("E_int_0", 1e-8), ("Fp", 1e-7)):
        rel = abs(a[k] - b[k]) / abs(b[k])
        check(rel <= tol, f"{sc}: {k} load {a[k]!r}, bracket {b[k]!r}: rel. diff {rel:.2e} (tol {tol:g})")
    for m, s in (("load", a), ("bracket", b)):
        f0 = F0(f"{sc}_{m}")
        check(abs(f0) <= 1e-9 * s["Fp_static_theory"], f"{sc} {m}: F(t = 0) = {f0:.3g}, |F| <= 1e-9 x {s['Fp_static_theory']:.4g}")
        check(s["status"] == "separated", f"{sc} {m}: status {s['status']}")
    print(f"     {sc}: force-free CPU load {a['forcefree_cpu_s']:.2f} s, bracket {b['forcefree_cpu_s']:.2f} s (not asserted)")
sys.exit(1 if fail else 0)
PY
