#!/usr/bin/env bash
# Benchmark of -mode pull (docs/performance.md): wall time, accepted steps,
# residual evaluations and FFT pairs per accepted step for the cylinder scenes
# options/cylinder-R{1,8,64}.opts (E1/E0 = 100, sls_maxwell, -integrator ida
# unless given) at v_p = 0.01 and 1. One run at a time (the numbers are wall
# times). The issue's targets: R0 = 64 at v_p = 0.01 to separation in < 2 min;
# < 15 FFT pairs per accepted step on average.
#
# Columns: R0, vp, N, status, wall_s (whole run), static_s (force-free state),
# pull_s (= wall_s - static_s), steps, rejected, res/step (residual
# evaluations of the DAE per accepted step), fft/step (FFT pairs of the DAE:
# residuals, J v, preconditioner), fft_all/step (all transform pairs of the
# pull, including the observation: energies, dense-output evaluations; the
# static solver's pairs are not included), Fp, W.
#
# With -b BENCH_SPECTRAL (the bench_spectral binary), also the lean-step
# columns of issue 12 item 2 (docs/performance.md "Lean steps"): cpu_us/step
# (CPU per accepted step of the stepping loop, without the first step:
# cpu_us_per_later_step of the summary, -pull_step_timing), obs (observe_share: the part of it
# spent observing), pair_us (the bare FFTW pair of bench_spectral at this N,
# ESTIMATE plans if -fftw_measure false is among the extra options, else
# MEASURE), target_us = 1.5 x fft_all/step x pair_us (+ 50 us at N = 4096),
# and x_target = cpu_us/step / target_us (met when <= 1).
#
# Usage: bench/bench_pull.sh SNAPOFF_BINARY SOURCE_DIR [-r "1 8"] [-v "0.01 1"]
#                            [-o OUTDIR] [-s STATEDIR] [-b BENCH_SPECTRAL] [-- extra snapoff options]
# -s STATEDIR: cache the force-free state of each scene in
# STATEDIR/forcefree_R<R0>.bin (-static_state): the first run of a scene
# computes it (its static_s is the solve), later runs load it (static_s ~ 0).
# Defaults: -r "1 8" (R0 = 64: add -r "1 8 64"; its N = 262144), -v "0.01 1",
# OUTDIR a temporary folder (removed at the end).
set -euo pipefail
exe=$1
src=$2
shift 2
r0s="1 8"
vps="0.01 1"
out=""
statedir=""
bench=""
extra=()
while [[ $# -gt 0 ]]; do
  case $1 in
    -r) r0s=$2; shift 2 ;;
    -v) vps=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    -s) statedir=$2; shift 2 ;;
    -b) bench=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "bench_pull.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [[ -z $out ]]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "# bench_pull: $exe, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), extra options: ${extra[*]:-none}"
planner=measure
for o in "${extra[@]}"; do [[ $o == false && ${prev:-} == -fftw_measure ]] && planner=estimate; prev=$o; done
echo "# load $(cut -d' ' -f1-3 /proc/loadavg); FFT pair time for the target: bare $planner pair of ${bench:-(no -b: not computed)}"
printf '%-4s %-6s %-7s %-9s %8s %8s %8s %7s %6s %8s %8s %12s %-11s %-11s' \
  R0 vp N status wall_s static_s pull_s steps rej res/step fft/step fft_all/step Fp W
[[ -n $bench ]] && printf ' %12s %6s %8s %10s %9s' cpu_us/step obs pair_us target_us x_target
printf '\n'
declare -A pair_us=()
for r0 in $r0s; do
  for vp in $vps; do
    js=$out/R${r0}_vp${vp}.json
    rc=0
    state=()
    if [[ -n $statedir ]]; then mkdir -p "$statedir"; state=(-static_state "$statedir/forcefree_R${r0}.bin"); fi
    "$exe" -options_file "$src/options/cylinder-R${r0}.opts" -mode pull -vp "$vp" -quiet -summary "$js" -pull_step_timing "${state[@]}" "${extra[@]}" \
      > "$out/R${r0}_vp${vp}.out" 2> "$out/R${r0}_vp${vp}.err" || rc=$?
    pus=""
    if [[ -n $bench ]]; then
      n=$((4096 * r0))
      if [[ -z ${pair_us[$n]:-} ]]; then
        col=3; [[ $planner == measure ]] && col=4
        pair_us[$n]=$("$bench" -bench_n "$n" | awk -v c=$col '$1 == '"$n"' {print $c}')
      fi
      pus=${pair_us[$n]}
    fi
    python3 - "$js" "$r0" "$vp" "$rc" "$out/R${r0}_vp${vp}.err" "$pus" <<'PY'
import json, os, sys
js, r0, vp, rc, err, pus = sys.argv[1:7]
if not os.path.exists(js):
    print(f"{r0:<4} {vp:<6} error rc {rc}: {open(err).read().strip()[:200]}")
    sys.exit(0)
s = json.load(open(js))
n = max(s["steps"], 1)
pull = s["wall_s"] - s["wall_static_s"]
# the static solver's transform pairs are not in the DAE counter; the total
# counter includes them, so report the DAE and the observation separately
print(f"{r0:<4} {vp:<6} {s['N']:<7} {s['status']:<9} {s['wall_s']:8.2f} {s['wall_static_s']:8.2f} {pull:8.2f} "
      f"{s['steps']:7d} {s['rejected_steps']:6d} {s['residual_evals'] / n:8.2f} {s['fft_pairs_dae_per_step']:8.2f} "
      f"{s.get('fft_pairs_pull', s['fft_pairs']) / n:12.2f} {s.get('Fp', float('nan')):<11.7g} {s['W']:<11.7g}", end="")
if pus:
    pair = float(pus)
    cpu = s.get("cpu_us_per_later_step", float("nan"))
    target = 1.5 * s.get("fft_pairs_pull", s["fft_pairs"]) / n * pair + (50.0 if s["N"] == 4096 else 0.0)
    print(f" {cpu:12.1f} {s.get('observe_share', float('nan')):6.3f} {pair:8.2f} {target:10.1f} {cpu / target:9.2f}", end="")
print()
PY
  done
done
