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
#   -x "ARGS"      extra snapoff options for every run (static and pull)
#   -f             force: rerun every point (ignores existing summaries)
#
# Resumable: a point whose OUTDIR/vp_<vp>.json exists with status "separated"
# (and, if kept, whose OUTDIR/vp_<vp>.csv exists) is skipped; others are rerun.
# F_p(0) comes from OUTDIR/static.json (the saw-tooth average Fp of
# -mode static), computed once and cached.
#
# Files in OUTDIR: static.json, vp_<vp>.json, vp_<vp>.log (stderr), vp_<vp>.csv
# (kept series), sweep.csv with columns
#   vp,Fp,Fp_over_Fp0,v_at_max,w_at_max,d_max,W,steps,wall_s,status,sigma_c_w
# (sigma_c_w = sigma_c w at t_max, the cohesive bound; rows sorted by v_p).
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(dirname "$HERE")

# ---- internal entry point: one pull (called through xargs)
if [[ "${1:-}" == "--point" ]]; then
  vp=$2
  : "${SW_BIN:?}" "${SW_OPTS:?}" "${SW_E1:?}" "${SW_OUT:?}"
  json="$SW_OUT/vp_$vp.json"
  args=(-options_file "$SW_OPTS" -mode pull -E1 "$SW_E1" -vp "$vp"
        -summary "$json.tmp" -pull_progress 0)
  keep=0
  if [[ "$SW_KEEP" == all ]]; then keep=1; else
    for k in $SW_KEEP; do [[ "$k" == "$vp" ]] && keep=1; done
  fi
  if [[ $keep == 1 ]]; then
    args+=(-output "$SW_OUT/vp_$vp.csv.tmp" -pull_output_dd "$SW_DD")
  fi
  start=$(date +%s)
  # shellcheck disable=SC2086
  if "$SW_BIN" "${args[@]}" $SW_EXTRA >"$SW_OUT/vp_$vp.log" 2>&1; then
    rc=0; else rc=$?; fi
  [[ -f "$json.tmp" ]] && mv -f "$json.tmp" "$json"
  [[ -f "$SW_OUT/vp_$vp.csv.tmp" ]] && mv -f "$SW_OUT/vp_$vp.csv.tmp" "$SW_OUT/vp_$vp.csv"
  st=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("status","?"))' "$json" 2>/dev/null || echo failed)
  echo "sweep.sh: vp=$vp E1=$SW_E1 status=$st rc=$rc $(( $(date +%s) - start )) s" >&2
  exit 0
fi

JOBS=2
BIN=${SNAPOFF:-$ROOT/build/snapoff}
KEEP=""
DD=0
EXTRA=""
FORCE=0
while getopts "j:b:k:s:x:fh" o; do
  case $o in
    j) JOBS=$OPTARG ;;
    b) BIN=$OPTARG ;;
    k) KEEP=$OPTARG ;;
    s) DD=$OPTARG ;;
    x) EXTRA=$OPTARG ;;
    f) FORCE=1 ;;
    h) sed -n '2,31p' "$0"; exit 0 ;;
    *) sed -n '2,31p' "$0" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [[ $# -ne 4 ]]; then sed -n '2,31p' "$0" >&2; exit 2; fi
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
KEEPN=""
if [[ "$KEEP" == all ]]; then KEEPN=all
elif [[ -n "$KEEP" ]]; then
  KEEPN=$(python3 -c 'import sys; print(" ".join("%.3g" % float(x) for x in sys.argv[1].replace(","," ").split()))' "$KEEP")
fi

# ---- F_p(0): one static run, cached
if [[ $FORCE == 1 || ! -s "$OUT/static.json" ]]; then
  echo "sweep.sh: static F_p(0) -> $OUT/static.json" >&2
  # shellcheck disable=SC2086
  "$BIN" -options_file "$OPTS" -mode static -E1 "$E1" -summary "$OUT/static.json.tmp" -quiet $EXTRA \
    >"$OUT/static.log" 2>&1 || { echo "sweep.sh: static run failed, see $OUT/static.log" >&2; exit 1; }
  mv -f "$OUT/static.json.tmp" "$OUT/static.json"
fi

# ---- which points still need a run
todo=()
for vp in $VPS; do
  json="$OUT/vp_$vp.json"
  need=1
  if [[ $FORCE == 0 && -s "$json" ]] &&
     python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1])).get("status")=="separated" else 1)' "$json" 2>/dev/null; then
    need=0
    if [[ "$KEEPN" == all || " $KEEPN " == *" $vp "* ]] && [[ ! -s "$OUT/vp_$vp.csv" ]]; then need=1; fi
  fi
  [[ $need == 1 ]] && todo+=("$vp")
done
echo "sweep.sh: $(wc -w <<<"$VPS") points, ${#todo[@]} to run (E1=$E1, -j $JOBS) in $OUT" >&2

if [[ ${#todo[@]} -gt 0 ]]; then
  export SW_BIN="$BIN" SW_OPTS="$OPTS" SW_E1="$E1" SW_OUT="$OUT" SW_KEEP="$KEEPN" SW_DD="$DD" SW_EXTRA="$EXTRA"
  # slowest (smallest v_p) first so the parallel jobs finish together
  printf '%s\n' "${todo[@]}" | sort -g | xargs -P "$JOBS" -n 1 "$0" --point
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
    rows.append((vp, g("Fp"), g("Fp") / fp0, g("v_at_max"), g("w_at_max"), g("d_max"),
                 g("W"), s.get("steps", 0), g("wall_s"), s.get("status", "?"), g("sigma_c_w_at_max")))
rows.sort()
with open(os.path.join(out, "sweep.csv"), "w") as fh:
    fh.write("# Fp0 = %.10g (static saw-tooth average, static.json)\n" % fp0)
    fh.write("vp,Fp,Fp_over_Fp0,v_at_max,w_at_max,d_max,W,steps,wall_s,status,sigma_c_w\n")
    for r in rows:
        fh.write("%.6g,%.10g,%.8g,%.8g,%.8g,%.8g,%.8g,%d,%.3f,%s,%.8g\n" % r)
bad = [r[0] for r in rows if r[9] != "separated"]
print("sweep.sh: %s (%d points%s)" % (os.path.join(out, "sweep.csv"), len(rows),
      ", not separated: %s" % bad if bad else ""), file=sys.stderr)
EOF
