#!/usr/bin/env bash
# The fine scan and the golden section of the maximum with the edge-shift
# predictor (-static_scan_predict, -static_golden_predict, default true)
# against the same without it (the second method: each scan point continued
# from the last scan state, each golden trial from its bracket point, where
# the trust-region minimiser slides each contact edge across every lattice
# well). The predictor acts only where the edges move by more than
# -static_shift_margin cells per scan interval: at R0 = 64 with the default
# 64 points (about 3 cells), not at R0 = 1 or 8 (below one cell). Here R0 = 8,
# near_max start, with 8 scan points (about 6 cells per interval), so that
# it acts on a scene of a few seconds.
# What must hold:
# - the predicted run starts scan points from the prediction
#   (scan_predictions > 0), the other never;
# - Fp_tooth (the highest tooth top, from the golden section and the scan)
#   the same to 1e-9 relative (measured identical);
# - Fp, the least-squares envelope through the scan's points, within half a
#   tooth height of the old run's: a scan point that ends on the neighbouring
#   lattice-trapped state (one cell further in; either method does so now
#   and then: docs/numerics.md) moves that sample by up to one tooth height
#   and the fit by the point's leverage, below 1/2 for one of 8 points
#   (measured 3.4e-6 = 0.04 tooth heights);
# - fewer trust-region iterations in all: < 0.95x the old run's (measured
#   417 against 479, 0.87x);
# - the golden section's predictor on top (run 'new' against 'scan', which
#   has the scan's predictor alone): golden trials predicted, Fp_tooth (a
#   tooth top, where the section ends) within one tooth height (a trial
#   that ends on the neighbouring trapped state finds the neighbouring top;
#   measured +0.29 h: the predicted trials end on the outermost states more
#   often and find a higher top, docs/numerics.md), Fp within h/2 (measured
#   0.12 h), fewer trust-region iterations (measured 401 against 417).
# Usage: static_scan_predict.sh SNAPOFF SOURCE_DIR
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() { "$exe" -options_file "$src/options/cylinder-R8.opts" -mode static -static_start near_max -static_fine_n 8 -quiet -fftw_measure false \
  -summary "$tmp/$1.json" "${@:2}"; }
run old -static_scan_predict false -static_golden_predict false
run scan -static_golden_predict false
run new
python3 - "$tmp" <<'PY'
import json, sys
d = {k: json.load(open(f"{sys.argv[1]}/{k}.json")) for k in ("old", "scan", "new")}
fail = 0
def check(name, ok, msg):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + name + ": " + msg)
o, n, g = d["old"], d["scan"], d["new"]
check("scan predictions", n["scan_predictions"] > 0 and o["scan_predictions"] == 0, f"{n['scan_predictions']} scan points predicted, {o['scan_predictions']} without")
rel = abs(n["Fp_tooth"] - o["Fp_tooth"]) / o["Fp_tooth"]
check("Fp_tooth", rel <= 1e-9, f"{n['Fp_tooth']:.15g} against {o['Fp_tooth']:.15g}: rel. diff {rel:.2g} (tol 1e-9)")
h = o["tooth_height"]
diff = abs(n["Fp"] - o["Fp"])
check("Fp (envelope)", 0 < h and diff <= 0.5 * h, f"{n['Fp']:.12g} against {o['Fp']:.12g}: diff {diff:.3g} = {diff / h:.3g} tooth heights (tol 0.5, h = {h:.3g})")
check("trust-region iterations", n["tao_iters"] < 0.95 * o["tao_iters"], f"{n['tao_iters']} against {o['tao_iters']} (< 0.95x)")
check("golden predictions", g["golden_predictions"] > 0 and n["golden_predictions"] == 0, f"{g['golden_predictions']} trials predicted, {n['golden_predictions']} without")
dt = abs(g["Fp_tooth"] - n["Fp_tooth"])
check("golden Fp_tooth", dt <= h, f"{g['Fp_tooth']:.12g} against {n['Fp_tooth']:.12g}: diff {dt:.3g} = {dt / h:.3g} tooth heights (tol 1)")
df = abs(g["Fp"] - n["Fp"])
check("golden Fp (envelope)", df <= 0.5 * h, f"{g['Fp']:.12g} against {n['Fp']:.12g}: diff {df:.3g} = {df / h:.3g} tooth heights (tol 0.5)")
check("golden trust-region iterations", g["tao_iters"] < n["tao_iters"], f"{g['tao_iters']} against {n['tao_iters']}")
sys.exit(1 if fail else 0)
PY
