#!/usr/bin/env bash
# The static solver's trust-region minimiser on the Fourier coefficients
# (-static_tao_modes true, the default) against the same minimiser on the
# field (false). The coefficients are an orthonormal transform of the field
# (SnapSpectralToModes), so every iterate, dot product and trust radius is
# the same up to rounding: the expected values are the second method's (the
# field run), and the tolerances are 50-100x the differences measured on this
# grid (R0 = 1 scene at dx = 1/256: F_p 4e-12, W_static 2.5e-12, Fp_tooth
# 1.5e-11 relative; z0 identical, the same trust-region iteration count to
# 0.2 %). A rounding difference that sent the minimiser to another
# lattice-trapped minimum would move F_p by ~1e-4 and fail here.
# With the Fourier-diagonal preconditioner the coefficients save the
# preconditioner's transform pair: a CG iteration costs one pair instead of
# two, so the FFT pair count must fall below 0.6 of the field run's (measured
# 0.561; the rest is the Newton polishing and the continuation, unchanged).
# With -contact_spd_pc_type woodbury the mode-space apply goes through the
# field (one pair more per apply) and must give the field run's numbers.
# Usage: static_tao_modes.sh SNAPOFF SOURCE_DIR
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() { "$exe" -options_file "$src/options/cylinder-R1.opts" -mode static -quiet -dx 0.00390625 -fftw_measure false -summary "$tmp/$1.json" "${@:2}"; }
run modes -static_tao_modes true
run field -static_tao_modes false
run modes_wb -static_tao_modes true -contact_spd_pc_type woodbury
run field_wb -static_tao_modes false -contact_spd_pc_type woodbury
python3 - "$tmp" <<'PY'
import json, sys
d = {k: json.load(open(f"{sys.argv[1]}/{k}.json")) for k in ("modes", "field", "modes_wb", "field_wb")}
fail = 0
def check(name, ok, msg):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + name + ": " + msg)
for a, b in (("modes", "field"), ("modes_wb", "field_wb")):
    for key, tol in (("Fp", 2e-10), ("W_static", 2e-10), ("Fp_tooth", 1e-9), ("z0", 1e-12)):
        x, y = d[a][key], d[b][key]
        rel = abs(x - y) / abs(y)
        check(f"{a} {key}", rel <= tol, f"{x:.15g} against {y:.15g} ({b}): rel. diff {rel:.2g} (tol {tol:g})")
    ta, tb = d[a]["tao_iters"], d[b]["tao_iters"]
    check(f"{a} trust-region iterations", abs(ta - tb) <= 0.02 * tb, f"{ta} against {tb}")
r = d["modes"]["fft_pairs"] / d["field"]["fft_pairs"]
check("FFT pairs, fourier", r < 0.6, f"{d['modes']['fft_pairs']:.0f} against {d['field']['fft_pairs']:.0f}: ratio {r:.3f} (< 0.6)")
sys.exit(1 if fail else 0)
PY
