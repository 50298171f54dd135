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
#  3. a negative cap is refused with a message naming the option;
#  4. -pull_accuracy caps the weights at 20 gc unless -ida_relative_cap is
#     given: on a scene whose |u| exceeds 20 gc (R0 = 8 at dx = 1/256,
#     v_p = 1) the default equals -ida_relative_cap 20 in every summary value
#     and differs from -ida_relative_cap 0 (measured 552 against 549 steps);
#     on the R0 = 1 scene above (|u| < 20 gc) the default equals
#     -ida_relative_cap 0 bit for bit (the rule's calibration scene is
#     unchanged).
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
"$exe" "${args[@]}" -ida_relative_cap 0 -summary zero.json
args8=(-options_file "$src/options/cylinder-R8.opts" -dx 0.00390625 -mode pull -vp 1 -pull_accuracy 1e-3 -pull_energy false -fftw_measure false -quiet)
"$exe" "${args8[@]}" -summary r8_def.json
"$exe" "${args8[@]}" -ida_relative_cap 20 -summary r8_20.json
"$exe" "${args8[@]}" -ida_relative_cap 0 -summary r8_0.json
python3 - none.json zero.json r8_def.json r8_20.json r8_0.json <<'PY' || fail=1
import json, sys
a, z, d, c20, c0 = (json.load(open(f)) for f in sys.argv[1:6])
fail = False
def same(x, y):
    keys = [k for k in x if not k.endswith("_s") and k not in ("program", "cpu_us_per_step", "cpu_us_per_later_step", "observe_share")]
    return [k for k in keys if x.get(k) != y.get(k)]
diff = same(a, z)
fail |= bool(diff)
print(f"{'FAIL' if diff else 'ok  '} R0 = 1: the -pull_accuracy default equals -ida_relative_cap 0 (|u| < 20 gc){': differ ' + ', '.join(diff) if diff else ''}")
diff = same(d, c20)
fail |= bool(diff)
print(f"{'FAIL' if diff else 'ok  '} R0 = 8, dx = 1/256: the default equals -ida_relative_cap 20{': differ ' + ', '.join(diff) if diff else ''}")
binds = d["steps"] != c0["steps"] or d["W"] != c0["W"]
fail |= not binds
print(f"{'ok  ' if binds else 'FAIL'} R0 = 8, dx = 1/256: the default cap binds ({d['steps']} steps, W {d['W']:.10g}; without it {c0['steps']}, {c0['W']:.10g})")
sys.exit(1 if fail else 0)
PY
if "$exe" "${args[@]}" -ida_relative_cap -1 -summary neg.json 2> neg.err; then
  echo "FAIL a negative cap was accepted"; fail=1
elif grep -q -- "-ida_relative_cap" neg.err; then echo "ok   a negative cap is refused: $(head -1 neg.err)"
else echo "FAIL the refusal does not name the option: $(head -1 neg.err)"; fail=1; fi
exit $fail
