#!/usr/bin/env bash
# Benchmark of a whole v_p sweep (issue 5 item 6): the R0 = 1 cylinder
# (options/cylinder-R1.opts, E1/E0 = 100, default IDA integrator) at COUNT
# log-spaced v_p from 1e-4 to 1e2, run by scripts/sweep.sh with -j JOBS
# parallel snapoff processes into a fresh output folder, plus its one static
# F_p(0) run. Target: the whole sweep in under 5 minutes of wall time on
# 2 cores.
#
# Prints the total wall time (static run and collection included), every
# point's process wall time, CPU time (user + system, from the grid runner's
# record, scripts/gridrun.py), steps,
# residual evaluations and FFT pairs, the slowest points, the summed CPU time
# and the load average before and after. Wall time depends on what else runs
# on the machine; the CPU time and the counts (steps, residual_evals,
# fft_pairs) do much less, so compare those between machines.
#
# Usage: bench/bench_sweep.sh SNAPOFF_BINARY SOURCE_DIR [-j JOBS] [-n COUNT]
#                             [-o OUTDIR] [-t TARGET_S] [-P "pull-only options"]
#                             [-- extra snapoff options]
# Defaults: -j 2, -n 19 (third-decade spacing, the main R1-E100 sweep of
# scripts/figures.sh), OUTDIR a temporary folder
# (removed at the end; a given OUTDIR must not exist yet, so the sweep is
# fresh), -t 300. Exit status 0 when every point separated (also when the
# target is missed: the line "target: ... MISSED" says so), 1 otherwise.
set -euo pipefail
exe=$1
src=$2
shift 2
jobs=2 count=19 out="" target=300 extra="" pextra=""
while [[ $# -gt 0 ]]; do
  case $1 in
    -j) jobs=$2; shift 2 ;;
    -n) count=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    -t) target=$2; shift 2 ;;
    -P) pextra=$2; shift 2 ;;
    --) shift; extra="$*"; break ;;
    *) echo "bench_sweep.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [[ -z $out ]]; then
  base=$(mktemp -d)
  trap 'rm -rf "$base"' EXIT
  out=$base/sweep
elif [[ -e $out ]]; then
  echo "bench_sweep.sh: $out exists; the benchmark needs a fresh folder" >&2
  exit 2
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "# bench_sweep: $exe"
echo "# $(nproc) cores, load before $(cut -d' ' -f1-3 /proc/loadavg); R0 = 1, E1/E0 = 100, $count points 1e-4 ... 1e2, -j $jobs, extra options: ${extra:-none}, pull only: ${pextra:-none}"
t0=$(date +%s.%N)
rc=0
bash "$src/scripts/sweep.sh" -j "$jobs" -b "$exe" ${extra:+-x "$extra"} ${pextra:+-P "$pextra"} \
  "$src/options/cylinder-R1.opts" 100 "1e-4:1e2:$count" "$out" 2>"$out.log" || rc=$?
t1=$(date +%s.%N)
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
if [[ $rc != 0 ]]; then
  echo "bench_sweep.sh: scripts/sweep.sh failed (rc $rc):" >&2
  cat "$out.log" >&2
  exit 1
fi
python3 - "$out" "$t0" "$t1" "$target" "$jobs" "$load_after" <<'PY'
import json, os, sys
out, t0, t1, target, jobs, load_after = sys.argv[1:7]
total = float(t1) - float(t0)
target, jobs = float(target), int(jobs)
hdr, rows = None, []
for line in open(os.path.join(out, "sweep.csv")):
    if line.startswith("#"):
        continue
    c = line.strip().split(",")
    if hdr is None:
        hdr = c
    else:
        rows.append(dict(zip(hdr, c)))
def tm(path):
    """CPU (user + system) and wall seconds of a run, from the grid runner's record (scripts/gridrun.py)."""
    try:
        m = json.load(open(path))
        return float(m["cpu_s"]), float(m["wall_s"])
    except Exception:
        return float("nan"), float("nan")
scpu, swall = tm(os.path.join(out, "static.meta.json"))
f = lambda r, k: float(r[k]) if r.get(k, "") != "" else float("nan")
print("%-9s %-9s %8s %8s %7s %7s %9s %9s" % ("vp", "status", "wall_s", "cpu_s", "steps", "rej", "res_evals", "fft_pairs"))
print("%-9s %-9s %8.1f %8.1f" % ("static", "-", swall, scpu))
for r in rows:
    print("%-9s %-9s %8.1f %8.1f %7s %7s %9s %9s" % (r["vp"], r["status"], f(r, "proc_wall_s"), f(r, "cpu_s"),
          r["steps"], r["rejected_steps"], r["residual_evals"], r["fft_pairs"]))
cpu = scpu + sum(f(r, "cpu_s") for r in rows)
pw = swall + sum(f(r, "proc_wall_s") for r in rows)
slow = sorted(rows, key=lambda r: -f(r, "proc_wall_s"))[:3]
print("slowest: " + ", ".join("v_p = %s (%.1f s wall, %.1f s CPU, %s steps)" % (r["vp"], f(r, "proc_wall_s"), f(r, "cpu_s"), r["steps"]) for r in slow))
print("summed over runs: wall %.1f s, CPU %.1f s (user + system); steps %d, residual evals %d, FFT pairs %d"
      % (pw, cpu, sum(int(r["steps"]) for r in rows), sum(int(r["residual_evals"] or 0) for r in rows),
         sum(int(r["fft_pairs"] or 0) for r in rows)))
print("total wall time: %.1f s for %d points + static (-j %d); summed CPU / %d = %.1f s; load after %s"
      % (total, len(rows), jobs, jobs, cpu / jobs, load_after))
print("target: total wall < %.0f s: %s" % (target, "met" if total < target else "MISSED by %.1f s" % (total - target)))
bad = [r["vp"] for r in rows if r["status"] != "separated"]
if bad:
    print("not separated: %s" % bad)
    sys.exit(1)
PY
