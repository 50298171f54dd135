#!/usr/bin/env bash
# Stability at the extremes (issue 4, item 5): the "ci" subset of
# bench/extremes.sh (43 runs; R0 = 1 cylinder, options/cylinder-R1.opts),
# label long. Full results and the derivation of the expectations:
# docs/robustness.md, section "Stability at the extremes".
#
# Asserts (the issue's criterion, no reference values needed):
#  1. implicit (ida, ts) at E1/E0 in {100, 1e4} x v_p in {1e-4, 0.1, 100} x
#     rtol in {1e-2, 1e-6, 1e-10} (without the two long corners v_p = 1e-4,
#     rtol = 1e-10): every run ends "separated" with exit status 0;
#  2. explicit (gfmd paper, exponential): every run either separates or exits
#     non-zero with the stability message (set-up refusal "...is linearly
#     stable for gain gamma..." naming -gfmd_dt or -gfmd_lpf, or the run-time
#     monitor "explicit scheme unstable ... reduce -gfmd_dt or raise
#     -gfmd_lpf"); no other failure, no timeout. The runs that are unstable on
#     purpose (no filter at gamma = 1.12; the same with -gfmd_check 0; paper at
#     dt = 0.05 > its limit 0.018 for E1/E0 = 1e4) must stop with that message:
#     separating there would mean the check or the monitor let an unstable
#     scheme produce numbers (docs/gfmd.md: without the monitor the unfiltered
#     paper run "separated" with F_p = 0.41 and an energy error of 5e3);
#  3. second method: where both ida and ts ran at rtol 1e-10, F_p and W agree
#     to 1e-5 relative (measured: at most 5.2e-7 in F_p, 1.1e-6 in W; see
#     docs/robustness.md).
# Cost: about 10 min of CPU time (580 s; the two ts runs at rtol 1e-2,
# v_p = 1e-4 take 330 s of it), two runs at a time (NP 2).
# Usage: extremes.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rc=0
bash "$src/bench/extremes.sh" -b "$exe" -o "$tmp" -j 2 -s ci -t 1800 > "$tmp/bench.log" 2>&1 || rc=$?
echo "bench/extremes.sh -s ci: exit $rc (1 = some outcome not the expected one; checked below)"
[[ -f $tmp/extremes.csv ]] || { echo "FAIL: no extremes.csv"; cat "$tmp/bench.log"; exit 1; }
python3 - "$tmp/extremes.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
fail = 0
def report(ok, msg):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + msg)
report(len(rows) >= 40, f"{len(rows)} runs in the ci subset")
for r in rows:
    what = " ".join(x for x in (r["integrator"], f"E1/E0 = {r['E1']}", f"v_p = {r['vp']}", ("rtol " + r["rtol"]) if r["rtol"] else "", r["setting"]) if x)
    if r["integrator"] in ("ida", "ts"):
        report(r["outcome"] == "separated", f"{what}: {r['outcome']}" + (f" ({r['message'][:150]})" if r["message"] else "")
               + (f", F_p = {float(r['Fp']):.7g}" if r["Fp"] else ""))
    else:
        msg = r["message"]
        clear = ("-gfmd_dt" in msg or "-gfmd_lpf" in msg) and ("linearly stable" in msg or "explicit scheme unstable" in msg)
        if r["expected"] == "stability":
            report(r["outcome"] == "stability" and clear, f"{what} (unstable on purpose): {r['outcome']}: {msg[:160]}")
        else:
            ok = r["outcome"] == "separated" or (r["outcome"] == "stability" and clear)
            report(ok, f"{what}: {r['outcome']}" + (f": {msg[:160]}" if msg else f", F_p = {float(r['Fp']):.7g}"))
by = {(r["integrator"], r["E1"], r["vp"], r["rtol"]): r for r in rows}
for (integ, e1, vp, rtol), r in sorted(by.items()):
    if integ != "ida" or rtol != "1e-10":
        continue
    t = by.get(("ts", e1, vp, rtol))
    if not t or r["outcome"] != "separated" or t["outcome"] != "separated":
        continue
    for k in ("Fp", "W"):
        a, b = float(r[k]), float(t[k])
        rel = abs(a - b) / abs(a)
        report(rel <= 1e-5, f"ida vs ts at rtol 1e-10, E1/E0 = {e1}, v_p = {vp}: {k} {a:.10g} vs {b:.10g}, rel. diff {rel:.1e} (tol 1e-5)")
sys.exit(1 if fail else 0)
PY
