#!/usr/bin/env bash
# -static_progress SECONDS: progress lines on stderr while the static solver
# works (src/static/solver.c, Progress). On the R0 = 1 scene (-mode static,
# ~0.8 s, -fftw_measure false so that the three runs take the same steps):
#  1. -static_progress 0.05: at least three lines, each "static: PHASE  z = ...
#     equilibria N  trust-region iterations N  CG N  FFT pairs N  T s", the
#     phases among the solver's (continuation, golden section of the maximum,
#     fine scan of the maximum, force-free state, near_max start, fold of the
#     flat punch), the continuation and the
#     fine scan among them (each takes > 0.1 s here); the counts never fall
#     from line to line and end at or below the summary's (tao_iters,
#     tao_krylov_iters, fft_pairs);
#  2. -quiet, and -static_progress 0: no such line;
#  3. the three summaries equal in every key but the timings and the
#     program string (the lines read counters only: the solves are the same);
#  4. -static_progress -1: refused, exit != 0, one line naming the option.
# Usage: static_progress.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$(realpath "$1")
src=$(realpath "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
base=(-options_file "$src/options/cylinder-R1.opts" -mode static -fftw_measure false)
"$exe" "${base[@]}" -static_progress 0.05 -summary on.json > /dev/null 2> on.err
"$exe" "${base[@]}" -static_progress 0.05 -quiet -summary quiet.json > /dev/null 2> quiet.err
"$exe" "${base[@]}" -static_progress 0 -summary off.json > /dev/null 2> off.err
rc=0
"$exe" "${base[@]}" -static_progress -1 > bad.out 2> bad.err || rc=$?
python3 - <<'PY'
import json, re, sys
fail = []
pat = re.compile(r"^static: (.+?)  z = (\S+)  equilibria (\d+)  trust-region iterations (\d+)  CG (\d+)  FFT pairs (\d+)  (\S+) s$")
phases = {"continuation", "golden section of the maximum", "fine scan of the maximum", "force-free state", "near_max start", "fold of the flat punch"}
lines = [l.rstrip("\n") for l in open("on.err") if l.startswith("static:")]
rows = []
for l in lines:
    m = pat.match(l)
    if not m:
        fail.append(f"malformed progress line: {l!r}")
        continue
    if m.group(1) not in phases:
        fail.append(f"unknown phase {m.group(1)!r}")
    rows.append((m.group(1), float(m.group(2)), *(int(m.group(i)) for i in range(3, 7)), float(m.group(7))))
if len(rows) < 3:
    fail.append(f"{len(rows)} progress lines with -static_progress 0.05, expected >= 3")
seen = {r[0] for r in rows}
for ph in ("continuation", "fine scan of the maximum"):
    if ph not in seen:
        fail.append(f"no line in the phase '{ph}' (phases seen: {sorted(seen)})")
for a, b in zip(rows, rows[1:]):
    if any(y < x for x, y in zip(a[2:7], b[2:7])):
        fail.append(f"a count fell between two lines: {a} -> {b}")
on, quiet, off = (json.load(open(f)) for f in ("on.json", "quiet.json", "off.json"))
if rows:
    last = rows[-1]
    for val, key in ((last[3], "tao_iters"), (last[4], "tao_krylov_iters"), (last[5], "fft_pairs")):
        if val > on[key]:
            fail.append(f"last line's {key} {val} above the summary's {on[key]}")
for f in ("quiet.err", "off.err"):
    n = sum(1 for l in open(f) if l.startswith("static:"))
    if n:
        fail.append(f"{n} progress lines in {f}, expected none")
timing = {"wall_s", "cpu_s", "program"}
for name, s in (("-quiet", quiet), ("-static_progress 0", off)):
    diff = [k for k in set(on) | set(s) if k not in timing and on.get(k) != s.get(k)]
    if diff:
        fail.append(f"summary with {name} differs from the one with progress lines in {sorted(diff)}")
for f in fail:
    print("FAIL", f)
print(f"{'FAIL' if fail else 'ok  '} {len(rows)} progress lines, phases {sorted(seen)}; summaries equal but for the timings")
sys.exit(1 if fail else 0)
PY
if [[ $rc -eq 0 ]] || [[ $(wc -l < bad.err) -ne 1 ]] || ! grep -q -- "-static_progress" bad.err; then
  echo "FAIL -static_progress -1: exit $rc, stderr:"
  cat bad.err
  exit 1
fi
echo "ok   -static_progress -1 refused: $(cat bad.err)"
