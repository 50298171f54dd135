#!/usr/bin/env bash
# -mode pull output contract, on a coarse scene (dx = 1/256, -gc_lattice_rule):
#  1. a complete run: status "separated", the summary keys of the brief, CSV
#     rows at exactly the requested spacing -pull_output_dd in d (rows k dd,
#     plus the initial row and the separation row), d increasing, F = 0 at the
#     end (every g >= gc: complete separation is exact), W > 0, Fp the maximum
#     of the F column (within the refinement, Fp >= max F of the rows), and
#     Fp > the static continuum F_p(0) (viscoelastic enhancement at E1/E0 = 100);
#  2. a bad -ida_* value is refused before any file is created;
#  3. a run stopped by -pull_dmax exits != 0 with one error line naming t, d, F,
#     and still writes its CSV rows and a summary with "status": "failed".
# Usage: pull_output.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
scene=(-mode pull -dx 0.00390625 -gc_lattice_rule -vp 0.1 -quiet)
"$exe" "${scene[@]}" -pull_output_dd 0.005 -summary ok.json -output ok.csv
rc=0
"$exe" "${scene[@]}" -ida_rtol -1 -summary bad.json -output bad.csv 2> bad.err || rc=$?
if [[ $rc -eq 0 || -e bad.json || -e bad.csv ]]; then echo "FAIL: -ida_rtol -1 accepted or files created (rc $rc)"; exit 1; fi
grep -q -- "-ida_rtol" bad.err || { echo "FAIL: error does not name -ida_rtol: $(cat bad.err)"; exit 1; }
echo "ok   -ida_rtol -1 refused: $(cat bad.err)"
rc=0
"$exe" "${scene[@]}" -pull_dmax 0.05 -summary fail.json -output fail.csv 2> fail.err || rc=$?
[[ $rc -ne 0 ]] || { echo "FAIL: -pull_dmax 0.05 run exited 0"; exit 1; }
[[ $(wc -l < fail.err) -eq 1 ]] || { echo "FAIL: more than one error line:"; cat fail.err; exit 1; }
grep -q "t = .*F = " fail.err || { echo "FAIL: error line does not say where: $(cat fail.err)"; exit 1; }
echo "ok   -pull_dmax stop: $(cat fail.err)"
python3 - <<'PY'
import csv, json, math, sys
fail = 0
def check(ok, msg):
    global fail
    print(("ok   " if ok else "FAIL ") + msg)
    fail |= not ok
s = json.load(open("ok.json"))
keys = ["Fp", "t_max", "d_max", "w_at_max", "v_at_max", "W", "t_rup", "d_rup", "steps", "rejected_steps",
        "newton_iters", "krylov_iters", "residual_evals", "fft_pairs", "wall_s", "cpu_s", "R0", "E0", "E1", "vp",
        "rheology", "integrator", "rtol", "status"]
missing = [k for k in keys if k not in s]
check(not missing, f"summary keys present (missing: {missing})")
check(s["status"] == "separated", f"status {s['status']}")
# cpu_s: user + system CPU of the whole process (getrusage, set-up included): positive and finite
check(0 < s["cpu_s"] < 1e6, f"cpu_s = {s['cpu_s']} positive and finite")
rows = [r for r in csv.reader(l for l in open("ok.csv") if not l.startswith("#"))]
head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
col = {n: i for i, n in enumerate(head)}
d = [r[col["d"]] for r in data]
F = [r[col["F"]] for r in data]
check(all(math.isfinite(x) for r in data for x in r), "all CSV values finite")
check(all(b > a for a, b in zip(d, d[1:])), "d strictly increasing")
inner = d[1:-1]
check(all(abs(x / 0.005 - round(x / 0.005)) < 1e-9 for x in inner), "rows at multiples of -pull_output_dd 0.005")
check(len(inner) == int(s["d_sep"] / 0.005 + 1e-9), f"{len(inner)} rows for d_sep = {s['d_sep']}")
check(F[-1] == 0.0 and data[-1][col["gmin"]] >= float(s["gc"]), "F = 0 exactly, gmin >= gc at the end")
check(s["W"] > 0 and s["Fp"] >= max(F) * (1 - 1e-12), f"W = {s['W']:.6g} > 0, Fp = {s['Fp']:.8g} >= max F rows = {max(F):.8g}")
check(s["Fp"] > 1.5 * s["Fp_static_theory"], f"Fp = {s['Fp']:.5g} > 1.5 x static F_p(0) = {s['Fp_static_theory']:.5g}")
check(0 < s["d_max"] < s["d_rup"] <= s["d_sep"], f"0 < d_max {s['d_max']:.5g} < d_rup {s['d_rup']:.5g} <= d_sep {s['d_sep']:.5g}")
f = json.load(open("fail.json"))
check(f["status"] == "failed" and "failure" in f and "Fp" in f, "failed run: status failed, failure text, partial results")
fr = [l for l in open("fail.csv") if not l.startswith("#")]
check(len(fr) > 2, f"failed run: {len(fr) - 1} CSV rows written")
sys.exit(1 if fail else 0)
PY
