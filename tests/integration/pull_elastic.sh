#!/usr/bin/env bash
# Elastic limit: a purely elastic solid (-rheology elastic, and E1 = E0 with
# sls_maxwell) pulled slowly reproduces the quasi-static pull-off force of
# `snapoff -mode static` on the same scene within 1e-3 relative. Both follow the
# same branch of equilibria through the lattice-trapping saw-tooth (spec
# section 9: F_p is defined only to ~0.2 % by that saw-tooth; the static
# solver's Fp_tooth is the highest tooth top it meets, the dynamic pull's F_p
# the highest it passes through; measured difference 1.5e-5 (elastic) and
# 6e-6 (sls_maxwell, E1 = E0)).
# Scene: dx = 1/512 with -gc_lattice_rule, vp = 0.01 (~50 s in all).
# Usage: pull_elastic.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
scene=(-dx 0.001953125 -gc_lattice_rule -vp 0.01 -quiet)
"$exe" "${scene[@]}" -mode static -summary S.json
"$exe" "${scene[@]}" -mode pull -rheology elastic -summary E.json
"$exe" "${scene[@]}" -mode pull -rheology sls_maxwell -E1 1 -summary M.json
python3 - S.json E.json M.json <<'PY'
import json, sys
st = json.load(open(sys.argv[1]))
fail = 0
for f, name in zip(sys.argv[2:], ("elastic", "sls_maxwell E1=E0")):
    s = json.load(open(f))
    x, y = float(st["Fp_tooth"]), float(s["Fp"])  # both follow the saw-tooth to a tooth top
    rel = abs(x - y) / x
    ok = rel <= 1e-3 and s["status"] == "separated"
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} Fp: static {x:.10g}, pull ({name}) {y:.10g}, rel. diff {rel:.3g} (tol 1e-3), status {s['status']}")
sys.exit(1 if fail else 0)
PY
