#!/usr/bin/env bash
# scripts/sweep.sh (docs/sweeps.md): a sweep collects what the single runs
# give, resumes without redoing finished points, and two sweeps can share one
# output folder. Scene: options/cylinder-R1.opts at dx = 1/512 (-x, g_c held
# fixed), E1/E0 = 100, v_p = 0.1, 1, 10 (each run about 1 s).
#
# Expected values and why:
#  1. Collection = the runs: F_p, W and d_max of sweep.csv equal those of a
#     separate direct `snapoff -mode pull` run at v_p = 1 (second method: no
#     sweep machinery) up to the printed digits of sweep.csv (1e-9 for F_p,
#     1e-7 for W and d_max): both use deterministic FFTW plans
#     (-fftw_measure 0; with FFTW_MEASURE other plans change the adaptive
#     steps at round-off level and the results by up to ~1e-5) and the loaded
#     force-free state is the computed one bit for bit (static_state.sh).
#     F_p/F_p(0) equals F_p / (Fp of static.json) to 1e-7 (the ratio is
#     printed with 8 significant digits: rounding up to 5e-8 relative).
#  2. Every point separated, sweep.csv has one row per point and the
#     documented columns; the kept series (-k 1) and snapshots (-p 1) exist;
#     the force-free state is cached (forcefree.bin) and loaded by the points
#     run after the first.
#  3. Resume: a second call runs nothing ("0 to run") and leaves every
#     summary untouched (same mtime); after deleting one summary, leaving a
#     stale .tmp of it and marking another "failed", exactly those 2 points
#     rerun and the third stays untouched.
#  4. Sharing: while another process holds the lock of a point
#     (flock vp_<vp>.lock), a sweep skips it and does not write its summary.
#  5. Kill (scripts/gridrun.py, the one runner of sweep, matrix, extremes,
#     spatial and convergence studies): a sweep of 5 points is killed with
#     SIGKILL (its whole process group: runner and snapoff processes) once 2
#     points are finished. Every summary left is valid JSON (atomic writes);
#     the resume runs exactly the unfinished points ("5 points, K to run",
#     K = 5 - finished), leaves the finished ones byte-identical with the same
#     mtime, and the collected sweep.csv equals that of an uninterrupted sweep
#     of the same points in another folder, column by column except the
#     timings (wall_s, wall_static_s, cpu_s, proc_wall_s): deterministic
#     plans, and the cached force-free state loads bit for bit
#     (static_state.sh).
# Cost: about 25 runs of 1-2 s.
# Usage: sweep_resume.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sw="$src/scripts/sweep.sh"
opts="$src/options/cylinder-R1.opts"
x="-dx 0.001953125 -fftw_measure 0"
out=$tmp/sw
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }

# 1 + 2: fresh sweep, and a direct run
bash "$sw" -j 2 -b "$exe" -x "$x" -k 1 -p 1 "$opts" 100 0.1,1,10 "$out" 2>"$tmp/e1"
# shellcheck disable=SC2086  # $x is two words on purpose
"$exe" -options_file "$opts" $x -mode pull -E1 100 -vp 1 -summary "$tmp/direct.json" -quiet
python3 - "$out" "$tmp/direct.json" <<'PY' || fail=1
import json, os, sys
out, direct = sys.argv[1:3]
fail = 0
def check(cond, msg):
    global fail
    print(("ok   " if cond else "FAIL ") + msg)
    fail |= not cond
lines = [l for l in open(os.path.join(out, "sweep.csv")) if not l.startswith("#")]
hdr = lines[0].strip().split(",")
want = ("vp,Fp,Fp_over_Fp0,v_at_max,w_at_max,d_max,W,steps,wall_s,status,sigma_c_w,rejected_steps,"
        "newton_iters,krylov_iters,residual_evals,fft_pairs,fft_pairs_pull,wall_static_s,cpu_s,proc_wall_s").split(",")
check(hdr == want, "sweep.csv columns: %s" % ",".join(hdr))
rows = [dict(zip(hdr, l.strip().split(","))) for l in lines[1:]]
check([r["vp"] for r in rows] == ["0.1", "1", "10"], "one row per point, sorted: %s" % [r["vp"] for r in rows])
check(all(r["status"] == "separated" for r in rows), "every point separated")
check(all(int(r["steps"]) > 0 and int(r["fft_pairs"]) > 0 and int(r["residual_evals"]) > 0 for r in rows),
      "solver counts present")
fp0 = json.load(open(os.path.join(out, "static.json")))["Fp"]
d = json.load(open(direct))
r1 = [r for r in rows if r["vp"] == "1"][0]
for k in ("Fp", "W", "d_max"):
    rel = abs(float(r1[k]) / d[k] - 1)
    tol = 1e-9 if k == "Fp" else 1e-7   # sweep.csv prints Fp with 10, W and d_max with 8 significant digits
    check(rel < tol, "v_p = 1: %s sweep %s, direct run %.10g (rel. diff %.2g < %g)" % (k, r1[k], d[k], rel, tol))
rel = max(abs(float(r["Fp_over_Fp0"]) / (float(r["Fp"]) / fp0) - 1) for r in rows)
check(rel < 1e-7, "Fp_over_Fp0 = Fp/Fp0(static.json) (max rel. diff %.2g)" % rel)
for f in ("vp_1.csv", "vp_1_snap_t0.csv", "vp_1_snap_tmax.csv", "vp_1_snap_rup.csv", "forcefree.bin"):
    check(os.path.getsize(os.path.join(out, f)) > 0, "%s written" % f)
check(not os.path.exists(os.path.join(out, "vp_0.1.csv")), "no series where none was asked for")
src = [json.load(open(os.path.join(out, "vp_%s.json" % v))).get("force_free_state") for v in ("0.1", "1", "10")]
check(src.count("computed") == 1 and src.count("loaded") == 2, "force-free state computed once, loaded twice: %s" % src)
sys.exit(fail)
PY

# 3: resume
stamp() { stat -c %Y.%y "$out"/vp_0.1.json "$out"/vp_1.json "$out"/vp_10.json; }
s0=$(stamp)
sleep 1
bash "$sw" -j 2 -b "$exe" -x "$x" -k 1 -p 1 "$opts" 100 0.1,1,10 "$out" 2>"$tmp/e2"
if grep -q "3 points, 0 to run" "$tmp/e2" && [[ "$(stamp)" == "$s0" ]]; then
  ok "rerun: 0 to run, summaries untouched"
else
  bad "rerun redid work: $(grep 'to run' "$tmp/e2")"
fi
m10=$(stat -c %y "$out/vp_10.json")
rm "$out/vp_1.json"
echo '{"status": "runn' > "$out/vp_1.json.tmp"          # a killed run's leftover
python3 -c 'import json,sys; p=sys.argv[1]; s=json.load(open(p)); s["status"]="failed"; json.dump(s, open(p, "w"))' "$out/vp_0.1.json"
bash "$sw" -j 2 -b "$exe" -x "$x" -k 1 -p 1 "$opts" 100 0.1,1,10 "$out" 2>"$tmp/e3"
st=$(python3 -c 'import json,sys; print(" ".join(json.load(open(sys.argv[1]+"/vp_%s.json" % v))["status"] for v in ("0.1","1","10")))' "$out")
if grep -q "3 points, 2 to run" "$tmp/e3" && [[ "$(stat -c %y "$out/vp_10.json")" == "$m10" ]] &&
   [[ "$st" == "separated separated separated" ]] && [[ ! -e "$out/vp_1.json.tmp" ]]; then
  ok "interrupted/failed points rerun (2 to run), the finished one untouched, all separated"
else
  bad "resume after interruption: $(grep 'to run' "$tmp/e3"), status: $st"
fi

# 4: a point locked by another process is skipped
rm "$out/vp_10.json"
flock "$out/vp_10.lock" sleep 30 &
holder=$!
sleep 0.5
bash "$sw" -j 2 -b "$exe" -x "$x" "$opts" 100 10 "$out" 2>"$tmp/e4"
kill "$holder" 2>/dev/null || true
wait "$holder" 2>/dev/null || true
if grep -q "vp_10 is being run by another grid, skipped" "$tmp/e4" && [[ ! -e "$out/vp_10.json" ]]; then
  ok "locked point skipped, not written"
else
  bad "locked point: $(cat "$tmp/e4")"
fi

# 5: kill mid-run, resume, compare with an uninterrupted sweep
vps=0.1,0.3,1,3,10
kout=$tmp/killed
setsid bash "$sw" -j 2 -b "$exe" -x "$x" "$opts" 100 "$vps" "$kout" 2>"$tmp/e5" &
pid=$!
ndone() { python3 - "$kout" <<'PY'
import glob, json, sys
n = 0
for f in glob.glob(sys.argv[1] + "/vp_*.json"):
    if f.endswith(".meta.json"):
        continue
    try:
        n += json.load(open(f)).get("status") == "separated"
    except Exception:
        pass
print(n)
PY
}
# the poll: grep, not python (a python start-up per poll, ~50 ms and more
# under load, let the last points finish before the kill: "5 of 5" seen in
# CI); the summaries are written by rename, so a file seen is complete
nsep() { grep -l '"status": *"separated"' "$kout"/vp_*.json 2>/dev/null | grep -vc '\.meta\.json$' || true; }
for _ in $(seq 1 3000); do
  [[ $(nsep) -ge 2 ]] && break
  sleep 0.02
done
kill -KILL -- -"$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true  # (bash reports the kill)
sleep 0.5
nfin=$(ndone)
if [[ $nfin -ge 2 && $nfin -lt 5 ]]; then ok "killed with $nfin of 5 points finished"; else bad "kill came too late or too early: $nfin of 5 finished"; fi
python3 - "$kout" <<'PY' && ok "after the kill every summary is valid JSON" || bad "a summary is corrupt after the kill"
import glob, json, sys
for f in glob.glob(sys.argv[1] + "/*.json"):
    json.load(open(f))
PY
fins() { for f in "$kout"/vp_*.json; do
  [[ $f == *.meta.json ]] && continue
  python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1])).get("status")=="separated" else 1)' "$f" 2>/dev/null &&
    echo "$(basename "$f") $(stat -c %Y.%y "$f") $(md5sum < "$f")"
done; }
before=$(fins)
sleep 1
bash "$sw" -j 2 -b "$exe" -x "$x" "$opts" 100 "$vps" "$kout" 2>"$tmp/e6"
after=$(fins)
left=$(( 5 - nfin ))
if grep -q "5 points, $left to run" "$tmp/e6"; then ok "resume runs the $left unfinished points only"; else bad "resume: $(grep 'to run' "$tmp/e6" | tail -n 1), expected $left to run"; fi
if [[ "$(grep -F -f <(cut -d' ' -f1 <<<"$before") <<<"$after")" == "$before" ]]; then
  ok "the $nfin finished summaries are untouched (same bytes, same mtime)"
else
  bad "a finished summary was redone: before [$before] after [$after]"
fi
bash "$sw" -j 2 -b "$exe" -x "$x" "$opts" 100 "$vps" "$tmp/whole" 2>"$tmp/e7"
python3 - "$kout/sweep.csv" "$tmp/whole/sweep.csv" <<'PY' || fail=1
import sys
def table(p):
    lines = [l.strip().split(",") for l in open(p) if not l.startswith("#")]
    hdr = lines[0]
    skip = {"wall_s", "wall_static_s", "cpu_s", "proc_wall_s"}
    keep = [i for i, h in enumerate(hdr) if h not in skip]
    return [[r[i] for i in keep] for r in lines]
a, b = table(sys.argv[1]), table(sys.argv[2])
if a == b and len(a) == 6:
    print("ok   killed + resumed sweep.csv = uninterrupted sweep.csv (%d rows, timings aside)" % (len(a) - 1))
    sys.exit(0)
print("FAIL killed + resumed sweep.csv differs from the uninterrupted one:")
for r, s in zip(a, b):
    if r != s:
        print("  %s\n  %s" % (",".join(r), ",".join(s)))
sys.exit(1)
PY
exit $fail
