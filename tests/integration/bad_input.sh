#!/usr/bin/env bash
# Bad input is refused up front: for each bad option the program exits
# non-zero, prints exactly one line on stderr naming the option and the value,
# and neither creates nor modifies the -summary / -output files.
# Usage: bad_input.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0

# check NAME EXPECT_OPTION EXPECT_VALUE ARGS...
check() {
  local name=$1 opt=$2 val=$3
  shift 3
  local sentinel='{"sentinel": "left alone by bad runs"}'
  printf '%s\n' "$sentinel" > summary.json
  rm -f series.csv summary.json.tmp*
  local before
  before=$(cksum < summary.json)
  local rc=0
  timeout 60 "$exe" "$@" > out.txt 2> err.txt || rc=$?
  local problems=()
  [[ $rc -ne 0 ]] || problems+=("exit status 0")
  [[ $rc -ne 124 ]] || problems+=("timed out")
  local nlines
  nlines=$(wc -l < err.txt)
  [[ $nlines -eq 1 ]] || problems+=("$nlines lines on stderr, expected 1")
  grep -qF -- "$opt" err.txt || problems+=("stderr does not name the option '$opt'")
  grep -qF -- "$val" err.txt || problems+=("stderr does not name the value '$val'")
  [[ "$(cksum < summary.json)" == "$before" ]] || problems+=("summary.json was modified")
  # temporary files are FILE.tmpPID (include/snapoff/output.h)
  ! compgen -G 'summary.json.tmp*' > /dev/null || problems+=("summary.json.tmp* was created")
  ! compgen -G 'series.csv.tmp*' > /dev/null || problems+=("series.csv.tmp* was created")
  [[ ! -e series.csv ]] || problems+=("series.csv (-output) was created")
  if [[ ${#problems[@]} -eq 0 ]]; then
    echo "ok   $name: $(cat err.txt)"
  else
    fail=1
    echo "FAIL $name ($*): ${problems[*]}"
    echo "  stderr:"; sed 's/^/    /' err.txt
    echo "  stdout:"; head -20 out.txt | sed 's/^/    /'
  fi
}

files=(-summary summary.json -output series.csv)
check "negative radius"      -R0 "-1"        -R0 -1 "${files[@]}"
check "zero radius"          -R0 "value 0"   -R0 0 "${files[@]}"
check "L not N dx"           -L "4.0001"     -L 4.0001 "${files[@]}"
check "E1 < E0"              -E1 "0.5"       -E1 0.5 "${files[@]}"
check "unknown geometry"     -geometry nosuch -geometry nosuch "${files[@]}"
check "unknown czm"          -czm nosuch      -czm nosuch "${files[@]}"
check "unknown rheology"     -rheology nosuch -rheology nosuch "${files[@]}"
check "unknown mode"         -mode nosuch     -mode nosuch "${files[@]}"
check "missing options file" -options_file /nonexistent.opts -options_file /nonexistent.opts "${files[@]}"
check "static newton stall" -static_newton_stall "-1" -mode static -static_newton_stall -1 "${files[@]}"
check "static rtol below rounding" -static_rtol "1e-300" -mode pull -static_rtol 1e-300 "${files[@]}"
# -pull_accuracy: out of the calibrated range, an integrator without a rule, a tolerance it chooses given too; the estimate needs it
check "accuracy range"       -pull_accuracy "1e-05" -mode pull -pull_accuracy 1e-5 "${files[@]}"
check "accuracy with ts"     -pull_accuracy "ts"    -mode pull -integrator ts -pull_accuracy 1e-3 "${files[@]}"
check "accuracy and rtol"    -ida_rtol "-pull_accuracy" -mode pull -pull_accuracy 1e-3 -ida_rtol 1e-6 "${files[@]}"
check "unknown newton test"  -ida_newton_test "nosuch" -mode pull -ida_newton_test nosuch "${files[@]}"
check "estimate alone"       -pull_error_estimate "-pull_accuracy" -mode pull -pull_error_estimate "${files[@]}"
check "summary folder"       -summary /nonexistent_dir/x.json -summary /nonexistent_dir/x.json -output series.csv
# the same refusals when the bad value comes from an options file
printf -- '-R0 -1\n' > bad.opts
check "bad value in options file" -R0 "-1" -options_file bad.opts "${files[@]}"
# a scene file of the repository, with a bad value on the command line after it
check "scene file + bad E1"  -E1 "0.5"       -options_file "$src/options/cylinder-R1.opts" -E1 0.5 "${files[@]}"
exit $fail
