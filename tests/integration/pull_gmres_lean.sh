#!/usr/bin/env bash
# The lean GMRES (-ida_linsol gmres, the default; src/integrator/gmres_lean.c)
# must be SUNDIALS' SPGMR without its copies: the same preconditioner and
# operator calls on the same numbers, the same reductions and QR. IDA's step
# sequence amplifies any last-bit difference to the size of the local error,
# so the check is strict: every summary value but the timings, and every CSV
# row, identical between -ida_linsol gmres and spgmr, in three scenes that
# between them take every path of the solver:
#   1. v_p = 1, rtol 1e-6: converged solves with 1-3 Krylov iterations;
#   2. v_p = 0.01, -ida_maxl 2: short Krylov spaces, many solves end at the
#      space's end with a reduced residual (SUNLS_RES_REDUCED);
#   3. v_p = 1e-3, -pull_accuracy 1e-2, -ida_maxl 1: most solves need no
#      iteration at all (fewer Krylov iterations than Newton iterations: the
#      preconditioned residual is taken as the solution), and the linear
#      convergence failures (lin_conv_fails > 0) take the failure path.
# Cheap grid: dx = 1/512 (N = 2048), -gc_lattice_rule, E1/E0 = 100,
# deterministic planner (-fftw_measure false); ~6 s in all.
# Usage: pull_gmres_lean.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
base=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -fftw_measure false -quiet -pull_output_dd 0.01)
fail=0
scene=0
for extra in "-vp 1" "-vp 0.01 -ida_maxl 2" "-vp 1e-3 -pull_accuracy 1e-2 -ida_maxl 1"; do
  scene=$((scene + 1))
  # shellcheck disable=SC2086
  "$exe" "${base[@]}" $extra -ida_linsol gmres -summary G.json -output G.csv
  # shellcheck disable=SC2086
  "$exe" "${base[@]}" $extra -ida_linsol spgmr -summary S.json -output S.csv
  python3 - G.json S.json "$scene" <<'PY' || fail=1
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
scene = int(sys.argv[3])
skip = ("program", "cpu_us_per_step", "cpu_us_per_later_step", "observe_share")
keys = [k for k in a if not k.endswith("_s") and k not in skip]
bad = [k for k in keys if a.get(k) != b.get(k)]
bad += sorted(set(keys) ^ set(k for k in b if not k.endswith("_s") and k not in skip))
for k in bad:
    print(f"FAIL scene {scene} {k}: gmres {a.get(k)!r}, spgmr {b.get(k)!r}")
fail = bool(bad)
if a["status"] != "separated":
    print(f"FAIL scene {scene}: status {a['status']}")
    fail = True
# the paths the scene is there for
if scene == 3 and not (a["krylov_iters"] < a["newton_iters"] and a["lin_conv_fails"] > 0):
    print(f"FAIL scene 3 does not take the zero-iteration and failure paths: krylov {a['krylov_iters']}, newton {a['newton_iters']}, lin_conv_fails {a['lin_conv_fails']}")
    fail = True
print(f"{'FAIL' if fail else 'ok  '} scene {scene}: {len(keys)} summary values identical (steps {a['steps']}, Newton {a['newton_iters']}, "
      f"Krylov {a['krylov_iters']}, lin_conv_fails {a['lin_conv_fails']}, Fp {a['Fp']!r}, W {a['W']!r})")
sys.exit(1 if fail else 0)
PY
  if cmp -s <(grep -v '^# command:' G.csv) <(grep -v '^# command:' S.csv); then
    echo "ok   scene $scene: CSV rows identical ($(grep -vc '^#' G.csv) rows)"
  else
    echo "FAIL scene $scene: CSV rows differ"
    fail=1
  fi
done
exit $fail
