#!/usr/bin/env bash
# scripts/gridrun.py, the one grid runner of sweep.sh, matrix.sh,
# bench/extremes.sh, bench/spatial_study.sh and bench/convergence_study.py
# (docs/robustness.md, "Grids of runs"), on stand-in commands (python3 one-
# liners that write a summary the way snapoff does, PATH.tmpPID then rename;
# no snapoff run). Expected, by the runner's rules:
#  1. at most -j 2 points run at once (each point records its start and end
#     time; the largest number of overlapping intervals is 2 for 6 points of
#     0.3 s), and every point finishes with its record (.meta.json);
#  2. a second call runs nothing (6 points, 0 to run) and touches nothing;
#  3. "finished" is the summary: one with status "failed", one that is not
#     valid JSON (truncated), one missing, a record without a summary for an
#     accept-"ok" point: all rerun; an accept-"exit" point that was refused
#     (exit 1, no summary) is not; one killed by a signal (SIGKILL, not the
#     runner's timeout) is rerun on the next call;
#  4. --timeout: the runner kills a point that runs too long and records
#     "timeout": final for accept "exit";
#  5. SIGTERM to the runner: it stops its running points (they get SIGTERM),
#     exits 143, writes no record for them; the next call runs them again.
# Usage: gridrun.sh SNAPOFF_BINARY SOURCE_DIR (the binary is not used)
set -euo pipefail
src=$2
gr="$src/scripts/gridrun.py"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=$tmp/g
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }
# point NAME ACCEPT SECONDS EXIT STATUS: sleeps, logs start/end, writes a summary with STATUS ("" for none), exits EXIT (sig: SIGKILL)
point() {
  local code="import json,os,sys,time; t0=time.time(); time.sleep($3); p=sys.argv[1]; w='$5'; \
(open(p+'.tmp1','w').write(json.dumps({'status':w})), os.replace(p+'.tmp1', p)) if w else None; \
open('$tmp/times','a').write('%s %.4f %.4f\\n' % ('$1', t0, time.time())); \
os.kill(os.getpid(), 9) if '$4' == 'sig' else sys.exit(int('$4'))"
  printf '%s\t%s\t-\t%s\n' "$1" "$2" "$(printf '%q ' python3 -c "$code" '{summary}')"
}
{ for i in 1 2 3 4 5 6; do point "p$i" ok 0.3 0 separated; done; } > "$tmp/pts"
python3 "$gr" run -o "$out" -j 2 "$tmp/pts" 2> "$tmp/e1"
python3 - "$tmp/times" <<'PY' && ok "at most 2 points at once" || bad "more than 2 points at once"
import sys
iv = [tuple(map(float, l.split()[1:])) for l in open(sys.argv[1])]
ev = sorted([(a, 1) for a, b in iv] + [(b, -1) for a, b in iv])
n = m = 0
for _, d in ev:
    n += d
    m = max(m, n)
print("     %d points, largest overlap %d" % (len(iv), m))
sys.exit(0 if m == 2 and len(iv) == 6 else 1)
PY
n=$(ls "$out"/p*.meta.json | wc -l)
[[ $n == 6 ]] && ok "6 records written" || bad "$n records"
s0=$(stat -c %Y.%y "$out"/p*.json)
python3 "$gr" run -o "$out" -j 2 "$tmp/pts" 2> "$tmp/e2"
if grep -q "6 points, 0 to run" "$tmp/e2" && [[ "$(stat -c %Y.%y "$out"/p*.json)" == "$s0" ]]; then ok "second call: 0 to run, nothing touched"; else bad "second call: $(cat "$tmp/e2")"; fi

# 3: what counts as finished
echo '{"status": "failed"}' > "$out/p1.json"
printf '{"status": "separ' > "$out/p2.json"
rm "$out/p3.json"
rm "$out/p4.json"                                            # record without summary
{ for i in 1 2 3 4 5 6; do point "p$i" ok 0.1 0 separated; done
  point refused exit 0.05 1 ""
  point killed exit 0.05 sig ""; } > "$tmp/pts3"
python3 "$gr" run -o "$out" -j 2 "$tmp/pts3" 2> "$tmp/e3"
: > "$tmp/times"
python3 "$gr" run -o "$out" -j 2 "$tmp/pts3" 2> "$tmp/e4"
ran=$(cut -d' ' -f1 "$tmp/times" | sort | tr '\n' ' ')
if grep -q "8 points, 6 to run" "$tmp/e3" && [[ "$ran" == "killed " ]]; then
  ok "failed, truncated, missing summaries and a record alone rerun; refused (accept exit) final; signalled rerun"
else
  bad "finished rule: $(grep 'to run' "$tmp/e3"); then ran: $ran"
fi

# 4: timeout
point slow exit 30 0 separated > "$tmp/pts4"
t0=$(date +%s)
python3 "$gr" run -o "$out" -j 1 --timeout 1 "$tmp/pts4" 2> "$tmp/e5"
t1=$(date +%s)
to=$(python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); print(m["timeout"], m["signalled"])' "$out/slow.meta.json")
python3 "$gr" run -o "$out" -j 1 --timeout 1 "$tmp/pts4" 2> "$tmp/e6"
if [[ "$to" == "True False" && $((t1 - t0)) -lt 10 ]] && grep -q "1 points, 0 to run" "$tmp/e6"; then ok "timeout recorded, final for accept exit"; else bad "timeout: $to, $((t1 - t0)) s, $(cat "$tmp/e6")"; fi

# 5: SIGTERM to the runner
{ point t1 ok 20 0 separated; point t2 ok 20 0 separated; } > "$tmp/pts5"
python3 "$gr" run -o "$out" -j 2 "$tmp/pts5" 2> "$tmp/e7" &
pid=$!
sleep 1
kill -TERM "$pid"
rc=0
wait "$pid" || rc=$?
sleep 0.5
left=$(pgrep -f "time.sleep\(20\)" || true)
if [[ $rc == 143 && -z "$left" && ! -e "$out/t1.meta.json" && ! -e "$out/t1.json" ]]; then
  ok "SIGTERM: exit 143, running points stopped, no record"
else
  bad "SIGTERM: rc $rc, left [$left]"
fi
if [[ -n "$left" ]]; then for p in $left; do kill "$p" 2>/dev/null || true; done; fi
[[ $(python3 "$gr" todo -o "$out" "$tmp/pts5" | wc -l) == 2 ]] && ok "stopped points still to run" || bad "stopped points counted as finished"
exit $fail
