#!/usr/bin/env bash
# -pull_checkpoint / -pull_restart and SIGTERM/SIGINT (issue 13 item 3;
# docs/robustness.md, "Checkpoint and restart"):
#  1. -integrator gfmd (explicit, its whole state in the checkpoint): a pull
#     killed with SIGTERM mid-run exits 143, its summary says "status":
#     "interrupted", the checkpoint is there and no temporary file is left;
#     the restarted run's summary equals the uninterrupted run's to 1e-10
#     relative in every number but the timings (measured: identical), and its
#     CSV rows equal the uninterrupted ones (measured: identical);
#  2. SIGINT: exit 130, "interrupted_by": "SIGINT";
#  3. -integrator ida: the checkpoint holds IDA's history and the DAE's
#     preconditioner state, so the restart continues step for step: every
#     number of the summary but the timings within 1e-10 relative of the
#     uninterrupted run's (measured: identical), the same steps, Newton and
#     Krylov iterations, and the same CSV rows (tests/integration/
#     pull_restart_ida.sh restarts at chosen steps, other scenes, 2 ranks);
#  4. a checkpoint of another scene (-vp 0.2) is refused with one line naming
#     -pull_restart, before anything is written (earlier files unchanged).
# Usage: pull_checkpoint.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
gfmd=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -vp 0.1 -rheology sls_maxwell -integrator gfmd -gfmd_dt 5e-4 -quiet -fftw_measure false)
ida=(-mode pull -dx 0.00390625 -gc_lattice_rule -vp 0.1 -quiet -fftw_measure false)

# kill NAME SIGNAL ARGS...: starts the run with a checkpoint after every step,
# waits for the first checkpoint, then a little, then sends the signal;
# returns the exit status
killed() {
  local name=$1 sig=$2
  shift 2
  rm -f "$name.ck"
  "$exe" "$@" -summary "$name.json" -output "$name.csv" -pull_checkpoint "$name.ck" -pull_checkpoint_interval 0 &
  local pid=$! rc=0
  for _ in $(seq 500); do [[ -e $name.ck ]] && break; sleep 0.02; done
  sleep 0.2
  kill -"$sig" $pid
  wait $pid || rc=$?
  echo $rc
}

"$exe" "${gfmd[@]}" -summary g_full.json -output g_full.csv
rc=$(killed g_int TERM "${gfmd[@]}")
[[ $rc -eq 143 ]] || { echo "FAIL: SIGTERM: exit status $rc, not 143"; exit 1; }
[[ -s g_int.ck ]] || { echo "FAIL: no checkpoint after SIGTERM"; exit 1; }
if ls ./*.tmp* > /dev/null 2>&1; then echo "FAIL: temporary files left: $(ls ./*.tmp*)"; exit 1; fi
echo "ok   SIGTERM: exit 143, checkpoint $(stat -c %s g_int.ck) bytes, no temporary file"
"$exe" "${gfmd[@]}" -summary g_rs.json -output g_rs.csv -pull_restart g_int.ck
rc=$(killed g_sigint INT "${gfmd[@]}")
[[ $rc -eq 130 ]] || { echo "FAIL: SIGINT: exit status $rc, not 130"; exit 1; }
echo "ok   SIGINT: exit 130"

"$exe" "${ida[@]}" -summary i_full.json -output i_full.csv
rc=$(killed i_int TERM "${ida[@]}")
[[ $rc -eq 143 ]] || { echo "FAIL: SIGTERM (ida): exit status $rc, not 143"; exit 1; }
"$exe" "${ida[@]}" -summary i_rs.json -output i_rs.csv -pull_restart i_int.ck

echo previous > pre.csv
echo previous > pre.json
rc=0
"$exe" "${ida[@]}" -vp 0.2 -summary pre.json -output pre.csv -pull_restart i_int.ck 2> other.err || rc=$?
[[ $rc -ne 0 ]] || { echo "FAIL: a checkpoint of another scene (-vp 0.2) was accepted"; exit 1; }
[[ $(wc -l < other.err) -eq 1 ]] || { echo "FAIL: refusal is not one line:"; cat other.err; exit 1; }
grep -q -- "-pull_restart" other.err && grep -q "vp" other.err || { echo "FAIL: refusal does not name -pull_restart and vp: $(cat other.err)"; exit 1; }
[[ $(cat pre.csv) == previous && $(cat pre.json) == previous ]] || { echo "FAIL: earlier files touched by the refused restart"; exit 1; }
echo "ok   other scene refused: $(cat other.err)"

python3 - <<'PY'
import csv, json, sys
fail = 0
def check(ok, msg):
    global fail
    print(("ok   " if ok else "FAIL ") + msg)
    fail |= not ok
def rows(f):
    return [r for r in csv.reader(l for l in open(f) if not l.startswith("#"))]
timing = {"wall_s", "cpu_s", "wall_static_s", "forcefree_wall_s", "forcefree_cpu_s", "forcefree_solve_wall_s", "forcefree_solve_cpu_s", "program"}
for name, sig in (("g_int", "SIGTERM"), ("g_sigint", "SIGINT"), ("i_int", "SIGTERM")):
    s = json.load(open(name + ".json"))
    check(s["status"] == "interrupted" and s["interrupted_by"] == sig, f"{name}: status {s['status']}, by {s.get('interrupted_by')}")
# 1. gfmd: the restarted run is the uninterrupted one
a, b = json.load(open("g_full.json")), json.load(open("g_rs.json"))
check(set(a) == set(b), f"gfmd restart: same summary keys (differ: {set(a) ^ set(b)})")
worst, wk = 0.0, None
for k in a:
    if k in timing or k not in b:
        continue
    if isinstance(a[k], (int, float)) and not isinstance(a[k], bool):
        r = abs(a[k] - b[k]) / max(abs(a[k]), 1e-300) if a[k] != b[k] else 0.0
        if r > worst:
            worst, wk = r, k
    else:
        check(a[k] == b[k], f"gfmd restart: {k} = {b[k]} (uninterrupted {a[k]})") if a[k] != b[k] else None
check(worst <= 1e-10, f"gfmd restart: every number within 1e-10 relative (largest difference {worst:.2e} in {wk})")
ra, rb = rows("g_full.csv"), rows("g_rs.csv")
same = len(ra) == len(rb) and all(abs(float(x) - float(y)) <= 1e-10 * max(abs(float(x)), 1e-300) for p, q in zip(ra[1:], rb[1:]) for x, y in zip(p, q))
check(ra[0] == rb[0] and same, f"gfmd restart: the {len(rb) - 1} CSV rows equal the uninterrupted run's ({len(ra) - 1})")
check(b["steps"] == a["steps"], f"gfmd restart: {b['steps']} steps in all, as uninterrupted ({a['steps']})")
# 3. ida: the same pull, step for step
a, b = json.load(open("i_full.json")), json.load(open("i_rs.json"))
for k in ("Fp", "W", "E_diss", "t_sep"):
    r = abs(a[k] - b[k]) / abs(a[k])
    check(r <= 1e-10, f"ida restart: {k} = {b[k]:.10g}, uninterrupted {a[k]:.10g} (rel {r:.1e} <= 1e-10)")
worst, wk = 0.0, None
for k in a:
    if k in timing or k not in b or not isinstance(a[k], (int, float)) or isinstance(a[k], bool):
        continue
    r = abs(a[k] - b[k]) / max(abs(a[k]), 1e-300) if a[k] != b[k] else 0.0
    if r > worst:
        worst, wk = r, k
check(worst <= 1e-10, f"ida restart: every number within 1e-10 relative (largest difference {worst:.2e} in {wk})")
for k in ("steps", "newton_iters", "krylov_iters", "pc_setups"):
    check(a[k] == b[k], f"ida restart: {k} = {b[k]}, uninterrupted {a[k]}")
check(rows("i_rs.csv") == rows("i_full.csv"), f"ida restart: the {len(rows('i_rs.csv')) - 1} CSV rows equal the uninterrupted run's")
ri, rf = rows("i_int.csv"), rows("i_full.csv")
rr = rows("i_rs.csv")
n = len(ri) - 1
check(n >= 2 and ri[1:] == rf[1:1 + n] and rr[1:1 + n] == ri[1:], f"ida restart: the {n} rows before the checkpoint are the uninterrupted run's, kept by the restart")
check(b["status"] == "separated" and json.load(open("i_int.json"))["steps"] < a["steps"], "ida: interrupted mid-run, the restart separates")
sys.exit(1 if fail else 0)
PY
