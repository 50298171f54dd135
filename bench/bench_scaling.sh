#!/usr/bin/env bash
# Scaling benchmark of the contact solver (issue 11; docs/performance.md):
# R0 in {1, 8, 64} x {force-free state, -mode static F_p(0), pull at
# v_p = 0.01, 0.1, 1} and the sphere at 256^2 and 512^2 (pull v_p = 0.01), for
# each contact preconditioner given (default: "fourier default", i.e. the
# Fourier-diagonal preconditioner of the earlier code everywhere, the DAE's
# and the static solver's SPD surrogate (-contact_pc_type and
# -contact_spd_pc_type), and snapoff's defaults: nystrom in the pull's DAE;
# in the static solver fourier for the force-free state and nystrom for the
# continuation unless the zone exceeds -contact_nystrom_max_fraction of the
# cell (R0 = 1: fourier); any registered type can be named too). Every run is
# a whole process without a cached state; one run at a time (the figures are
# CPU seconds of one process on one core).
#
# Columns: scene, pc, cpu_s, newton, krylov, krylov/newton, fft (all transform
# pairs of the process), fft/step (the DAE's pairs per accepted step), F_p, W
# (W_static for -mode static), and for the pulls the force-free part
# (ff_cpu_s, its Newton and Krylov iterations). The force-free-state row of a
# scene is the force-free part of its v_p = 0.1 pull: its cpu_s is the solve
# alone (forcefree_solve_cpu_s), and the process from its start to the state
# (start-up, model, FFTW plans; forcefree_cpu_s) is printed beside it.
#
# Resumable: each run's JSON summary is kept in OUTDIR (default
# build/bench_scaling) and a run whose summary exists is not repeated; delete
# the file to measure again. R0 = 64 and 512^2 take hours with the fourier
# preconditioner: select rows with -r, -v, -s, -p, or -m (static, pull).
#
# Usage: bench/bench_scaling.sh SNAPOFF SOURCE_DIR [-r "1 8 64"] [-v "0.01 0.1 1"]
#          [-s "256 512"] [-p "fourier nystrom"] [-m "static pull"] [-o OUTDIR]
#          [--table-only] [-- extra snapoff options]
set -euo pipefail
exe=$1
src=$2
shift 2
r0s="1 8 64"
vps="0.01 0.1 1"
sph="256 512"
pcs="fourier default"
modes="static pull"
out="$(dirname "$exe")/bench_scaling"
table_only=0
extra=()
while [[ $# -gt 0 ]]; do
  case $1 in
    -r) r0s=$2; shift 2 ;;
    -v) vps=$2; shift 2 ;;
    -s) sph=$2; shift 2 ;;
    -p) pcs=$2; shift 2 ;;
    -m) modes=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    --table-only) table_only=1; shift ;;
    --) shift; extra=("$@"); break ;;
    *) echo "bench_scaling.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

run() { # name, options...
  local name=$1
  shift
  local js="$out/$name.json"
  [[ -s $js ]] && return 0
  [[ $table_only -eq 1 ]] && return 0
  echo "bench_scaling: $name (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  if ! "$exe" "$@" -quiet -summary "$js.tmp" "${extra[@]}" > "$out/$name.log" 2>&1; then
    echo "bench_scaling: $name FAILED (see $out/$name.log)" >&2
    rm -f "$js.tmp"
    return 0
  fi
  mv "$js.tmp" "$js"
}

for pc in $pcs; do
  for r in $r0s; do
    opts=(-options_file "$src/options/cylinder-R$r.opts")
    [[ $pc != default ]] && opts+=(-contact_pc_type "$pc")
    # the static rows: the SPD surrogate of the trust-region steps too (-contact_pc_type alone leaves
    # the continuation on its default, nystrom where the zone is small). Not in the pulls: their
    # force-free state keeps the default (fourier), whose lattice-trapped minimum the pulls start from
    [[ $pc != default ]] && sp=(-contact_spd_pc_type "$pc") || sp=()
    [[ " $modes " == *" static "* ]] && run "static_R${r}_$pc" "${opts[@]}" "${sp[@]}" -mode static
    if [[ " $modes " == *" pull "* ]]; then
      for vp in $vps; do run "pull_R${r}_vp${vp}_$pc" "${opts[@]}" -mode pull -vp "$vp"; done
    fi
  done
  if [[ " $modes " == *" pull "* ]]; then
    for n in $sph; do
      dx=$(python3 -c "print(0.5/$n)")
      sopts=(-options_file "$src/options/sphere-R1.opts" -dx "$dx")
      [[ $pc != default ]] && sopts+=(-contact_pc_type "$pc")
      run "sphere_${n}_vp0.01_$pc" "${sopts[@]}" -mode pull -vp 0.01
    done
  fi
done

python3 - "$out" "$r0s" "$vps" "$sph" "$pcs" <<'PY'
import json, os, sys
out, r0s, vps, sph, pcs = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4].split(), sys.argv[5].split()
def load(name):
    p = os.path.join(out, name + ".json")
    return json.load(open(p)) if os.path.exists(p) and os.path.getsize(p) > 0 else None
hdr = f"{'scene':<26} {'pc':<9} {'cpu_s':>8} {'newton':>7} {'krylov':>8} {'K/N':>6} {'fft':>9} {'fft/step':>8} {'F_p':>11} {'W':>11}"
print(hdr)
print("-" * len(hdr))
def row(scene, pc, d, ff=False):
    if d is None:
        print(f"{scene:<26} {pc:<9} {'(not run)':>8}")
        return
    if ff:
        # cpu_s: the solve alone (forcefree_solve_cpu_s); in brackets the
        # process from its start to the state (MPI/PETSc start-up, model,
        # FFTW plans included: forcefree_cpu_s)
        n, k, cpu = d.get("forcefree_newton_iters", 0), d.get("forcefree_krylov_iters", 0), d.get("forcefree_solve_cpu_s", float("nan"))
        tot = d.get("forcefree_cpu_s", float("nan"))
        print(f"{scene:<26} {pc:<9} {cpu:8.3f} {n:7d} {k:8d} {k/max(n,1):6.2f} {d.get('fft_pairs_static',0):9.0f} {'':>8} {'':>11} {'':>11}"
              f"  (start to state {tot:.2f} s)")
        return
    n, k = d.get("newton_iters", 0), d.get("krylov_iters", 0)
    fps = d.get("fft_pairs_dae_per_step")
    W = d.get("W", d.get("W_static"))
    print(f"{scene:<26} {pc:<9} {d['cpu_s']:8.2f} {n:7d} {k:8d} {k/max(n,1):6.2f} {d.get('fft_pairs',0):9.0f} "
          f"{(f'{fps:8.2f}' if fps is not None else ''):>8} {d['Fp']:11.7g} {(f'{W:11.6g}' if W is not None else ''):>11}")
for r in r0s:
    for pc in pcs:
        row(f"R0={r} force-free state", pc, load(f"pull_R{r}_vp0.1_{pc}"), ff=True)
    for pc in pcs:
        row(f"R0={r} static F_p(0)", pc, load(f"static_R{r}_{pc}"))
    for vp in vps:
        for pc in pcs:
            row(f"R0={r} pull vp={vp}", pc, load(f"pull_R{r}_vp{vp}_{pc}"))
for n in sph:
    for pc in pcs:
        row(f"sphere {n}^2 pull vp=0.01", pc, load(f"sphere_{n}_vp0.01_{pc}"))
print(f"(force-free rows: cpu_s is the solve alone, the process from its start to the state in brackets; "
      f"pull rows: cpu_s is the whole process, force-free state included; K/N = Krylov per Newton of the DAE; "
      f"summaries in {out})")
PY
