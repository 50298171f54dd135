#!/usr/bin/env bash
# Strong scaling and memory per rank of the sphere pull with the distributed
# 2-D transform (issue 14 item 5; docs/performance.md, "Distributed 2-D
# fields"): options/sphere-R1.opts, v_p = 0.01, n x n grids (L = 0.5), a SHORT
# pull segment (-pull_max_steps, default 40 accepted steps: the run ends with
# status "failed", not separated, by design) from a cached force-free state
# (-static_state, computed once per grid by a one-rank run), on 1 and 2 ranks,
# one run at a time. Per run: whole-process CPU and wall, steps_cpu_s and
# CPU per step (-pull_step_timing; summed over the ranks), FFT pairs, Krylov,
# and the peak resident memory of each rank (GNU time's %M, VmHWM) - the
# largest rank is reported.
# Usage: bench/bench_dist.sh SNAPOFF SOURCE_DIR [-n "512 1024"] [-s STEPS] [-o OUTDIR]
set -euo pipefail
exe=$1
src=$2
shift 2
ns="512 1024"
steps=40
out="$(dirname "$exe")/bench_dist"
while [[ $# -gt 0 ]]; do
  case $1 in
    -n) ns=$2; shift 2 ;;
    -s) steps=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    *) echo "bench_dist.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export XDG_CACHE_HOME=${XDG_CACHE_HOME:-$out/cache} # FFTW wisdom of these runs
mpiexec=${MPIEXEC:-mpiexec}
command -v /usr/bin/time > /dev/null || { echo "bench_dist.sh: needs GNU time (/usr/bin/time: apt-get install time)" >&2; exit 2; }
echo "n,P,cpu_s,wall_s,steps,steps_cpu_s,cpu_ms_per_step,fft_pairs,krylov,maxrss_rank_MB,load"
for n in $ns; do
  dx=$(python3 -c "print(0.5 / $n)")
  args=(-options_file "$src/options/sphere-R1.opts" -mode pull -vp 0.01 -dx "$dx" -quiet -pull_max_steps "$steps" -pull_step_timing
        -static_state "$out/state_$n.bin")
  [[ -s $out/state_$n.bin ]] || "$exe" "${args[@]}" -summary "$out/state_$n.json" > /dev/null 2>&1 || true
  for P in 1 2; do
    load=$(cut -d' ' -f1 /proc/loadavg)
    js="$out/run_${n}_np$P.json"
    if [[ $P -eq 1 ]]; then
      /usr/bin/time -f "maxrss %M" -o "$out/time_${n}_np$P.txt" "$exe" "${args[@]}" -summary "$js" > /dev/null 2>&1 || true
    else
      "$mpiexec" -n "$P" /usr/bin/time -f "maxrss %M" -a -o "$out/time_${n}_np$P.txt" "$exe" "${args[@]}" -summary "$js" > /dev/null 2>&1 || true
    fi
    python3 - "$js" "$out/time_${n}_np$P.txt" "$n" "$P" "$load" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
rss = max(int(l.split()[1]) for l in open(sys.argv[2]) if l.startswith("maxrss"))
print(f"{sys.argv[3]},{sys.argv[4]},{s['cpu_s']:.2f},{s['wall_s']:.2f},{s['steps']},{s['steps_cpu_s']:.2f},"
      f"{s['cpu_us_per_step'] / 1e3:.1f},{s['fft_pairs']:g},{s['krylov_iters']},{rss / 1024:.0f},{sys.argv[5]}")
PY
    rm -f "$out/time_${n}_np$P.txt"
  done
done
