#!/usr/bin/env bash
# Issue 13 item 6: the fuzz test (tests/integration/fuzz.py: 250 seeded random
# option sets and malformed options files on tiny scenes; every run ends in a
# valid summary or one error line naming the option, never a crash, never a
# touched earlier file; about 30 s on 2 cores, 50 s when another session loads them), then the cases of the issue's
# list that early_refusal.sh, atomic_output.sh, bad_input.sh and help.sh do
# not cover:
#  a. SIGKILL during a pull (atomic_output.sh has SIGTERM and SIGSEGV): the
#     earlier pre.csv and pre.json are byte-identical afterwards (the run's
#     outputs go to PATH.tmpPID; a SIGKILL cannot remove them, but never
#     touches PATH);
#  b. capabilities, not names (item 5): -integrator gfmd takes a one-arm
#     prony (E_1 = 99, tau_1 = 0.01): the same coefficients as sls_maxwell
#     with E1 = 100, tau = 1 (a = 100, b = -99, c = 1, d = -1, tau_R = 0.01,
#     include/snapoff/rheology.h), so the same F_p, W and steps to 1e-12
#     (second method: the other type); -mode theory's default method for it
#     is the closed form, with sls_maxwell's Fp_ratio to 1e-12;
#     -static_start near_max is refused for a geometry without the
#     line-contact JKR state (-geometry sphere) by the capability.
# Usage: fuzz.sh SNAPOFF_BINARY SOURCE_DIR [fuzz.py options, e.g. -s SEED -n N]
set -euo pipefail
exe=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$2" && pwd)
shift 2
fail=0
python3 "$src/tests/integration/fuzz.py" "$exe" "$@" || fail=1

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }
tiny=(-R0 1 -L 4 -dx 0.015625 -gc_lattice_rule -fftw_measure 0 -quiet)

# a. SIGKILL
"$exe" "${tiny[@]}" -mode pull -vp 1 -output pre.csv -summary pre.json
cp pre.csv pre.csv.orig
cp pre.json pre.json.orig
"$exe" -options_file "$src/options/cylinder-R1.opts" -mode pull -vp 1e-3 -fftw_measure 0 -quiet -output pre.csv -summary pre.json &
pid=$!
seen=0
for _ in $(seq 300); do
  seen=$(compgen -G 'pre.csv.tmp*' | wc -l || true)
  [[ $seen -eq 0 ]] || break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.1
done
sleep 0.3
kill -KILL "$pid" || true
rc=0
wait "$pid" 2> /dev/null || rc=$?
if [[ $rc -eq 137 && $seen -eq 1 ]] && cmp -s pre.csv pre.csv.orig && cmp -s pre.json pre.json.orig; then
  ok "SIGKILL during the pull (exit 137): earlier pre.csv and pre.json byte-identical (left: $(compgen -G 'pre.*.tmp*' | tr '\n' ' '))"
else
  bad "SIGKILL during the pull: exit $rc, temporary seen $seen, pre.csv/pre.json $(cmp -s pre.csv pre.csv.orig && cmp -s pre.json pre.json.orig && echo intact || echo CHANGED)"
fi

# b. capabilities
"$exe" "${tiny[@]}" -mode pull -vp 1 -integrator gfmd -rheology prony -prony_E 99 -prony_tau 0.01 -summary prony.json
"$exe" "${tiny[@]}" -mode pull -vp 1 -integrator gfmd -rheology sls_maxwell -E1 100 -tau 1 -summary maxwell.json
"$exe" -mode theory -rheology prony -prony_E 99 -prony_tau 0.01 -quiet -summary tp.json
"$exe" -mode theory -rheology sls_maxwell -E1 100 -tau 1 -quiet -summary tm.json
python3 - <<'PY' || fail=1
import json, sys
p, m = json.load(open("prony.json")), json.load(open("maxwell.json"))
tp, tm = json.load(open("tp.json")), json.load(open("tm.json"))
bad = 0
def check(c, msg):
    global bad
    print(("ok   " if c else "FAIL ") + msg)
    bad |= not c
check(p["status"] == "separated" and p["steps"] == m["steps"], "gfmd takes a one-arm prony: %s, %d steps (sls_maxwell %d)" % (p["status"], p["steps"], m["steps"]))
for k in ("Fp", "W", "d_max"):
    check(abs(p[k] / m[k] - 1) <= 1e-12, "gfmd one-arm prony %s %.12g = sls_maxwell %.12g" % (k, p[k], m[k]))
check(tp["method"] == "closed_form", "theory: one-arm prony defaults to the closed form (%s)" % tp["method"])
a, b = tp["Fp_ratio"], tm["Fp_ratio"]
check(len(a) == len(b) > 0 and max(abs(x / y - 1) for x, y in zip(a, b)) <= 1e-12,
      "theory: one-arm prony Fp_ratio = sls_maxwell's at %d speeds" % len(a))
sys.exit(bad)
PY
rc=0
"$exe" -mode static -geometry sphere -static_start near_max -L 4 -dx 0.0625 -quiet 2> err.txt || rc=$?
if [[ $rc -eq 1 && $(wc -l < err.txt) -eq 1 ]] && grep -q "option -static_start" err.txt; then
  ok "near_max refused for the sphere by its capability: $(cat err.txt)"
else
  bad "near_max with the sphere: exit $rc, $(cat err.txt)"
fi
exit $fail
