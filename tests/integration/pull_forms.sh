#!/usr/bin/env bash
# The two exact time-domain forms of the standard three-element solid (spec
# section 3), -rheology sls_kelvin and -rheology sls_maxwell, describe the same
# E(omega); the pull-off must therefore give the same F_p and W up to the
# integration error. Expected: agreement to 1e-6 relative at -ida_rtol 1e-9
# (measured: 2e-8 in F_p, 4e-9 in W). The default regularisation eta depends
# only on the relaxation time at fixed u, min tau_i/(-d_i), which is tau E0/E1
# for both forms, so both runs use the same eta (checked too).
# Cheap scene: dx = 1/512 (N = 2048) with -gc_lattice_rule (gc follows dx),
# E1/E0 = 100, vp = 0.1: about 5 s per run.
# Usage: pull_forms.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -vp 0.1 -ida_rtol 1e-9 -quiet)
"$exe" "${args[@]}" -rheology sls_maxwell -summary M.json
"$exe" "${args[@]}" -rheology sls_kelvin -summary K.json
python3 - M.json K.json <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
fail = 0
for k, tol in (("Fp", 1e-6), ("W", 1e-6), ("reg_eta", 1e-14)):
    x, y = float(a[k]), float(b[k])
    rel = abs(x - y) / max(abs(x), abs(y), 1e-300)
    ok = rel <= tol
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} {k}: maxwell {x:.12g}, kelvin {y:.12g}, rel. diff {rel:.3g} (tol {tol:g})")
for f, s in ((sys.argv[1], a), (sys.argv[2], b)):
    if s["status"] != "separated":
        print(f"FAIL {f}: status {s['status']}")
        fail = 1
sys.exit(1 if fail else 0)
PY
