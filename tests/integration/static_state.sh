#!/usr/bin/env bash
# -static_state FILE: the force-free state cache (src/static/state_file.c).
# Expected values come from a second method: the same run with the state
# computed instead of loaded. With deterministic FFTW plans (-fftw_measure 0)
# a loaded state is the computed one bit for bit, so F_p, W, z0 of the pull
# and of the static pull-off must be identical; a file of another scene
# (other gc, other R0) and a file that is not a state are refused with one
# stderr line naming -static_state, before the summary is written and
# before an earlier -output file is touched.
# Cost: a few seconds (R0 = 1 on dx = 1/512).
# Usage: static_state.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
: "$2" # source dir (unused: the scene is given on the command line)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
base=(-R0 1 -L 4 -dx 0.001953125 -gc_lattice_rule -E1 100 -fftw_measure 0 -quiet)
"$exe" "${base[@]}" -mode pull -vp 0.1 -summary ref.json
"$exe" "${base[@]}" -mode pull -vp 0.1 -static_state ff.bin -summary a.json # computes and saves
test -s ff.bin || { echo "FAIL: -static_state did not write ff.bin"; exit 1; }
"$exe" "${base[@]}" -mode pull -vp 0.1 -static_state ff.bin -summary b.json # loads
"$exe" "${base[@]}" -mode pull -vp 1 -E1 10 -static_state ff.bin -summary c.json # loads: E1, vp do not enter
"$exe" "${base[@]}" -mode pull -vp 1 -E1 10 -summary cref.json
"$exe" "${base[@]}" -mode static -summary sref.json
"$exe" "${base[@]}" -mode static -static_state ff.bin -summary s.json
python3 - <<'PY'
import json, sys
L = lambda f: json.load(open(f))
fail = 0
def check(ok, what):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + what)
ref, a, b, c, cref, sref, s = map(L, ("ref.json", "a.json", "b.json", "c.json", "cref.json", "sref.json", "s.json"))
check(a["force_free_state"] == "computed" and b["force_free_state"] == "loaded" and c["force_free_state"] == "loaded"
      and s["force_free_state"] == "loaded", "computed on the first run, loaded afterwards (pull and static)")
for k in ("z0", "Fp", "W", "steps"):
    check(a[k] == ref[k] and b[k] == ref[k], f"pull {k}: no cache {ref[k]!r}, saved {a[k]!r}, loaded {b[k]!r} (identical)")
    check(c[k] == cref[k], f"pull at E1 = 10, vp = 1 from the same file {k}: {c[k]!r} vs computed {cref[k]!r} (identical)")
for k in ("z0", "Fp", "Fp_tooth"):
    check(s[k] == sref[k], f"static {k}: loaded {s[k]!r} vs computed {sref[k]!r} (identical)")
sys.exit(1 if fail else 0)
PY
# refusals: exit != 0, one stderr line naming -static_state, no summary written
refuse() {
  local what=$1
  shift
  rm -f out.json
  echo "earlier output" >out.csv
  if "$exe" "${base[@]}" "$@" -summary out.json -output out.csv >out.txt 2>err.txt; then
    echo "FAIL $what: exit status 0"
    exit 1
  fi
  if [[ $(wc -l <err.txt) -ne 1 ]] || ! grep -q -- "-static_state" err.txt || [[ -e out.json ]] || [[ "$(cat out.csv)" != "earlier output" ]]; then
    echo "FAIL $what: stderr:"
    cat err.txt
    exit 1
  fi
  echo "ok   refused ($what): $(cat err.txt)"
}
refuse "other dgamma" -mode pull -dgamma 0.011 -static_state ff.bin
refuse "other R0" -mode pull -R0 2 -L 4 -static_state ff.bin
head -c 100 /dev/urandom >junk.bin
refuse "not a state file" -mode pull -static_state junk.bin
head -c 4000 /dev/urandom >junk2.bin
refuse "not a state file (long)" -mode pull -static_state junk2.bin
refuse "missing folder" -mode pull -static_state nofolder/ff.bin
