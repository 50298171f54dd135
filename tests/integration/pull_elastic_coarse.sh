#!/usr/bin/env bash
# Elastic limit on a coarse grid, in the default suite (tests/integration/
# pull_elastic.sh is the same check at dx = 1/512 under the label long): the
# dynamic pull of a purely elastic solid (-rheology elastic, and sls_maxwell
# with E1 = E0) at a slow vp = 0.01 against the quasi-static pull-off force of
# `snapoff -mode static` on the same scene (a second method: continuation in
# the indenter height, no time integration, no rheology).
# Tolerance: the lattice-trapping saw-tooth (spec section 9) defines F_p on a
# grid only to within one tooth; the static solver's Fp_tooth is the highest
# tooth top it meets and the pull's F_p the highest it passes through, so
# |F_p(pull) - Fp_tooth| <= tooth_height, the tooth height the static run
# reports for this grid: 5.31e-4 = 6.6e-3 Fp_tooth. Measured: 1.76e-4
# (elastic) and 1.64e-4 (sls_maxwell, E1 = E0) relative, i.e. 1.41e-5 and
# 1.31e-5 absolute, 38x and 40x inside the tolerance.
# Scene: dx = 1/256 (N = 1024) with -gc_lattice_rule, vp = 0.01: about 7 s in all.
# Usage: pull_elastic_coarse.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
scene=(-dx 0.00390625 -gc_lattice_rule -vp 0.01 -quiet)
"$exe" "${scene[@]}" -mode static -summary S.json
"$exe" "${scene[@]}" -mode pull -rheology elastic -summary E.json
"$exe" "${scene[@]}" -mode pull -rheology sls_maxwell -E1 1 -summary M.json
python3 - S.json E.json M.json <<'PY'
import json, sys
st = json.load(open(sys.argv[1]))
x, tooth = float(st["Fp_tooth"]), float(st["tooth_height"])
fail = 0 if 0 < tooth < 0.02 * x else 1
print(f"{'ok  ' if not fail else 'FAIL'} static: Fp_tooth {x:.10g}, tooth height {tooth:.3g} = {tooth / x:.3g} Fp_tooth")
for f, name in zip(sys.argv[2:], ("elastic", "sls_maxwell E1=E0")):
    s = json.load(open(f))
    y = float(s["Fp"])
    ok = abs(x - y) <= tooth and s["status"] == "separated"
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} Fp: static {x:.10g}, pull ({name}) {y:.10g}, diff {abs(x - y):.3g} = {abs(x - y) / x:.3g} rel. "
          f"(tol: tooth height {tooth:.3g}), status {s['status']}")
sys.exit(1 if fail else 0)
PY
