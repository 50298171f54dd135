#!/usr/bin/env bash
# -integrator gfmd (the explicit GFMD reference, docs/gfmd.md) against IDA on
# the cheap scene of pull_forms.sh (dx = 1/512, -gc_lattice_rule, E1/E0 = 100,
# vp = 0.1, sls_maxwell).
#
# Reference: IDA at -ida_rtol 1e-8. GFMD is first order in its fixed step, so
# the test is a step-halving study rather than one tolerance:
#  1. -gfmd_variant exponential at dt = 5e-4 and 2.5e-4: the error of F_p and
#     W must halve (ratio e(dt)/e(dt/2) in [1.6, 2.4]), the finer run must be
#     within 5e-4 (F_p) and 2.5e-3 (W) of IDA (measured: 3.4e-4 and 1.5e-3,
#     i.e. rel. error = 1.34 dt in F_p and 6.1 dt in W), and the Richardson
#     extrapolation 2 X(dt/2) - X(dt) must agree with IDA to 1e-4 (measured
#     2e-5 in both): that is what shows the two methods converge to the same
#     solution and not merely to nearby ones.
#  2. -gfmd_variant paper (the paper's form, no filter) at dt = 5e-4 and
#     2.5e-4: same ratio test, finer run within 6e-3 (F_p) and 7e-3 (W) of IDA
#     (measured 3.9e-3 and 4.6e-3), Richardson within 2e-4.
#  3. Refusals (exit != 0, one stderr line naming the option): an unsupported
#     rheology, a step outside the stable range of the paper variant.
# Cost: about 5 s (IDA) + 4 GFMD runs of 2-4 s.
# Usage: pull_gfmd.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -vp 0.1 -rheology sls_maxwell -quiet)
"$exe" "${args[@]}" -ida_rtol 1e-8 -summary ida.json
for v in exponential paper; do
  "$exe" "${args[@]}" -integrator gfmd -gfmd_variant $v -gfmd_dt 5e-4 -summary ${v}_1.json
  "$exe" "${args[@]}" -integrator gfmd -gfmd_variant $v -gfmd_dt 2.5e-4 -summary ${v}_2.json
done
python3 - <<'PY'
import json, sys
ida = json.load(open("ida.json"))
fail = 0
tol = {"exponential": {"Fp": 5e-4, "W": 2.5e-3, "rich": 1e-4}, "paper": {"Fp": 6e-3, "W": 7e-3, "rich": 2e-4}}
for v in ("exponential", "paper"):
    a, b = (json.load(open(f"{v}_{i}.json")) for i in (1, 2))
    for s, f in ((a, "dt"), (b, "dt/2")):
        if s["status"] != "separated":
            print(f"FAIL {v} {f}: status {s['status']}")
            fail = 1
    for k in ("Fp", "W"):
        x0 = float(ida[k])
        e1, e2 = (float(a[k]) - x0) / x0, (float(b[k]) - x0) / x0
        ratio = e1 / e2 if e2 != 0 else float("inf")
        rich = (2 * float(b[k]) - float(a[k]) - x0) / x0
        for ok, what in ((1.6 <= ratio <= 2.4, f"error ratio e(dt)/e(dt/2) = {ratio:.3f} (first order: 2, accepted [1.6, 2.4])"),
                         (abs(e2) <= tol[v][k], f"rel. error at dt/2 = {e2:.3e} (tol {tol[v][k]:g}; at dt {e1:.3e})"),
                         (abs(rich) <= tol[v]["rich"], f"Richardson 2X(dt/2)-X(dt) vs IDA {rich:.3e} (tol {tol[v]['rich']:g})")):
            fail |= not ok
            print(f"{'ok  ' if ok else 'FAIL'} {v} {k}: {what}")
sys.exit(1 if fail else 0)
PY
# refusals: nonzero exit, exactly one stderr line naming the option
refuse() {
  local want=$1
  shift
  if "$exe" "$@" >out.txt 2>err.txt; then
    echo "FAIL accepted: $*"
    exit 1
  fi
  if [ "$(wc -l <err.txt)" -ne 1 ] || ! grep -q -- "$want" err.txt; then
    echo "FAIL refusal of '$*' should be one stderr line naming $want; got:"
    cat err.txt
    exit 1
  fi
  echo "ok   refused ($want): $(cat err.txt)"
}
refuse "rheology 'prony'" "${args[@]}" -integrator gfmd -rheology prony -prony_E 10,89 -prony_tau 0.01,0.1
refuse "-gfmd_dt" "${args[@]}" -integrator gfmd -gfmd_dt 3
refuse "-gfmd_lpf" "${args[@]}" -integrator gfmd -gfmd_lpf -1
