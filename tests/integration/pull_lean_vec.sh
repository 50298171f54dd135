#!/usr/bin/env bash
# Lean vector operations (issue 12 item 2, src/integrator/nvec_lean.c): IDA's
# element-wise and fused vector operations in single passes must give the
# same numbers as nvecpetsc's Vec calls (same expressions, same order of the
# additions). IDA's step sequence amplifies any last-bit difference to the
# size of the local error (a different summation order changed 641 steps to
# 544 and F_p by 1.8e-5 at R0 = 1, v_p = 0.1), so the check is strict: with
# -ida_lean_vec true and false every summary value but the timings is identical (steps, Newton and Krylov counts, F_p, W,
# E_diss, ...), and so is every CSV row. Also the energy balance of both runs
# is the same. Deterministic planner (-fftw_measure false).
# Cheap scene: dx = 1/512 (N = 2048), -gc_lattice_rule, E1/E0 = 100, vp = 1,
# rtol 1e-6 (about 0.5 s per run).
# The nvecpetsc side calls PETSc's VecAXPY & co., which call the BLAS: the
# check holds with Debian's reference BLAS (plain loops, what
# scripts/install-deps.sh leaves in place); an optimised BLAS (OpenBLAS:
# FMA kernels) rounds those differently, the steps then differ (measured 323
# against 271) and the test says so.
# Usage: pull_lean_vec.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
blas=$(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3 2>/dev/null || echo unknown)
case $blas in
  */blas/libblas.so.3*) ;;
  *) echo "note: the BLAS in use is $blas, not the reference BLAS: a failure below is the BLAS's rounding of the nvecpetsc side (see the header)" ;;
esac
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -vp 1 -fftw_measure false -quiet -pull_output_dd 0.01)
"$exe" "${args[@]}" -ida_lean_vec true -summary L.json -output L.csv
"$exe" "${args[@]}" -ida_lean_vec false -summary P.json -output P.csv
python3 - L.json P.json <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
timing = ("_s",)
fail = 0
keys = [k for k in a if not k.endswith(timing) and k not in ("program",)]
diff = [k for k in keys if a.get(k) != b.get(k)]
for k in diff:
    print(f"FAIL {k}: lean {a.get(k)!r}, nvecpetsc {b.get(k)!r}")
fail |= bool(diff)
missing = sorted(set(keys) ^ set(k for k in b if not k.endswith(timing) and k != "program"))
if missing:
    print(f"FAIL keys present in one summary only: {missing}")
    fail = 1
if a["status"] != "separated":
    print(f"FAIL status {a['status']}")
    fail = 1
print(f"{'ok  ' if not fail else 'FAIL'} {len(keys)} summary values identical (steps {a['steps']}, Fp {a['Fp']!r}, W {a['W']!r}, E_diss {a.get('E_diss')!r})")
sys.exit(1 if fail else 0)
PY
# the header's "# command:" line names the option; every other line must match
if cmp <(grep -v '^# command:' L.csv) <(grep -v '^# command:' P.csv); then
  echo "ok   CSV rows identical ($(grep -vc '^#' L.csv) rows)"
else
  echo "FAIL CSV rows differ"
  exit 1
fi
