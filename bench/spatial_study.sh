#!/usr/bin/env bash
# Convergence in space of the dynamic pull-off (issue 4, item 6; results in
# docs/spatial-convergence.md). The R0 = 1 cylinder (options/cylinder-R1.opts:
# L = 4, E1/E0 = 100, sls_maxwell, gc = 0.0175156 held FIXED, spec section 1:
# same physics, other numerics) at dx = 1/n for n = 256, 384, 512, 768, 1024,
# 1536, 2048, 3072, 4096 (-dx; N = 4n = 1024 ... 16384; two halving families,
# 256-...-4096 and 384-...-3072), pulled at v_p = 0.01 (slow) and 1, 10
# (fast), by IDA at -ida_rtol 1e-10 (atol = rtol * gc, the default).
# With -r "1e-10 1e-8" the 1e-8 runs are added and the tables show the change
# from 1e-10 to 1e-8 (the time error).
#
# For X = F_p, W, d_max, E_int_0 (interfacial energy of the initial state) and
# every triple of grids (h, h/2, h/4) present, with values X1, X2, X3:
#   observed order   p  = log2(|X1 - X2| / |X2 - X3|)
#   Richardson       X* = X3 + (X3 - X2) / (2^p - 1)
# and the errors of X(h/4), X(h/2) against X*. A triple whose differences
# change sign is not in the asymptotic range (lattice effects): p is reported
# as "n/m" (non-monotone) and no extrapolation is made from it. Last table:
# fit of X = a + b E_int_0 over the grids with n >= 768 (how much of the dx
# dependence comes from the initial state).
#
# Results in OUTDIR: vp<vp>_n<n>_r<rtol>.json / .log / .meta.json (the
# runner's record: exit status, CPU user+sys, wall), spatial.csv (one row per
# run) and spatial.md (the tables). Run by the grid runner scripts/gridrun.py
# (docs/robustness.md, "Grids of runs"), points accepted on exit: a run that
# ended by itself is not repeated, one killed with the runner is (--fresh:
# all again).
# Cost: 1460 s of CPU time for the default set; -r "1e-10 1e-8" with
# -n "256 512 1024 2048" adds 125 s.
#
# Usage: bench/spatial_study.sh [-b SNAPOFF] [-o OUTDIR] [-j JOBS]
#                               [-v "0.01 1 10"] [-n "256 384 ... 4096"]
#                               [-r "1e-10"] [-t TIMEOUT_S] [--fresh]
# Defaults: build/snapoff, build/spatial, 2 jobs, 1800 s per run.
set -euo pipefail
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe=$src/build/snapoff
out=$src/build/spatial
jobs=2
vps="0.01 1 10"
ns="256 384 512 768 1024 1536 2048 3072 4096"
rtols="1e-10"
tmo=1800
fresh=0
while [[ $# -gt 0 ]]; do
  case $1 in
    -b) exe=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    -v) vps=$2; shift 2 ;;
    -n) ns=$2; shift 2 ;;
    -r) rtols=$2; shift 2 ;;
    -t) tmo=$2; shift 2 ;;
    --fresh) fresh=1; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "spatial_study.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x $exe ]] || { echo "spatial_study.sh: snapoff binary '$exe' not found or not executable (-b)" >&2; exit 2; }
mkdir -p "$out"
[[ $fresh -eq 1 ]] && rm -f "$out"/vp*_n*_r*.json "$out"/vp*_n*_r*.log
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# the points: largest grids and slowest pulls first, so that the two slots stay busy
for r in $rtols; do
  for n in $(echo "$ns" | tr ' ' '\n' | sort -rn); do
    dx=$(python3 -c "import sys; print(repr(1.0 / int(sys.argv[1])))" "$n")
    for vp in $vps; do
      printf '%s\texit\t-\t%s\n' "vp${vp}_n${n}_r${r}" "$(printf '%q ' "$exe" -options_file "$src/options/cylinder-R1.opts" -mode pull -quiet \
        -dx "$dx" -vp "$vp" -ida_rtol "$r" -summary '{summary}')"
    done
  done
done > "$out/points"
python3 "$src/scripts/gridrun.py" run -o "$out" -j "$jobs" --timeout "$tmo" "$out/points"

python3 - "$out" "$vps" "$ns" "$rtols" "$src/scripts" <<'PY'
import csv, json, math, os, sys
out, vps, rtols = sys.argv[1], sys.argv[2].split(), sys.argv[4].split()
sys.path.insert(0, sys.argv[5])
import gridrun
ns = sorted(int(n) for n in sys.argv[3].split())
rfine = min(rtols, key=float)
data, rows, bad = {}, [], 0
for vp in vps:
    for n in ns:
        for r in rtols:
            s = gridrun.load_summary(out, f"vp{vp}_n{n}_r{r}") or {}
            meta = gridrun.load_meta(out, f"vp{vp}_n{n}_r{r}") or {}
            ok = s.get("status") == "separated"
            bad += not ok
            if ok:
                s["cpu_s"] = round(meta["cpu_s"], 2) if "cpu_s" in meta else ""
            data[(vp, n, r)] = s if ok else None
            rows.append([vp, n, r, s.get("status", "missing"), s.get("Fp", ""), s.get("W", ""), s.get("d_max", ""),
                         s.get("z0", ""), s.get("E_int_0", ""), s.get("steps", ""), round(meta["cpu_s"], 2) if "cpu_s" in meta else ""])
with open(os.path.join(out, "spatial.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["vp", "n", "rtol", "status", "Fp", "W", "d_max", "z0", "E_int_0", "steps", "cpu_s"])
    w.writerows(rows)
keys = ("Fp", "W", "d_max", "E_int_0")
# doubling triples (n, 2n, 4n) among the grids
triples = [(n, 2 * n, 4 * n) for n in ns if 2 * n in ns and 4 * n in ns]
md = []
for vp in vps:
    md.append(f"### v_p = {vp}\n")
    others = [r for r in rtols if r != rfine]
    md.append("| 1/dx | N | F_p | W | d_max | z0 | E_int_0 | steps | CPU [s] |"
              + "".join(f" F_p, W: rtol {r} vs {rfine} |" for r in others))
    md.append("|---|---|---|---|---|---|---|---|---|" + "---|" * len(others))
    for n in ns:
        s = data[(vp, n, rfine)]
        if not s:
            md.append(f"| {n} | {4 * n} | (not separated) |" + " |" * (6 + len(others)))
            continue
        te = []
        for r in others:
            o = data[(vp, n, r)]
            te.append(f"{(o['Fp'] - s['Fp']) / s['Fp']:+.1e}, {(o['W'] - s['W']) / s['W']:+.1e}" if o else "")
        md.append(f"| {n} | {4 * n} | {s['Fp']:.9f} | {s['W']:.9f} | {s['d_max']:.6f} | {s['z0']:.9f} | {s['E_int_0']:.9e} | "
                  f"{s['steps']} | {s['cpu_s']} |" + "".join(f" {t} |" for t in te))
    md.append("")
    if not triples:
        continue
    md.append("| quantity | grids | differences X(h) - X(h/2), X(h/2) - X(h/4), relative to X(h/4) | p | Richardson X* | error of X(h/4), of X(h/2) against X* |")
    md.append("|---|---|---|---|---|---|")
    for k in keys:
        for t in triples:
            xs = [data[(vp, n, rfine)][k] if data[(vp, n, rfine)] else None for n in t]
            if any(x is None for x in xs):
                continue
            d1, d2 = xs[0] - xs[1], xs[1] - xs[2]
            if d1 == 0 or d2 == 0 or (d1 > 0) != (d2 > 0):
                p, rich, e = "n/m", "n/m", ""
            else:
                pv = math.log2(abs(d1) / abs(d2))
                p = f"{pv:.2f}"
                if pv > 0:
                    xr = xs[2] + (xs[2] - xs[1]) / (2 ** pv - 1)
                    rich, e = f"{xr:.9g}", f"{abs(xs[2] - xr) / abs(xr):.1e}, {abs(xs[1] - xr) / abs(xr):.1e}"
                else:
                    rich, e = "n/m", ""
            md.append(f"| {k} | {t[0]}-{t[1]}-{t[2]} | {d1 / xs[2]:+.2e}, {d2 / xs[2]:+.2e} | {p} | {rich} | {e} |")
    md.append("")
# How much of the dx dependence is the initial state? Fit X = a + b E_int_0 over the grids
# with n >= 768 (E_int_0 = interfacial energy of the relaxed force-free state at t = 0,
# about -dgamma times its contact width) and report the residuals.
md.append("### Dependence on the initial state (fit X = a + b E_int_0 over the grids with 1/dx >= 768)\n")
md.append("| v_p | quantity | grids | slope b | spread of X (max - min)/X | RMS residual / X | max residual / X |")
md.append("|---|---|---|---|---|---|---|")
for vp in vps:
    for k in ("Fp", "W", "d_max"):
        sub = [n for n in ns if n >= 768 and data[(vp, n, rfine)]]
        if len(sub) < 3:
            continue
        xs = [data[(vp, n, rfine)]["E_int_0"] for n in sub]
        ys = [data[(vp, n, rfine)][k] for n in sub]
        m = len(sub)
        mx, my = sum(xs) / m, sum(ys) / m
        sxx = sum((x - mx) ** 2 for x in xs)
        if sxx == 0:
            continue
        b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
        res = [(y - (my + b * (x - mx))) / my for x, y in zip(xs, ys)]
        md.append(f"| {vp} | {k} | {', '.join(map(str, sub))} | {b:.4g} | {(max(ys) - min(ys)) / my:.1e} | "
                  f"{(sum(r * r for r in res) / m) ** 0.5:.1e} | {max(abs(r) for r in res):.1e} |")
md.append("")
text = "\n".join(md) + "\n"
open(os.path.join(out, "spatial.md"), "w").write(text)
print(text)
print(f"spatial: {len(rows) - bad} of {len(rows)} runs separated")
sys.exit(1 if bad else 0)
PY
