#!/usr/bin/env bash
# Regenerates every figure of docs/sweeps.md, docs/figures/{fig1c,fig2a,fig2b,
# fig3c,fig3d,figS3,dmax}.png, from the v_p sweeps of scripts/sweep.sh,
# running whatever sweep points are missing first (resumable: finished points
# are skipped, so a rerun only plots). Missing sweeps are left out of the
# figures and named in their titles and on stderr.
#
# Usage: scripts/figures.sh [-n] [-j N] [-b SNAPOFF] [-d SWEEPDIR] [-R "1 8 64"]
#                           [-S "CSV ..."]
#   -n           plot only, run nothing (uses whatever sweeps exist)
#   -j N         parallel snapoff processes (default 2)
#   -b PATH      snapoff binary (default: $SNAPOFF, else build/snapoff)
#   -d DIR       sweep root (default sweeps/, ignored by git)
#   -R LIST      tip radii whose E1/E0 = 100 sweep is run (default "1 8";
#                R0 = 64 costs ~20 min per point: add it explicitly)
#   -S LIST      time-series CSVs (-output of -mode pull) for fig. S3
#                (default: the kept series of sweeps/R64-E100, else R8-E100 as
#                a labelled stand-in)
# Needs gnuplot (scripts/install-deps.sh --figures installs gnuplot-nox) and
# python3. The sweeps (see docs/sweeps.md):
#   R1-E100:  E1/E0 = 100,  19 points 1e-4 ... 1e2 (+ 0.147, 0.316, 0.681),
#             time series and snapshots kept at 6 v_p
#   R1-E1000: E1/E0 = 1000, 13 points 1e-4 ... 1e2 (+ 0.147, 0.215)
#   R1-E10:   E1/E0 = 10,   13 points 1e-4 ... 1e2 (+ 0.0464, 0.215)
#   R8-E100:  R0 = 8, E1/E0 = 100, 13 points 1e-4 ... 1e2 (+ 0.464, 1.47,
#             2.15), series and snapshots of every point
#   R64-E100: R0 = 64, E1/E0 = 100, 13 points 1e-4 ... 1e2, series of every
#             point, snapshots at 1e-3, 1e-2, 0.1, 1 (only with -R "... 64")
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(dirname "$HERE")
RUN=1 JOBS=2 BIN=${SNAPOFF:-$ROOT/build/snapoff} SW=$ROOT/sweeps RADII="1 8" S3=""
while getopts "nj:b:d:R:S:h" o; do
  case $o in
    n) RUN=0 ;;
    j) JOBS=$OPTARG ;;
    b) BIN=$OPTARG ;;
    d) SW=$OPTARG ;;
    R) RADII=$OPTARG ;;
    S) S3=$OPTARG ;;
    h) sed -n '2,28p' "$0"; exit 0 ;;
    *) sed -n '2,28p' "$0" >&2; exit 2 ;;
  esac
done
command -v gnuplot >/dev/null || { echo "figures.sh: no gnuplot (scripts/install-deps.sh --figures)" >&2; exit 1; }
[[ -x "$BIN" ]] || { echo "figures.sh: no snapoff binary at $BIN (-b or \$SNAPOFF)" >&2; exit 1; }
O=$ROOT/options
SERIES="0.001,0.01,0.1,0.215,1,10"
if [[ $RUN == 1 ]]; then
  sw() { "$HERE/sweep.sh" -j "$JOBS" -b "$BIN" "$@"; }
  for r in $RADII; do
    case $r in
      1)
        sw -k "$SERIES" -p "$SERIES" "$O/cylinder-R1.opts" 100 1e-4:1e2:19 "$SW/R1-E100"
        # refinement around the W maximum and the d_max drop (same sweep.csv)
        sw "$O/cylinder-R1.opts" 100 0.147,0.316,0.681 "$SW/R1-E100"
        sw "$O/cylinder-R1.opts" 1000 1e-4:1e2:13 "$SW/R1-E1000"
        sw "$O/cylinder-R1.opts" 1000 0.147,0.215 "$SW/R1-E1000"
        sw "$O/cylinder-R1.opts" 10 1e-4:1e2:13 "$SW/R1-E10"
        sw "$O/cylinder-R1.opts" 10 0.0464,0.215 "$SW/R1-E10" ;;
      8)
        sw -k all -p all "$O/cylinder-R8.opts" 100 1e-4:1e2:13 "$SW/R8-E100"
        # refinement around the W maximum and the d_max drop
        sw -k all -p all "$O/cylinder-R8.opts" 100 0.464,1.47,2.15 "$SW/R8-E100" ;;
      64)
        sw -k all -p 0.001,0.01,0.1,1 "$O/cylinder-R64.opts" 100 1e-4:1e2:13 "$SW/R64-E100" ;;
      *) echo "figures.sh: no sweep defined for R0 = $r" >&2; exit 2 ;;
    esac
  done
fi
# sweep.csv of every sweep from its summaries (also points finished by a
# sweep that is still running or was stopped)
for d in "$SW"/R*-E*/; do
  [[ -s "$d/static.json" ]] && "$HERE/sweep.sh" -c "$d"
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck disable=SC2086
python3 "$HERE/figures_prep.py" "$tmp" "$BIN" "$SW" $S3
gc=$(python3 -c 'import glob, json, sys
f = sorted(glob.glob(sys.argv[1] + "/R*-E*/static.json"))
print(json.load(open(f[0]))["gc"] if f else 0.0175156)' "$SW")
mkdir -p "$ROOT/docs/figures"
# a figure without data is not left behind stale
rm -f "$ROOT"/docs/figures/{fig1c,fig2a,fig2b,fig3c,fig3d,figS3,dmax}.png
gnuplot -e "tmp='$tmp'; figdir='$ROOT/docs/figures'; gc=$gc" "$HERE/figures.gp"
cp "$tmp/tables.md" "$SW/tables.md"
echo "figures.sh: tables of every sweep: $SW/tables.md" >&2
ls -1 "$ROOT"/docs/figures/{fig1c,fig2a,fig2b,fig3c,fig3d,figS3,dmax}.png 2>/dev/null | sed 's/^/figures.sh: /' >&2
