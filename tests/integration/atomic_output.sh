#!/usr/bin/env bash
# Issue 13, "never lose a result": outputs are atomic. Earlier pre.csv
# (-output), pre.json (-summary) and snapshots stay byte-identical when a run
# fails on an output path, runs out of space (/dev/full), or is killed; a run that completes replaces them with complete files; no
# temporary file is ever left behind. Each refusal is one stderr line naming
# the option. About 15 s (the kill test runs a pull for ~1 s).
# Usage: atomic_output.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
# a quick scene (N = 1024, ~1 s) and the scene for the kill test
quick=(-R0 1 -L 4 -dx 0.00390625 -gc_lattice_rule -mode pull -vp 1 -fftw_measure 0 -quiet)
scene=(-options_file "$src/options/cylinder-R1.opts" -mode pull -fftw_measure 0 -quiet)

"$exe" "${quick[@]}" -output pre.csv -summary pre.json -pull_snapshots snap > /dev/null
for f in pre.csv pre.json snap_t0.csv snap_tmax.csv snap_rup.csv; do cp "$f" "$f.orig"; done

intact() { # the earlier files are byte-identical, nothing is left behind
  local p=()
  for f in pre.csv pre.json snap_t0.csv snap_tmax.csv snap_rup.csv; do cmp -s "$f" "$f.orig" || p+=("$f changed"); done
  local left
  left=$(ls -a | grep -E '\.tmp|snapoff-probe' || true)
  [[ -z "$left" ]] || p+=("left behind: $left")
  echo "${p[*]:-}"
}
restore() { for f in pre.csv pre.json snap_t0.csv snap_tmax.csv snap_rup.csv; do cp "$f.orig" "$f"; done; }

# expect NAME WORD ARGS...: refused, one stderr line containing WORD, files intact
expect() {
  local name=$1 word=$2
  shift 2
  local rc=0 problems=()
  timeout 120 "$exe" "$@" > out.txt 2> err.txt || rc=$?
  [[ $rc -ne 0 ]] || problems+=("exit status 0")
  [[ $rc -lt 124 ]] || problems+=("exit status $rc (timeout or signal)")
  local n
  n=$(wc -l < err.txt)
  [[ $n -eq 1 ]] || problems+=("$n lines on stderr, expected 1")
  grep -qF -- "$word" err.txt || problems+=("stderr does not name '$word'")
  local st
  st=$(intact)
  [[ -z "$st" ]] || problems+=("$st")
  if [[ ${#problems[@]} -eq 0 ]]; then
    echo "ok   $name: $(cat err.txt)"
  else
    fail=1
    echo "FAIL $name ($*): ${problems[*]}"
    sed 's/^/    stderr: /' err.txt
    restore
    rm -f ./*.tmp* .snapoff-probe*
  fi
}

# --- output paths refused up front (they ran the whole pull, then failed)
mkdir -p adir
expect "-output /dev/full"         -output      "${scene[@]}" -output /dev/full -summary pre.json
expect "-summary a folder"         -summary     "${scene[@]}" -summary adir -output pre.csv
expect "-summary in /proc"         -summary     "${scene[@]}" -summary /proc/x.json -output pre.csv
expect "-summary ending in /"      -summary     "${scene[@]}" -summary new.json/ -output pre.csv
expect "-output a folder"          -output      "${scene[@]}" -output adir -summary pre.json
expect "same file twice"           same.txt     "${scene[@]}" -summary same.txt -output same.txt
expect "same file, other spelling" pre.csv      "${scene[@]}" -summary pre.csv -output ./pre.csv
expect "snapshot = -output"        -pull_snapshots "${scene[@]}" -output snap_t0.csv -pull_snapshots snap
expect "-static_state = -output"   -static_state "${scene[@]}" -output pre.csv -static_state pre.csv
[[ ! -e same.txt && ! -e new.json ]] || { fail=1; echo "FAIL a refused run created same.txt or new.json"; }

# --- full disk at the end: the summary cannot be written; the series of the
# same run must not replace the earlier one either
expect "-summary /dev/full"        -summary     "${quick[@]}" -summary /dev/full -output pre.csv -pull_snapshots snap2
rm -f snap2_*.csv
# --- killed: SIGTERM into a pull that takes several seconds (-vp 1e-3), and
# a crash (SIGSEGV sent from outside stands in for a bug): exit 128 + signal,
# one line, earlier files intact, temporary file removed
for sigrc in TERM:143 SEGV:139; do
  sig=${sigrc%%:*}
  want=${sigrc##*:}
  rc=0
  "$exe" "${scene[@]}" -vp 1e-3 -output pre.csv -summary pre.json -pull_snapshots snap > out.txt 2> err.txt &
  pid=$!
  # kill once the series is being written (about 1 s in; up to 30 s on a loaded machine)
  seen=0
  for _ in $(seq 300); do
    seen=$(compgen -G 'pre.csv.tmp*' | wc -l || true)
    [[ $seen -eq 0 ]] || break
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  sleep 0.3
  kill -"$sig" "$pid" || true
  wait "$pid" 2> /dev/null || rc=$?
  st=$(intact)
  left=$(compgen -G 'pre.csv.tmp*' | wc -l || true)
  if [[ $rc -eq $want && -z "$st" && $(wc -l < err.txt) -eq 1 && $seen -eq 1 && $left -eq 0 ]]; then
    echo "ok   SIG$sig during the pull: exit $want, earlier files intact, temporary file removed: $(cat err.txt)"
  else
    fail=1
    echo "FAIL SIG$sig during the pull: exit $rc (want $want), temporary seen $seen (want 1), left $left (want 0), $st"
    sed 's/^/    stderr: /' err.txt
    restore
  fi
done

# --- a run that completes replaces the files, completely
"$exe" "${quick[@]}" -vp 0.5 -output pre.csv -summary pre.json -pull_snapshots snap > /dev/null
if cmp -s pre.csv pre.csv.orig || ! grep -q '"status": "separated"' pre.json || [[ -n "$(ls -a | grep -E '\.tmp' || true)" ]]; then
  fail=1
  echo "FAIL a completed run did not replace pre.csv/pre.json cleanly"
else
  echo "ok   a completed run replaces pre.csv, pre.json and the snapshots"
fi
# /dev/null stays a valid output (written directly, never renamed onto)
"$exe" "${quick[@]}" -output /dev/null -summary /dev/null > /dev/null && [[ -c /dev/null ]] \
  && echo "ok   -output /dev/null -summary /dev/null" || { fail=1; echo "FAIL -output /dev/null"; }
exit $fail
