#!/usr/bin/env bash
# The static continuation's edge-shift predictor (-static_shift_predict) and
# the final-snap shortcut (-static_separated_shortcut) against the
# continuation without them (the second method: the session-11 algorithm,
# which slides each contact edge across every lattice well with the
# trust-region minimiser). Both change only how a solve reaches its
# equilibrium, not which one the continuation follows, on this scene: every
# continuation state, the tooth top and the separation step are the same
# lattice-trapped states, so F_p, Fp_tooth, W_static, z0 and d_sep agree to
# rounding (measured on the R0 = 1 scene: F_p 5e-12, Fp_tooth 3e-13, W_static
# 1.2e-11 relative, z0 and d_sep identical); the tolerances are ~100x that. A
# prediction that sent a solve to a neighbouring trapped state would move
# Fp_tooth and W_static by ~1e-5 or more and fail here. (At R0 = 8 two of
# the hundred continuation states end one cell inward of the old run's:
# W_static -2.7e-5, F_p unchanged; docs/numerics.md.)
# Cost: the trust-region iterations must fall to < 0.85 of the old run's
# (measured 0.80).
# At R0 = 1 the in-solve test stops the final slide too (8 iterations
# fewer); with a second argument 'R8' the test also runs the
# R0 = 8 scene (2 x ~20 s) with and without it: the same F_p, Fp_tooth,
# W_static, d_sep (the separated state is the slide's end either way;
# tolerances as above), final_snap 'separated_shortcut_in_solve' (the
# minimiser's in-solve test stopped the slide, before any iteration cap),
# and >= 50 trust-region iterations fewer (measured 1805 against 1958; with
# the caps alone, before session 16, 1823 after 3 caps of 78).
# Usage: static_shift.sh SNAPOFF SOURCE_DIR [R8]
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() { "$exe" -options_file "$src/options/cylinder-R1.opts" -mode static -quiet -fftw_measure false -summary "$tmp/$1.json" "${@:2}"; }
run old -static_shift_predict false -static_separated_shortcut false
run shift -static_separated_shortcut false
run new
r8=${3:-}
if [ "$r8" = R8 ]; then
  run8() { "$exe" -options_file "$src/options/cylinder-R8.opts" -mode static -quiet -fftw_measure false -summary "$tmp/$1.json" "${@:2}"; }
  run8 r8_noshort -static_separated_shortcut false
  run8 r8_new
fi
python3 - "$tmp" "$r8" <<'PY'
import json, sys, os
d = {k: json.load(open(f"{sys.argv[1]}/{k}.json")) for k in ("old", "shift", "new", "r8_noshort", "r8_new") if os.path.exists(f"{sys.argv[1]}/{k}.json")}
fail = 0
def check(name, ok, msg):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + name + ": " + msg)
for a in ("shift", "new"):
    for key, tol in (("Fp", 1e-9), ("Fp_tooth", 1e-10), ("W_static", 1e-9), ("z0", 1e-12), ("d_sep", 1e-12)):
        x, y = d[a][key], d["old"][key]
        rel = abs(x - y) / abs(y)
        check(f"{a} {key}", rel <= tol, f"{x:.15g} against {y:.15g} (old): rel. diff {rel:.2g} (tol {tol:g})")
t = {k: d[k]["tao_iters"] for k in d}
check("trust-region iterations", t["new"] < 0.85 * t["old"], f"{t['new']} against {t['old']} (< 0.85x)")
if sys.argv[2] == "R8":
    a, b = d["r8_new"], d["r8_noshort"]
    for key, tol in (("Fp", 1e-12), ("Fp_tooth", 1e-12), ("W_static", 1e-12), ("d_sep", 1e-12)):
        rel = abs(a[key] - b[key]) / abs(b[key])
        check(f"R0 = 8 shortcut {key}", rel <= tol, f"{a[key]:.15g} against {b[key]:.15g} without it: rel. diff {rel:.2g} (tol {tol:g})")
    check("R0 = 8 final snap", a["final_snap"] == "separated_shortcut_in_solve" and b["final_snap"] == "minimiser",
          f"{a['final_snap']}, {b['final_snap']} without the shortcut")
    check("R0 = 8 shortcut saves iterations", a["tao_iters"] <= b["tao_iters"] - 50, f"{a['tao_iters']} against {b['tao_iters']} without it")
sys.exit(1 if fail else 0)
PY
