#!/usr/bin/env bash
# FFTW wisdom file (-fftw_wisdom, src/spectral.c), on the coarse pull of
# tests/integration/pull_output.sh (dx = 1/256, -gc_lattice_rule, vp = 0.1):
#  1. -fftw_measure true -fftw_wisdom FILE: the first run creates FILE; a
#     second run reads it, plans the same transforms (FFTW takes a plan found
#     in wisdom instead of timing again), so its F_p equals the first run's to
#     1e-9 relative (expected: bit for bit, the same arithmetic on the same
#     plans; without the shared wisdom two MEASURE runs may differ at ~1e-6,
#     as -fftw_measure true and false do on this scene), and does not rewrite
#     FILE (no new wisdom: same bytes);
#  2. the default location is $XDG_CACHE_HOME/snapoff/fftw-wisdom;
#  3. -fftw_wisdom none and -fftw_measure false write nothing at all;
#  4. a corrupt FILE is ignored (exit 0, nothing on stderr) and replaced by
#     valid wisdom; a FILE that cannot be written (its folder is a regular
#     file, which stops root too) is silent: exit 0, nothing on stderr;
#  5. two runs at once on one FILE: a large one (N = 262144, planning takes
#     seconds) starts first, a small one starts, plans and writes FILE while
#     the large one plans; each merges FILE again before it writes, so both
#     sizes' wisdom survive whichever writes last: a third run of each scene
#     leaves FILE unchanged. (Before session 9 each wrote what it had read at
#     its start plus its own plans, and the one that wrote first lost its
#     wisdom: measured with the old binary, one of the two checks fails.) If
#     the runs happen not to overlap, the checks still hold (plain
#     accumulation).
#  6. the line contact and the sphere share one FILE: a 1-D run writes it, a
#     2-D run (the distributed 2-D transform, FFTW-MPI) reads it (the -info
#     line says "read from", not "not valid wisdom") and adds its plans, and
#     a second 1-D run then finds all its plans there (FILE unchanged). Before
#     session 11 FFTW-MPI's solvers were registered only in 2-D processes;
#     wisdom carries a signature of the registered solvers, so each kind of
#     process refused the other's file and replaced it by its own (measured
#     with the old binary: the 2-D run logs "not valid wisdom" and FILE loses
#     the 1-D plans).
#  7. -fftw_planner patient: a run plans with FFTW_PATIENT and writes FILE; a
#     later run with the default (FFTW_MEASURE) finds those plans there (FFTW
#     takes wisdom of a more patient planner for a less patient request), so
#     it leaves FILE unchanged and its F_p equals the patient run's to 1e-9;
#     a run that asks for patient plans where FILE holds only measure plans
#     plans again and adds to FILE; -fftw_planner with -fftw_measure false is
#     refused with a message naming both options.
# Usage: fftw_wisdom.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
export XDG_CACHE_HOME=$tmp/cache
scene=(-mode pull -dx 0.00390625 -gc_lattice_rule -vp 0.1 -quiet)
fail=0
check() { if eval "$1"; then echo "ok   $2"; else echo "FAIL $2"; fail=1; fi; }
# F_p of two summaries equal to 1e-9 relative (expected: bit for bit)
same_fp() {
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(f))["Fp"] for f in sys.argv[1:3])
rel = abs(a - b) / abs(a)
print(f"     Fp {sys.argv[1]} {a!r}, {sys.argv[2]} {b!r}, rel. diff {rel:.3g} (tol 1e-9)")
raise SystemExit(0 if rel <= 1e-9 else 1)
PY
}
"$exe" "${scene[@]}" -fftw_measure true -fftw_wisdom "$tmp/w" -summary a.json
check '[[ -s w ]] && head -c 15 w | grep -q "(fftw-"' "first run created the wisdom file w ($(wc -c < w 2>/dev/null || echo 0) bytes)"
cp w w.first
"$exe" "${scene[@]}" -fftw_measure true -fftw_wisdom "$tmp/w" -summary b.json
check 'cmp -s w w.first' "second run left w unchanged (no new plans)"
check 'same_fp a.json b.json' "same wisdom, same F_p"
check '[[ ! -e cache ]]' "an explicit -fftw_wisdom leaves the default location alone"
"$exe" "${scene[@]}" -summary d.json
check '[[ -s cache/snapoff/fftw-wisdom ]]' "default location \$XDG_CACHE_HOME/snapoff/fftw-wisdom written"
export XDG_CACHE_HOME=$tmp/cache2
"$exe" "${scene[@]}" -fftw_wisdom none -summary n.json
"$exe" "${scene[@]}" -fftw_measure false -summary e.json
"$exe" "${scene[@]}" -fftw_measure false -fftw_wisdom "$tmp/we" -summary e2.json
check '[[ ! -e cache2 && ! -e we ]]' "-fftw_wisdom none and -fftw_measure false write nothing"
printf '(fftw-3.3.10 fftw_wisdom\n  garbage' > bad
"$exe" "${scene[@]}" -fftw_wisdom "$tmp/bad" -summary c.json 2> c.err
check '[[ ! -s c.err ]] && head -c 15 bad | grep -q "(fftw-" && ! grep -q garbage bad' "corrupt wisdom ignored silently and replaced"
echo x > file
"$exe" "${scene[@]}" -fftw_wisdom "$tmp/file/w" -summary u.json 2> u.err
check '[[ ! -s u.err && -s u.json ]]' "unwritable wisdom file: silent, run completes"
big=(-options_file "$src/options/punch-line.opts" -mode static -static_maxsteps 1 -quiet -dx 0.00006103515625)
("$exe" "${big[@]}" -fftw_wisdom "$tmp/wc" > big.log 2>&1 || true) &
pid=$!
sleep 0.3
"$exe" "${scene[@]}" -fftw_measure true -fftw_wisdom "$tmp/wc" -summary s1.json
wait $pid
cp wc wc.both
"$exe" "${scene[@]}" -fftw_measure true -fftw_wisdom "$tmp/wc" -summary s2.json
check 'cmp -s wc wc.both' "two runs at once: the small run's wisdom survived ($(wc -c < wc.both) bytes)"
"$exe" "${big[@]}" -fftw_wisdom "$tmp/wc" > big2.log 2>&1 || true
check 'cmp -s wc wc.both' "two runs at once: the large run's wisdom survived"
sph=(-options_file "$src/options/sphere-R1.opts" -mode pull -dx 0.015625 -vp 10 -quiet)
"$exe" "${scene[@]}" -fftw_measure true -fftw_wisdom "$tmp/wm" -summary m1.json
"$exe" "${sph[@]}" -fftw_wisdom "$tmp/wm" -summary m2.json -info > m2.info 2>&1
check 'grep -q "FFTW wisdom read from" m2.info && ! grep -q "not valid wisdom" m2.info' "the 2-D run read the 1-D run's wisdom file"
cp wm wm.both
"$exe" "${scene[@]}" -fftw_measure true -fftw_wisdom "$tmp/wm" -summary m3.json
check 'cmp -s wm wm.both' "after the 2-D run the 1-D run found all its plans in the file ($(wc -c < wm.both) bytes)"
"$exe" "${scene[@]}" -fftw_planner patient -fftw_wisdom "$tmp/wp" -summary p1.json
cp wp wp.patient
"$exe" "${scene[@]}" -fftw_wisdom "$tmp/wp" -summary p2.json
check 'cmp -s wp wp.patient' "a measure run found the patient plans in the file ($(wc -c < wp.patient) bytes), added nothing"
check 'same_fp p1.json p2.json' "measure on patient wisdom, same F_p"
cp w.first wq
"$exe" "${scene[@]}" -fftw_planner patient -fftw_wisdom "$tmp/wq" -summary p3.json
check '! cmp -s wq w.first' "patient plans asked for where the file holds measure plans: planned and added"
rc=0
"$exe" "${scene[@]}" -fftw_measure false -fftw_planner patient -summary p4.json > p4.out 2>&1 || rc=$?
check '[[ $rc -ne 0 ]] && grep -q -- "-fftw_planner" p4.out && grep -q -- "-fftw_measure false" p4.out' "-fftw_planner with -fftw_measure false refused (exit $rc)"
exit $fail
