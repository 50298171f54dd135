#!/usr/bin/env bash
# -pull_accuracy EPS and -pull_error_estimate (issue 12 items 5 and 6): an
# accuracy ladder. Every rung VP:EPS is a pull of the R0 = 1 cylinder
# (options/cylinder-R1.opts, E1/E0 = 100) at -pull_accuracy EPS with the error
# estimate; it must
#   - separate and report accuracy_requested = EPS;
#   - meet EPS: |F_p/F_p* - 1| <= EPS and |W/W* - 1| <= EPS against the
#     stored reference (F_p*, W*) below;
#   - estimate its error within a factor 3: Fp_err_est and W_err_est against
#     the true relative errors, both floored at EPS/100 (an error 100x below
#     what was asked is not resolved by the estimate, and need not be):
#     max(|est|, EPS/100) / max(|err|, EPS/100) in [1/3, 3].
# References (docs/convergence.md section 2): IDA at -ida_rtol 1e-11 (RMS
# error norm, the default), checked against IDA at 1e-10 (F_p, W differ by
# <= 2.5e-9, 8.0e-9 at v_p = 1e-3; 5.4e-9, 4.3e-8 at v_p = 1), against the
# first-order Richardson extrapolation of the explicit GFMD scheme (paper
# variant: -1.1e-10, +3.2e-8 at v_p = 1e-3; -2.2e-7, +1.2e-5 at v_p = 1), and
# against IDA at rtol 1e-8 in the max error norm (-1.3e-7, -2.7e-7;
# -1.4e-7, -1.0e-6): a second method to 1.2e-5 at most, 1e-4 below the
# smallest EPS tested.
# Measured (docs/convergence.md section 7.4, the rule since session 18 with
# its Newton test and step growth; 15 runs at v_p = 1e-3 ... 10): errors
# <= 0.73 EPS; floored estimate ratios within a factor 3 except v_p = 0.1,
# EPS = 1e-4, W (0.18), not a rung here; at the rungs below 0.57 ... 1.07.
# Usage: pull_accuracy.sh SNAPOFF_BINARY SOURCE_DIR VP:EPS...
set -euo pipefail
exe=$1
src=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
for rung in "$@"; do
  vp=${rung%%:*}
  eps=${rung##*:}
  # the force-free state is the same for every v_p: computed by the first run, read by the others
  "$exe" -options_file "$src/options/cylinder-R1.opts" -mode pull -E1 100 -vp "$vp" -quiet -pull_energy false -fftw_measure false -static_state ff.state \
    -pull_accuracy "$eps" -pull_error_estimate -summary "s_${vp}_${eps}.json"
  python3 - "s_${vp}_${eps}.json" "$vp" "$eps" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
vp, eps = float(sys.argv[2]), float(sys.argv[3])
ref = {1e-3: (0.09817581578, 0.01462005888), 1.0: (0.7059755169, 0.01720359481)}
bad = 0
if s["status"] != "separated" or s.get("error_estimate_status") != "done":
    print(f"FAIL v_p = {vp:g}, EPS = {eps:g}: status {s['status']}, error estimate {s.get('error_estimate_status')}")
    sys.exit(1)
if float(s["accuracy_requested"]) != eps:
    print(f"FAIL accuracy_requested = {s['accuracy_requested']}, not {eps:g}"); bad = 1
floor = eps / 100
for k, r in zip(("Fp", "W"), ref[vp]):
    err = (float(s[k]) - r) / r
    est = float(s[k + "_err_est"])
    met = abs(err) <= eps
    q = max(abs(est), floor) / max(abs(err), floor)
    good = 1 / 3 <= q <= 3
    bad |= (not met) or (not good)
    print(f"{'ok  ' if met and good else 'FAIL'} v_p = {vp:g}, EPS = {eps:g}, {k}: {float(s[k]):.10g}, error {err:+.3e} "
          f"({abs(err) / eps:.2f} EPS; must be <= 1), estimate {est:+.3e} (floored ratio {q:.2f}; must be in [1/3, 3]); "
          f"rtol {float(s['rtol']):.3g}, {s['steps']} + {s['error_estimate_steps']} steps")
sys.exit(bad)
PY
done
exit $fail
