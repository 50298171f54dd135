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
#   -f             force: rerun every point (ignores existing summaries)
#   -C             do not cache the force-free state (see below)
# scripts/sweep.sh -c OUTDIR only rewrites OUTDIR/sweep.csv from the summaries
# there (runs nothing).
#
# Resumable: a point whose OUTDIR/vp_<vp>.json exists with status "separated"
# (and, if kept, whose OUTDIR/vp_<vp>.csv and snapshots exist) is skipped;
# others are rerun. Stopping a sweep (Ctrl-C, kill) loses only the points
# that were running: their output is written to *.tmp and renamed at the end.
# Two sweeps may work on the same OUTDIR at once (e.g. a second one started to
# use a free core): a point being run by one (flock on vp_<vp>.lock) or
# finished meanwhile is skipped by the other.
# F_p(0) comes from OUTDIR/static.json (the saw-tooth average Fp of
# -mode static), computed once and cached. The force-free initial state of
# the pulls (the same for every v_p and E1) is cached in OUTDIR/forcefree.bin
# (snapoff -static_state): the largest v_p still to run goes first, alone, and
# writes it; the other points load it instead of solving it again (about
# 1 min per point at R0 = 8, 8 min at R0 = 64). -C turns this off.
#
# Files in OUTDIR: static.json (and static.time), vp_<vp>.json, vp_<vp>.log (stderr), vp_<vp>.csv
# (kept series), vp_<vp>.time (user and system CPU seconds and elapsed wall
# seconds of the whole process, from /usr/bin/time), sweep.csv with columns
#   vp,Fp,Fp_over_Fp0,v_at_max,w_at_max,d_max,W,steps,wall_s,status,sigma_c_w,
#   rejected_steps,newton_iters,krylov_iters,residual_evals,fft_pairs,
#   fft_pairs_pull,wall_static_s,cpu_s,proc_wall_s
# (sigma_c_w = sigma_c w at t_max, the cohesive bound; wall_s is snapoff's own
# wall time including the force-free static state (wall_static_s) but not
# start-up and FFTW planning; cpu_s = user + system CPU seconds and
# proc_wall_s = elapsed seconds of the whole process, both empty without
# /usr/bin/time; rows sorted by v_p).
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(dirname "$HERE")

# point_done DIR VP KEEPLIST SNAPLIST: is v_p VP finished in DIR (summary with
# status "separated", plus the kept series / snapshots if asked for)?
point_done() {
  local out=$1 vp=$2 keep=$3 snap=$4
  [[ -s "$out/vp_$vp.json" ]] || return 1
  python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1])).get("status")=="separated" else 1)' \
    "$out/vp_$vp.json" 2>/dev/null || return 1
  if [[ "$keep" == all || " $keep " == *" $vp "* ]] && [[ ! -s "$out/vp_$vp.csv" ]]; then return 1; fi
  if [[ "$snap" == all || " $snap " == *" $vp "* ]] && [[ ! -s "$out/vp_${vp}_snap_tmax.csv" ]]; then return 1; fi
  return 0
}

# ---- internal entry point: one pull (called through xargs)
if [[ "${1:-}" == "--point" ]]; then
  vp=$2
  : "${SW_BIN:?}" "${SW_OPTS:?}" "${SW_E1:?}" "${SW_OUT:?}"
  json="$SW_OUT/vp_$vp.json"
  # one process per point: two sweeps of the same OUTDIR may run at once
  # (flock is released when the process ends, also when it is killed)
  exec 9>"$SW_OUT/vp_$vp.lock"
  if ! flock -n 9; then
    echo "sweep.sh: vp=$vp is being run by another sweep, skipped" >&2
    exit 0
  fi
  if [[ "${SW_FORCE:-0}" == 0 ]] && point_done "$SW_OUT" "$vp" "${SW_KEEP:-}" "${SW_SNAP:-}"; then
    echo "sweep.sh: vp=$vp finished meanwhile by another sweep, skipped" >&2
    rm -f "$SW_OUT/vp_$vp.lock"
    exit 0
  fi
  args=(-options_file "$SW_OPTS" -mode pull -E1 "$SW_E1" -vp "$vp"
        -summary "$json.tmp" -pull_progress 0)
  keep=0
  if [[ "$SW_KEEP" == all ]]; then keep=1; else
    for k in $SW_KEEP; do [[ "$k" == "$vp" ]] && keep=1; done
  fi
  if [[ $keep == 1 ]]; then
    args+=(-output "$SW_OUT/vp_$vp.csv.tmp" -pull_output_dd "$SW_DD")
  fi
  snap=0
  if [[ "$SW_SNAP" == all ]]; then snap=1; else
    for k in $SW_SNAP; do [[ "$k" == "$vp" ]] && snap=1; done
  fi
  if [[ $snap == 1 ]]; then
    args+=(-pull_snapshots "$SW_OUT/vp_${vp}_tmp_snap")
  fi
  timer=()
  if [[ -x /usr/bin/time ]]; then timer=(/usr/bin/time -f '%U %S %e' -o "$SW_OUT/vp_$vp.time.tmp"); fi
  start=$(date +%s)
  [[ -n "${SW_STATE:-}" ]] && args+=(-static_state "$SW_STATE")
  # shellcheck disable=SC2086
  if "${timer[@]}" "$SW_BIN" "${args[@]}" $SW_EXTRA >"$SW_OUT/vp_$vp.log" 2>&1; then
    rc=0; else rc=$?; fi
  [[ -f "$json.tmp" ]] && mv -f "$json.tmp" "$json"
  [[ -f "$SW_OUT/vp_$vp.time.tmp" ]] && mv -f "$SW_OUT/vp_$vp.time.tmp" "$SW_OUT/vp_$vp.time"
  [[ -f "$SW_OUT/vp_$vp.csv.tmp" ]] && mv -f "$SW_OUT/vp_$vp.csv.tmp" "$SW_OUT/vp_$vp.csv"
  for w in t0 tmax rup; do
    f="$SW_OUT/vp_${vp}_tmp_snap_$w.csv"
    [[ -f "$f" ]] && mv -f "$f" "$SW_OUT/vp_${vp}_snap_$w.csv"
  done
  st=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("status","?"))' "$json" 2>/dev/null || echo failed)
  echo "sweep.sh: vp=$vp E1=$SW_E1 status=$st rc=$rc $(( $(date +%s) - start )) s" >&2
  rm -f "$SW_OUT/vp_$vp.lock"
  exit 0
fi

JOBS=2
BIN=${SNAPOFF:-$ROOT/build/snapoff}
KEEP=""
SNAP=""
DD=0
EXTRA=""
FORCE=0
CACHE=1
COLLECT=0
while getopts "j:b:k:s:p:x:fCch" o; do
  case $o in
    j) JOBS=$OPTARG ;;
    b) BIN=$OPTARG ;;
    k) KEEP=$OPTARG ;;
    s) DD=$OPTARG ;;
    p) SNAP=$OPTARG ;;
    x) EXTRA=$OPTARG ;;
    f) FORCE=1 ;;
    C) CACHE=0 ;;
    c) COLLECT=1 ;;
    h) sed -n '2,52p' "$0"; exit 0 ;;
    *) sed -n '2,52p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [[ $COLLECT == 1 ]]; then
  if [[ $# -ne 1 || ! -s "$1/static.json" ]]; then echo "sweep.sh -c OUTDIR: OUTDIR with static.json expected" >&2; exit 2; fi
  OUT=$(cd "$1" && pwd)
else
if [[ $# -ne 4 ]]; then sed -n '2,52p' "$0" >&2; exit 2; fi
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

# ---- F_p(0): one static run, cached
if [[ $FORCE == 1 || ! -s "$OUT/static.json" ]]; then
  echo "sweep.sh: static F_p(0) -> $OUT/static.json" >&2
  stimer=()
  if [[ -x /usr/bin/time ]]; then stimer=(/usr/bin/time -f '%U %S %e' -o "$OUT/static.time"); fi
  # shellcheck disable=SC2086
  "${stimer[@]}" "$BIN" -options_file "$OPTS" -mode static -E1 "$E1" -summary "$OUT/static.json.tmp" -quiet $EXTRA \
    >"$OUT/static.log" 2>&1 || { echo "sweep.sh: static run failed, see $OUT/static.log" >&2; exit 1; }
  mv -f "$OUT/static.json.tmp" "$OUT/static.json"
fi

# ---- which points still need a run
todo=()
for vp in $VPS; do
  if [[ $FORCE == 1 ]] || ! point_done "$OUT" "$vp" "$KEEPN" "$SNAPN"; then todo+=("$vp"); fi
done
echo "sweep.sh: $(wc -w <<<"$VPS") points, ${#todo[@]} to run (E1=$E1, -j $JOBS) in $OUT" >&2

if [[ ${#todo[@]} -gt 0 ]]; then
  SW_STATE=""
  [[ $CACHE == 1 ]] && SW_STATE="$OUT/forcefree.bin"
  export SW_BIN="$BIN" SW_OPTS="$OPTS" SW_E1="$E1" SW_OUT="$OUT" SW_KEEP="$KEEPN" SW_SNAP="$SNAPN" SW_DD="$DD" SW_EXTRA="$EXTRA" SW_STATE SW_FORCE="$FORCE"
  rest=$(printf '%s\n' "${todo[@]}" | sort -g)
  if [[ $CACHE == 1 && ! -s "$SW_STATE" && $JOBS -gt 1 && ${#todo[@]} -gt 1 ]]; then
    # the fastest point alone first: it solves and saves the force-free state
    first=$(tail -n 1 <<<"$rest")
    "$0" --point "$first"
    rest=$(sed '$d' <<<"$rest")
  fi
  # slowest (smallest v_p) first so the parallel jobs finish together
  printf '%s\n' "$rest" | xargs -r -P "$JOBS" -n 1 "$0" --point
fi

fi

# ---- collect (every point of OUTDIR, not just this call's list)
python3 - "$OUT" <<'EOF'
import glob, json, os, sys
out = sys.argv[1]
fp0 = json.load(open(os.path.join(out, "static.json")))["Fp"]
rows = []
for f in glob.glob(os.path.join(out, "vp_*.json")):
    try:
        s = json.load(open(f))
    except Exception:
        continue
    vp = float(os.path.basename(f)[3:-5])
    g = lambda k: s.get(k, float("nan"))
    n = lambda k: "%d" % s[k] if k in s else ""
    cpu, pwall = "", ""
    try:
        last = open(f[:-5] + ".time").read().strip().splitlines()[-1].split()
        cpu = "%.2f" % (float(last[0]) + float(last[1]))
        pwall = "%.2f" % float(last[2])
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
