#!/usr/bin/env bash
# -ida_relative_cap C (src/integrator/ida.c, ErrorWeights): IDA's error
# weights with the relative part capped, 1/(rtol min(|y|, C gc) + atol).
# Scene: options/cylinder-R1.opts, v_p = 1, -pull_accuracy 1e-3,
# -fftw_measure false (deterministic), ~1 s in all.
#  1. a cap that never binds (C = 1e6) gives IDA's weights bit for bit:
#     every summary value but the timings equals the run without a cap;
#  2. a cap that binds (C = 1: |u| exceeds gc in the contact) changes the
#     step sequence (measured 154 steps against 143) and the run still meets
#     the requested 1e-3 in F_p and W against the stored reference of
#     tests/integration/pull_accuracy.sh (IDA rtol 1e-11; measured errors
#     +4.9e-6 and -1.9e-4);
#  3. a negative cap is refused with a message naming the option.
# Usage: pull_relative_cap.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-options_file "$src/options/cylinder-R1.opts" -mode pull -vp 1 -pull_accuracy 1e-3 -pull_energy false -fftw_measure false -quiet)
"$exe" "${args[@]}" -summary none.json
"$exe" "${args[@]}" -ida_relative_cap 1e6 -summary big.json
"$exe" "${args[@]}" -ida_relative_cap 1 -summary one.json
fail=0
python3 - none.json big.json one.json <<'PY' || fail=1
import json, sys
a, b, c = (json.load(open(f)) for f in sys.argv[1:4])
fail = False
keys = [k for k in a if not k.endswith("_s") and k not in ("program", "cpu_us_per_step", "cpu_us_per_later_step", "observe_share")]
diff = [k for k in keys if a.get(k) != b.get(k)]
for k in diff:
    print(f"FAIL cap 1e6 {k}: {b.get(k)!r}, no cap {a.get(k)!r}")
fail |= bool(diff)
print(f"{'FAIL' if diff else 'ok  '} a cap that never binds: {len(keys)} summary values identical to IDA's weights (steps {a['steps']})")
if c["steps"] == a["steps"] and c["Fp"] == a["Fp"]:
    print(f"FAIL cap 1 did not change the step sequence ({c['steps']} steps)")
    fail = True
ref = {"Fp": 0.7059755169, "W": 0.01720359481}  # pull_accuracy.sh: IDA rtol 1e-11
for k, r in ref.items():
    e = c[k] / r - 1
    ok = c["status"] == "separated" and abs(e) <= 1e-3
    fail |= not ok
    print(f"{'ok  ' if ok else 'FAIL'} cap 1 ({c['steps']} steps, no cap {a['steps']}): {k} error {e:+.2e} within the requested 1e-3")
sys.exit(1 if fail else 0)
PY
if "$exe" "${args[@]}" -ida_relative_cap -1 -summary neg.json 2> neg.err; then
  echo "FAIL a negative cap was accepted"; fail=1
elif grep -q -- "-ida_relative_cap" neg.err; then echo "ok   a negative cap is refused: $(head -1 neg.err)"
else echo "FAIL the refusal does not name the option: $(head -1 neg.err)"; fail=1; fi
exit $fail
