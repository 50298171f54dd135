#!/usr/bin/env bash
# Log-spaced pull-velocity sweep of one scene: runs `snapoff -mode pull` at
# each v_p (in parallel, xargs -P), plus one `-mode static` run for F_p(0),
# and collects the summaries into OUTDIR/sweep.csv. See docs/sweeps.md.
#
# Usage: scripts/sweep.sh [options] OPTS E1 VP OUTDIR
#   OPTS    scene options file (e.g. options/cylinder-R1.opts)
#   E1      instantaneous modulus (E1/E0 with E0 = 1), passed as -E1
#   VP      list "1e-4,1e-3,0.01" (commas or spaces), or a log range
#           "LO:HI:COUNT" (COUNT log-spaced values from LO to HI, ends included)
#   OUTDIR  output directory (created); the repository ignores sweeps/
# Options:
#   -j N           parallel snapoff processes (default 2)
#   -b PATH        snapoff binary (default: $SNAPOFF, else build/snapoff)
#   -k VP-LIST     also keep the time series (-output) of these v_p ("all" for
#                  every point); a point already done without its series is rerun
#   -s DD          CSV row interval in d of the kept series (-pull_output_dd;
#                  default 0: one row per accepted step)
#   -p VP-LIST     also write field snapshots (-pull_snapshots) of these v_p
#                  ("all" for every point): vp_<vp>_snap_{t0,tmax,rup}.csv;
#                  a point already done without its snapshots is rerun
#   -x "ARGS"      extra snapoff options for every run (static and pull)
#   -P "ARGS"      extra snapoff options for the pull runs only (e.g.
#                  "-pull_accuracy 1e-3", which -mode static does not read)
#   -f             force: rerun every point (ignores existing summaries)
#   -C             do not cache the force-free state (see below)
# scripts/sweep.sh -c OUTDIR only rewrites OUTDIR/sweep.csv from the summaries
# there (runs nothing).
#
# Runs go through scripts/gridrun.py, the one grid runner (docs/robustness.md,
# "Grids of runs"): resumable, a point whose OUTDIR/vp_<vp>.json is a valid
# summary with status "separated" (and, if kept, whose OUTDIR/vp_<vp>.csv and
# snapshots exist) is skipped; others are rerun from scratch. Stopping a sweep
# (Ctrl-C, kill, kill -9) loses only the points that were running: snapoff
# writes every output atomically (PATH.tmpPID, then rename), and a point
# counts as finished only by its complete summary. Two sweeps may work on the
# same OUTDIR at once (e.g. a second one started to use a free core): a point
# being run by one (flock on vp_<vp>.lock) or finished meanwhile is skipped by
# the other.
# F_p(0) comes from OUTDIR/static.json (the saw-tooth average Fp of
# -mode static), computed once and cached. The force-free initial state of
# the pulls (the same for every v_p and E1) is cached in OUTDIR/forcefree.bin
# (snapoff -static_state): the largest v_p still to run goes first, alone, and
# writes it; the other points load it instead of solving it again (about
# 1 min per point at R0 = 8, 8 min at R0 = 64). -C turns this off.
#
# Files in OUTDIR: static.json (and static.meta.json, static.log), vp_<vp>.json,
# vp_<vp>.log (stderr), vp_<vp>.csv (kept series), vp_<vp>.meta.json (the
# runner's record: exit status, user + system CPU seconds and wall seconds of
# the whole process), vp_<vp>.lock, sweep.csv with columns
#   vp,Fp,Fp_over_Fp0,v_at_max,w_at_max,d_max,W,steps,wall_s,status,sigma_c_w,
#   rejected_steps,newton_iters,krylov_iters,residual_evals,fft_pairs,
#   fft_pairs_pull,wall_static_s,cpu_s,proc_wall_s
# (sigma_c_w = sigma_c w at t_max, the cohesive bound; wall_s is snapoff's own
# wall time including the force-free static state (wall_static_s) but not
# start-up and FFTW planning; cpu_s = user + system CPU seconds and
# proc_wall_s = elapsed seconds of the whole process, from the runner's
# record; rows sorted by v_p).
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(dirname "$HERE")

GRIDRUN=$HERE/gridrun.py

JOBS=2
BIN=${SNAPOFF:-$ROOT/build/snapoff}
KEEP=""
SNAP=""
DD=0
EXTRA=""
PEXTRA=""
FORCE=0
CACHE=1
COLLECT=0
while getopts "j:b:k:s:p:x:P:fCch" o; do
  case $o in
    j) JOBS=$OPTARG ;;
    b) BIN=$OPTARG ;;
    k) KEEP=$OPTARG ;;
    s) DD=$OPTARG ;;
    p) SNAP=$OPTARG ;;
    x) EXTRA=$OPTARG ;;
    P) PEXTRA=$OPTARG ;;
    f) FORCE=1 ;;
    C) CACHE=0 ;;
    c) COLLECT=1 ;;
    h) sed -n '2,58p' "$0"; exit 0 ;;
    *) sed -n '2,58p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [[ $COLLECT == 1 ]]; then
  if [[ $# -ne 1 || ! -s "$1/static.json" ]]; then echo "sweep.sh -c OUTDIR: OUTDIR with static.json expected" >&2; exit 2; fi
  OUT=$(cd "$1" && pwd)
else
if [[ $# -ne 4 ]]; then sed -n '2,58p' "$0" >&2; exit 2; fi
OPTS=$1 E1=$2 VPSPEC=$3 OUT=$4
[[ -x "$BIN" ]] || { echo "sweep.sh: no snapoff binary at $BIN (-b or \$SNAPOFF)" >&2; exit 1; }
[[ -f "$OPTS" ]] || { echo "sweep.sh: no options file $OPTS" >&2; exit 1; }
OPTS=$(cd "$(dirname "$OPTS")" && pwd)/$(basename "$OPTS")
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)

# ---- the v_p list, canonical %g spelling (it names the files)
VPS=$(python3 - "$VPSPEC" <<'EOF'
import math, sys
s = sys.argv[1].strip()
if ":" in s:
    lo, hi, n = s.split(":"); lo, hi, n = float(lo), float(hi), int(n)
    v = [lo] if n == 1 else [math.exp(math.log(lo) + i * (math.log(hi) - math.log(lo)) / (n - 1)) for i in range(n)]
else:
    v = [float(x) for x in s.replace(",", " ").split()]
print(" ".join("%.3g" % x for x in v))
EOF
)
canon() {  # v_p list -> canonical %g spelling; "all" stays
  if [[ "$1" == all ]]; then echo all
  elif [[ -n "$1" ]]; then
    python3 -c 'import sys; print(" ".join("%.3g" % float(x) for x in sys.argv[1].replace(","," ").split()))' "$1"
  fi
}
KEEPN=$(canon "$KEEP")
SNAPN=$(canon "$SNAP")

# ---- the points, one line each for scripts/gridrun.py
q() { printf '%q ' "$@"; }
runargs=(-o "$OUT" -j "$JOBS" --label "(E1=$E1)")
[[ $FORCE == 1 ]] && runargs+=(--force)

# F_p(0): one static run, cached
# shellcheck disable=SC2086
printf 'static\tok\t-\t%s\n' "$(q "$BIN" -options_file "$OPTS" -mode static -E1 "$E1" -summary '{summary}' -quiet $EXTRA)" > "$OUT/points.static"
python3 "$GRIDRUN" run "${runargs[@]}" "$OUT/points.static"
[[ -s "$OUT/static.json" ]] || { echo "sweep.sh: static run failed, see $OUT/static.log" >&2; exit 1; }

STATE=""
[[ $CACHE == 1 ]] && STATE="$OUT/forcefree.bin"
member() { [[ "$2" == all || " $2 " == *" $1 "* ]]; }
: > "$OUT/points.pull"
# slowest (smallest v_p) first so that the parallel jobs finish together
for vp in $(printf '%s\n' $VPS | sort -g); do
  args=(-options_file "$OPTS" -mode pull -E1 "$E1" -vp "$vp" -summary '{summary}' -pull_progress 0)
  req=()
  if member "$vp" "$KEEPN"; then args+=(-output "$OUT/vp_$vp.csv" -pull_output_dd "$DD"); req+=("vp_$vp.csv"); fi
  if member "$vp" "$SNAPN"; then args+=(-pull_snapshots "$OUT/vp_${vp}_snap"); req+=("vp_${vp}_snap_tmax.csv"); fi
  [[ -n "$STATE" ]] && args+=(-static_state "$STATE")
  reqs=$(IFS=,; echo "${req[*]:--}")
  # shellcheck disable=SC2086
  printf 'vp_%s\tok\t%s\t%s\n' "$vp" "$reqs" "$(q "$BIN" "${args[@]}" $EXTRA $PEXTRA)" >> "$OUT/points.pull"
done
if [[ -n "$STATE" && ! -s "$STATE" && $JOBS -gt 1 ]]; then
  # the fastest point still to run goes first, alone: it solves and saves the force-free state
  first=$(python3 "$GRIDRUN" todo -o "$OUT" "$OUT/points.pull" | tail -n 1)
  if [[ -n "$first" && $(python3 "$GRIDRUN" todo -o "$OUT" "$OUT/points.pull" | wc -l) -gt 1 ]]; then
    grep -P "^$first\t" "$OUT/points.pull" > "$OUT/points.first"
    python3 "$GRIDRUN" run "${runargs[@]}" -j 1 "$OUT/points.first"
  fi
fi
python3 "$GRIDRUN" run "${runargs[@]}" "$OUT/points.pull"

fi

# ---- collect (every point of OUTDIR, not just this call's list)
python3 - "$OUT" <<'EOF'
import glob, json, os, sys
out = sys.argv[1]
fp0 = json.load(open(os.path.join(out, "static.json")))["Fp"]
rows = []
for f in glob.glob(os.path.join(out, "vp_*.json")):
    if f.endswith(".meta.json"):
        continue
    try:
        s = json.load(open(f))
    except Exception:
        continue
    vp = float(os.path.basename(f)[3:-5])
    g = lambda k: s.get(k, float("nan"))
    n = lambda k: "%d" % s[k] if k in s else ""
    cpu, pwall = "", ""
    try:
        meta = json.load(open(f[:-5] + ".meta.json"))  # the runner's record (scripts/gridrun.py)
        cpu, pwall = "%.2f" % meta["cpu_s"], "%.2f" % meta["wall_s"]
    except Exception:
        pass
    rows.append((vp, "%.10g,%.8g,%.8g,%.8g,%.8g,%.8g,%d,%.3f,%s,%.8g" % (
                 g("Fp"), g("Fp") / fp0, g("v_at_max"), g("w_at_max"), g("d_max"),
                 g("W"), s.get("steps", 0), g("wall_s"), s.get("status", "?"),
                 g("sigma_c_w_at_max")),
                 ",".join([n(k) for k in ("rejected_steps", "newton_iters", "krylov_iters",
                                          "residual_evals", "fft_pairs", "fft_pairs_pull")]
                          + ["%.3f" % g("wall_static_s"), cpu, pwall]),
                 s.get("status", "?")))
rows.sort()
with open(os.path.join(out, "sweep.csv"), "w") as fh:
    fh.write("# Fp0 = %.10g (static saw-tooth average, static.json)\n" % fp0)
    fh.write("vp,Fp,Fp_over_Fp0,v_at_max,w_at_max,d_max,W,steps,wall_s,status,sigma_c_w,"
             "rejected_steps,newton_iters,krylov_iters,residual_evals,fft_pairs,"
             "fft_pairs_pull,wall_static_s,cpu_s,proc_wall_s\n")
    for r in rows:
        fh.write("%.6g,%s,%s\n" % r[:3])
bad = [r[0] for r in rows if r[3] != "separated"]
print("sweep.sh: %s (%d points%s)" % (os.path.join(out, "sweep.csv"), len(rows),
      ", not separated: %s" % bad if bad else ""), file=sys.stderr)
EOF
