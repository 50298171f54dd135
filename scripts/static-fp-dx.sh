#!/usr/bin/env bash
# Plots the measured static F_p(0) deviation from the continuum value against
# the grid spacing (docs/data/static_fp_dx.csv) into
# docs/figures/static_fp_dx.png, with the issue's tolerances as lines.
# Needs gnuplot (scripts/install-deps.sh --figures) and python3.
# Usage: scripts/static-fp-dx.sh [DATA.csv] [OUT.png]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
data=${1:-$ROOT/docs/data/static_fp_dx.csv}
out=${2:-$ROOT/docs/figures/static_fp_dx.png}
command -v gnuplot > /dev/null || { echo "static-fp-dx.sh: gnuplot not found (bash scripts/install-deps.sh --figures)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# one block per R0: 1/dx, deviation of the average and of the highest tooth [%]
python3 - "$data" "$tmp" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
for R0 in sorted({float(r["R0"]) for r in rows}):
    Fth = (27 * math.pi * 0.01**2 * R0 / 16) ** (1 / 3)
    with open(f"{sys.argv[2]}/R{R0:g}.dat", "w") as f:
        for r in sorted((r for r in rows if float(r["R0"]) == R0), key=lambda r: -float(r["dx"])):
            f.write(f"{1 / float(r['dx']):g} {100 * (float(r['Fp']) / Fth - 1):.6g} {100 * (float(r['Fp_tooth']) / Fth - 1):.6g}\n")
PY
gnuplot <<GP
set terminal pngcairo size 800,560 enhanced font ',12'
set output '$out'
set logscale xy
set grid
set xrange [200:3000]; set yrange [3e-3:10]
set xlabel '1/{/Symbol D}x'
set ylabel '(F_p - F_{th})/F_{th}  [%]'
set key top right
set title 'static F_p(0), g_c fixed: saw-tooth average (filled), highest tooth (open)' font ',11'
set arrow from 200,0.5 to 3000,0.5 nohead dt 2 lc rgb '#1f77b4'
set arrow from 200,0.15 to 3000,0.15 nohead dt 2 lc rgb '#d62728'
set arrow from 200,0.1 to 3000,0.1 nohead dt 2 lc rgb '#2ca02c'
set label 'tol. R_0 = 1' at 1900,0.58 tc rgb '#1f77b4' font ',9'
set label 'tol. R_0 = 8' at 1900,0.175 tc rgb '#d62728' font ',9'
set label 'tol. R_0 = 64' at 1900,0.085 tc rgb '#2ca02c' font ',9'
plot '$tmp/R1.dat' u 1:2 w lp pt 7 lc rgb '#1f77b4' title 'R_0 = 1', \
     '$tmp/R1.dat' u 1:3 w p pt 6 lc rgb '#1f77b4' notitle, \
     '$tmp/R8.dat' u 1:2 w lp pt 5 lc rgb '#d62728' title 'R_0 = 8', \
     '$tmp/R8.dat' u 1:3 w p pt 4 lc rgb '#d62728' notitle, \
     '$tmp/R64.dat' u 1:2 w lp pt 9 lc rgb '#2ca02c' title 'R_0 = 64', \
     '$tmp/R64.dat' u 1:3 w p pt 8 lc rgb '#2ca02c' notitle
GP
echo "wrote $out"
