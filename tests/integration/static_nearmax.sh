#!/usr/bin/env bash
# Near-maximum start of the static pull-off (-static_start near_max) against
# the full continuation from the force-free state (second method, same scene).
#
# Why they must agree: under displacement control each contact edge stays on
# its grid site until that site becomes unstable, then hops; after the first
# hop of each edge the receding branch no longer remembers where it started.
# So both runs follow the same saw-tooth branch across the maximum; what may
# differ is which tooth tops the continuation samples meet (the sample grids
# z0 + k dz and z_start + k dz are offset), hence which tooth top the
# golden-section search refines and where the fine-scan window is centred.
# Tolerance, derived from the saw-tooth of height h (the full run's
# tooth_height): Fp, the maximum of a parabola fitted to a scan of several
# teeth, moves with the window's phase by at most about h/(2 n) for n teeth
# in the window; with n >= 2 that is h/4. Fp_tooth: neighbouring tooth tops
# near the maximum differ by the envelope's change over one tooth, far below
# h; we allow h/4 as well. Measured (docs/static-pulloff.md): R0 = 1,
# |dFp| = 0.03 h, |dFp_tooth| = 0.01 h; R0 = 8, 0.02 h and 0.04 h.
# Also checked: the summary names the start and omits z0, d_max, d_sep,
# W_static (not computed without the force-free state); the start lies on the
# rising branch (b_start >= 1.05 b_c, F_start below the maximum); the near_max
# run needs fewer FFT pairs; a start asked for too close to the maximum
# (-static_start_b 1.06 relaxes to b ~ 1.09 b_c, still before it) or far back
# (2.0) gives the same Fp within the same tolerance, and the located tooth
# top z_at_Fp within 2 continuation steps (the bracket of the best sample).
# Usage: static_nearmax.sh SNAPOFF SOURCE_DIR R0 [extra options for both runs]
set -euo pipefail
exe=$1 src=$2 R0=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
opts=(-options_file "$src/options/cylinder-R$R0.opts" -mode static -quiet "$@")
"$exe" "${opts[@]}" -summary "$tmp/ff.json"
"$exe" "${opts[@]}" -static_start near_max -summary "$tmp/nm.json" -output "$tmp/nm.csv"
"$exe" "${opts[@]}" -static_start near_max -static_start_b 1.06 -summary "$tmp/nm106.json"
"$exe" "${opts[@]}" -static_start near_max -static_start_b 2.0 -summary "$tmp/nm200.json"
# -static_state makes no sense without the force-free state: refused
if "$exe" "${opts[@]}" -static_start near_max -static_state "$tmp/x.bin" -summary "$tmp/bad.json" > "$tmp/bad.log" 2>&1; then
  echo "FAIL near_max with -static_state accepted"
  exit 1
fi
grep -q "static_state" "$tmp/bad.log" || { echo "FAIL no message naming -static_state"; cat "$tmp/bad.log"; exit 1; }
echo "ok   near_max with -static_state refused"
python3 - "$tmp" "$R0" <<'PY'
import json, math, sys
d = sys.argv[1]; R0 = float(sys.argv[2])
ff = json.load(open(d + "/ff.json")); nm = json.load(open(d + "/nm.json"))
fail = 0
def check(name, ok, msg):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + name + ": " + msg)
h = ff["tooth_height"]
bc = (2 * 0.01 * R0**2 / math.pi) ** (1 / 3)
dz = 2.3 * bc**2 / R0 / 40  # default continuation step (-static_dz 0)
check("start keys", ff["static_start"] == "forcefree" and nm["static_start"] == "near_max"
      and nm["force_free_state"] == "not computed", f"{ff['static_start']}, {nm['static_start']}, {nm['force_free_state']}")
check("no z0-relative keys", all(k not in nm for k in ("z0", "d_max", "d_sep", "W_static", "d_max_envelope"))
      and all(k in ff for k in ("z0", "d_max", "d_sep", "W_static")), "near_max omits z0, d_max, d_sep, W_static")
check("start before the maximum", nm["b_start"] >= 1.05 * bc and nm["F_start"] < nm["Fp_tooth"] - h,
      f"b_start = {nm['b_start']:.5g} = {nm['b_start'] / bc:.3f} b_c, F_start = {nm['F_start']:.6g} < Fp_tooth - h = {nm['Fp_tooth'] - h:.6g}")
for name, f in (("default start", nm), ("start_b 1.06", json.load(open(d + "/nm106.json"))), ("start_b 2.0", json.load(open(d + "/nm200.json")))):
    dF, dT = f["Fp"] - ff["Fp"], f["Fp_tooth"] - ff["Fp_tooth"]
    check(f"Fp, {name}", abs(dF) <= h / 4, f"{f['Fp']:.9g} vs forcefree {ff['Fp']:.9g}: diff {dF:+.3g} = {dF / h:+.3f} h (tol h/4, h = {h:.3g})")
    check(f"Fp_tooth, {name}", abs(dT) <= h / 4, f"{f['Fp_tooth']:.9g} vs forcefree {ff['Fp_tooth']:.9g}: diff {dT:+.3g} = {dT / h:+.3f} h (tol h/4)")
    # same absolute z frame (mean of u zero) in both runs; the tooth top lies in
    # the 2 dz bracket of the highest sample, which the flat top lets move
    check(f"z_at_Fp, {name}", abs(f["z_at_Fp"] - ff["z_at_Fp"]) < 2 * dz,
          f"{f['z_at_Fp']:.7g} vs {ff['z_at_Fp']:.7g} (tol 2 dz = {2 * dz:.3g})")
check("cheaper", nm["fft_pairs"] < ff["fft_pairs"], f"FFT pairs {nm['fft_pairs']:.0f} (near_max) vs {ff['fft_pairs']:.0f} (forcefree)")
# the near_max CSV rises from the start to the maximum, then falls (stops past it)
rows = [l.split(",") for l in open(d + "/nm.csv") if not l.startswith("#")][1:]
F = [float(r[2]) for r in rows]
k = F.index(max(F))
check("rises, then stops past the maximum", k >= 2 and F[-1] < F[k] and F[0] < F[k] and F[-1] > 0,
      f"{len(F)} rows, maximum sample at row {k}, first {F[0]:.6g}, last {F[-1]:.6g}")
sys.exit(1 if fail else 0)
PY
