#!/usr/bin/env bash
# Regenerates docs/figures/{fig2b,fig3c,fig3d,dmax}.png from the R0 = 1 v_p
# sweeps (scripts/sweep.sh), running whatever points are missing first
# (resumable: finished points are skipped, so a rerun only plots).
#
# Usage: scripts/figures.sh [-n] [-j N] [-b SNAPOFF] [-d SWEEPDIR]
#   -n           plot only, run nothing (sweeps must exist)
#   -j N         parallel snapoff processes (default 2)
#   -b PATH      snapoff binary (default: $SNAPOFF, else build/snapoff)
#   -d DIR       sweep root (default sweeps/, ignored by git)
# Needs gnuplot (scripts/install-deps.sh --figures installs gnuplot-nox) and
# python3. The sweeps (see docs/sweeps.md):
#   R1-E100:  E1/E0 = 100,  19 points 1e-4 ... 1e2 (+ 0.147, 0.316, 0.681),
#             time series kept at 6 v_p
#   R1-E1000: E1/E0 = 1000, 13 points 1e-4 ... 1e2 (+ 0.147, 0.215)
#   R1-E10:   E1/E0 = 10,   13 points 1e-4 ... 1e2 (+ 0.0464, 0.215)
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(dirname "$HERE")
RUN=1 JOBS=2 BIN=${SNAPOFF:-$ROOT/build/snapoff} SW=$ROOT/sweeps
while getopts "nj:b:d:h" o; do
  case $o in
    n) RUN=0 ;;
    j) JOBS=$OPTARG ;;
    b) BIN=$OPTARG ;;
    d) SW=$OPTARG ;;
    *) sed -n '2,16p' "$0"; exit 2 ;;
  esac
done
command -v gnuplot >/dev/null || { echo "figures.sh: no gnuplot (scripts/install-deps.sh --figures)" >&2; exit 1; }
OPTS=$ROOT/options/cylinder-R1.opts
SERIES="0.001,0.01,0.1,0.215,1,10"
if [[ $RUN == 1 ]]; then
  "$HERE/sweep.sh" -j "$JOBS" -b "$BIN" -k "$SERIES" "$OPTS" 100 1e-4:1e2:19 "$SW/R1-E100"
  # refinement around the W maximum and the d_max drop (same sweep.csv)
  "$HERE/sweep.sh" -j "$JOBS" -b "$BIN" "$OPTS" 100 0.147,0.316,0.681 "$SW/R1-E100"
  "$HERE/sweep.sh" -j "$JOBS" -b "$BIN" "$OPTS" 1000 1e-4:1e2:13 "$SW/R1-E1000"
  "$HERE/sweep.sh" -j "$JOBS" -b "$BIN" "$OPTS" 1000 0.147,0.215 "$SW/R1-E1000"
  "$HERE/sweep.sh" -j "$JOBS" -b "$BIN" "$OPTS" 10 1e-4:1e2:13 "$SW/R1-E10"
  "$HERE/sweep.sh" -j "$JOBS" -b "$BIN" "$OPTS" 10 0.0464,0.215 "$SW/R1-E10"
fi
dirs=()
for d in "$SW/R1-E10" "$SW/R1-E100" "$SW/R1-E1000"; do
  [[ -s "$d/sweep.csv" ]] && dirs+=("$d")
done
[[ ${#dirs[@]} -gt 0 ]] || { echo "figures.sh: no sweeps in $SW" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# series of the E1/E0 = 100 sweep (fig3c); sim_0 of figures.gp is its E1
python3 "$HERE/figures_prep.py" "$tmp" "$BIN" "$SW/R1-E100" "${dirs[@]}"
gc=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["gc"])' "$SW/R1-E100/static.json")
mkdir -p "$ROOT/docs/figures"
gnuplot -e "tmp='$tmp'; figdir='$ROOT/docs/figures'; gc=$gc" "$HERE/figures.gp"
echo "figures.sh: wrote $ROOT/docs/figures/{fig2b,fig3c,fig3d,dmax}.png" >&2
