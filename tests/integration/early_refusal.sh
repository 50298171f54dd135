#!/usr/bin/env bash
# Issue 13, "never lose a result": every refusal comes before anything is
# written. For each case of the issue, with an earlier pre.csv (-output) and
# pre.json (-summary) in place: the exit status is non-zero, stderr is exactly
# one line, it names the option (or the options file), and pre.csv and
# pre.json are byte-identical afterwards, with no temporary file left beside
# them. The cases that are refused only after the force-free state (the
# integrator's own set-up: -ts_rtol, the GFMD stability bound) take about 1 s
# each; the whole script about 20 s.
# Usage: early_refusal.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
scene=(-options_file "$src/options/cylinder-R1.opts" -mode pull -fftw_measure 0)

# pre.csv / pre.json: a real earlier result (coarse grid, a second), so that
# "byte-identical" compares a file worth keeping
"$exe" -R0 1 -L 4 -dx 0.00390625 -gc_lattice_rule -mode pull -vp 1 -fftw_measure 0 -quiet -output pre.csv -summary pre.json > /dev/null
cp pre.csv pre.csv.orig
cp pre.json pre.json.orig

# expect NAME WORD ARGS...: refused, one stderr line containing WORD
expect() {
  local name=$1 word=$2
  shift 2
  local rc=0 problems=()
  timeout 120 "$exe" "$@" > out.txt 2> err.txt || rc=$?
  [[ $rc -ne 0 ]] || problems+=("exit status 0")
  [[ $rc -ne 124 ]] || problems+=("timed out")
  [[ $rc -lt 128 ]] || problems+=("killed by signal $((rc - 128))")
  local n
  n=$(wc -l < err.txt)
  [[ $n -eq 1 ]] || problems+=("$n lines on stderr, expected 1")
  grep -qF -- "$word" err.txt || problems+=("stderr does not name '$word'")
  cmp -s pre.csv pre.csv.orig || problems+=("pre.csv changed")
  cmp -s pre.json pre.json.orig || problems+=("pre.json changed")
  local left
  left=$(ls -a | grep -E '\.tmp|snapoff-probe' || true)
  [[ -z "$left" ]] || problems+=("left behind: $left")
  if [[ ${#problems[@]} -eq 0 ]]; then
    echo "ok   $name: $(cat err.txt)"
  else
    fail=1
    echo "FAIL $name ($*): ${problems[*]}"
    sed 's/^/    stderr: /' err.txt
    head -5 out.txt | sed 's/^/    stdout: /'
    cp pre.csv.orig pre.csv
    cp pre.json.orig pre.json
  fi
}
S() { expect "$1" "$2" "${scene[@]}" "${@:3}" -output pre.csv -summary pre.json; }

# --- late checks (the CSV was truncated before them)
S "R0 inf"          -R0      -R0 inf
S "R0 1e300"        -R0      -R0 1e300
S "E1 inf"          -E1      -E1 inf
S "tau inf"         -tau     -tau inf
S "tau 1e-300"      -tau     -tau 1e-300
S "dgamma inf"      -dgamma  -dgamma inf
S "vp inf"          -vp      -vp inf
S "ts rtol -1"      -ts_rtol -integrator ts -ts_rtol -1
S "gfmd stability"  -gfmd_   -integrator gfmd -vp 100
S "prony E inf"     -prony_E -rheology prony -prony_E inf -prony_tau 0.003
# a state file of this scene, cut in half or holding a NaN
"$exe" "${scene[@]}" -mode static -static_state good.bin -static_maxsteps 1 -quiet > /dev/null 2>&1 || true
[[ -s good.bin ]] || { echo "FAIL could not make a state file"; exit 1; }
head -c $(($(stat -c %s good.bin) / 2)) good.bin > half.bin
python3 - <<'EOF'
import struct
b = bytearray(open("good.bin", "rb").read())
off = len(b) - 8 * 100  # a value of u, well inside the vector
b[off:off + 8] = struct.pack(">d", float("nan"))
open("nan.bin", "wb").write(b)
EOF
S "state cut in half" -static_state -static_state half.bin
S "state with a NaN"  -static_state -static_state nan.bin
expect "static: state NaN" -static_state "${scene[@]}" -mode static -static_state nan.bin -output pre.csv -summary pre.json

# --- accepted silently before
S "misspelled -vpp"    "did you mean -vp?"       -vpp 0.2
S "misspelled -E_1"    "did you mean -E1?"       -E_1 50
S "misspelled -ida_rtoll" "did you mean -ida_rtol?" -ida_rtoll 1e-7
S "option of another integrator" -ts_rtol        -ts_rtol 1e-4
S "17 Prony arms"      -prony_E  -rheology prony -prony_E "$(seq -s, 1 17)" -prony_tau "$(seq -s, 1 17)"
S "empty Prony entry"  -prony_E  -rheology prony -prony_E 30,,69 -prony_tau 0.003,0.03
S "cell smaller than the contact" -L -L 0.5 -dx 0.0009765625
S "E0 inf (not blamed on -E1)" "option -E0" -E0 inf
S "L 1e300 grid points" -L -L 1e300
S "number out of range" -vp -vp 1e400

# --- options files
printf -- '-R0 1\n-options_file self.opts\n' > self.opts
expect "self-including options file" self.opts -options_file self.opts -mode pull -output pre.csv -summary pre.json
printf -- '-options_file b.opts\n' > a.opts
printf -- '# loop\n-options_file a.opts\n' > b.opts
expect "options files including each other" a.opts -options_file a.opts -mode pull -output pre.csv -summary pre.json
mkdir -p folder.opts
expect "options file is a folder" folder.opts -options_file folder.opts -mode pull -output pre.csv -summary pre.json
printf -- '-R0 1\nL 4\n' > nodash.opts
expect "line without a dash" "nodash.opts' line 2" -options_file nodash.opts -mode pull -output pre.csv -summary pre.json
printf -- '-R0 1\n\x00\x01\x02binary\xff\n' > junk.opts
expect "binary junk" "junk.opts' line 2" -options_file junk.opts -mode pull -output pre.csv -summary pre.json

# --- the default scenes and an explicit tolerance still run
"$exe" "${scene[@]}" -mode static -static_maxsteps 1 -quiet > /dev/null 2>&1 || true
for f in "$src"/options/*.opts; do
  rc=0
  "$exe" -options_file "$f" -mode theory -quiet > out.txt 2> err.txt || rc=$?
  if [[ $rc -ne 0 ]]; then
    fail=1
    echo "FAIL scene $f refused: $(cat err.txt)"
  else echo "ok   scene $(basename "$f") accepted"; fi
done
rc=0
"$exe" -mode theory -vpp 1 -snapoff_allow_unused -quiet > out.txt 2> err.txt || rc=$?
if [[ $rc -ne 0 ]]; then
  fail=1
  echo "FAIL -snapoff_allow_unused does not let -vpp through: $(cat err.txt)"
else echo "ok   -snapoff_allow_unused lets an unused option through"; fi
exit $fail
