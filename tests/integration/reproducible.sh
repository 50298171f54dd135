#!/usr/bin/env bash
# Reproducible by default (issue 13 item 4, docs/robustness.md section 10):
# the same command twice gives a bit-identical summary apart from the
# timing keys (wall_s, cpu_s, wall_static_s, forcefree_wall_s,
# forcefree_cpu_s; with -pull_step_timing also steps_cpu_s, observe_cpu_s,
# cpu_us_per_step, cpu_us_per_later_step, observe_share) and a
# byte-identical CSV. Every run goes in its own folder
# with the same relative output names, so the command lines (the CSV's
# "# command" line) are the same too. In a private XDG_CACHE_HOME, as a new
# user's first runs:
#  1. pull, default planner (FFTW_MEASURE): run A plans and writes the wisdom
#     file, run B plans from it; equal;
#  2. the same with a checkpoint after every accepted step
#     (-pull_checkpoint_interval 0), and with progress lines every 1 ms:
#     wall-clock-driven output changes nothing computed; summary and CSV rows
#     equal to A's (the command line differs);
#  3. pull with -fftw_measure false (FFTW_ESTIMATE, no wisdom) twice; equal;
#  4. static mode twice (default planner, wisdom from 1.); equal.
# Coarse grid (dx = 1/256, -gc_lattice_rule), as tests/integration/fftw_wisdom.sh.
# Usage: reproducible.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
export XDG_CACHE_HOME=$tmp/cache
pull=(-mode pull -dx 0.00390625 -gc_lattice_rule -vp 0.1)
static=(-mode static -dx 0.00390625 -gc_lattice_rule)
fail=0
run() { # run DIR ARGS...: snapoff in DIR with -summary s.json -output o.csv
  local d=$1
  shift
  mkdir -p "$d"
  (cd "$d" && "$exe" "$@" -summary s.json -output o.csv > out.txt 2> err.txt)
}
summaries() { # summaries DIR1 DIR2 WHAT: every key but the timing keys, bit for bit
  if python3 - "$1/s.json" "$2/s.json" <<'PY'; then echo "ok   $3: summaries equal"; else echo "FAIL $3: summaries differ"; fail=1; fi
import json, sys
# the timing keys, documented in docs/robustness.md section 10: nothing else may differ
timing = {"wall_s", "cpu_s", "wall_static_s", "forcefree_wall_s", "forcefree_cpu_s", "forcefree_solve_wall_s", "forcefree_solve_cpu_s",
          "steps_cpu_s", "observe_cpu_s", "cpu_us_per_step", "cpu_us_per_later_step", "observe_share"}  # the last five: -pull_step_timing
a, b = (json.load(open(f)) for f in sys.argv[1:3])
bad = [k for k in sorted(set(a) | set(b)) if k not in timing and (k not in a or k not in b or repr(a[k]) != repr(b[k]))]
for k in bad:
    print(f"     {k}: {a.get(k)!r} != {b.get(k)!r}")
print(f"     {len(set(a) - timing)} keys compared, {len(bad)} differ; F_p {a.get('Fp')!r}, steps {a.get('steps', '-')}")
sys.exit(1 if bad or len(a) < 10 else 0)
PY
}
rows() { # rows DIR1 DIR2 WHAT: the CSV rows (all but the two comment lines: version, command)
  if cmp -s <(tail -n +3 "$1/o.csv") <(tail -n +3 "$2/o.csv"); then echo "ok   $3: CSV rows byte-identical ($(wc -l < "$1/o.csv") lines)"; else
    echo "FAIL $3: CSV rows differ"
    fail=1
  fi
}
files() { # files DIR1 DIR2 WHAT: the same command line, so the whole CSV
  if cmp -s "$1/o.csv" "$2/o.csv"; then echo "ok   $3: CSV files byte-identical"; else
    echo "FAIL $3: CSV files differ"
    fail=1
  fi
}
run A "${pull[@]}" -quiet
if [[ -s cache/snapoff/fftw-wisdom ]]; then echo "ok   run A wrote the wisdom file"; else
  echo "FAIL run A wrote no wisdom file"
  fail=1
fi
run B "${pull[@]}" -quiet
summaries A B "pull twice (default planner: A plans, B reads A's wisdom)"
files A B "pull twice"
run C "${pull[@]}" -quiet -pull_checkpoint ck.bin -pull_checkpoint_interval 0
if [[ -s C/ck.bin ]]; then echo "ok   run C wrote checkpoints"; else
  echo "FAIL run C wrote no checkpoint"
  fail=1
fi
summaries A C "pull with a checkpoint after every step"
rows A C "pull with a checkpoint after every step"
run T "${pull[@]}" -quiet -pull_step_timing
summaries A T "pull with -pull_step_timing (its keys are timings)"
run P "${pull[@]}" -pull_progress 0.001
summaries A P "pull with progress lines every 1 ms"
rows A P "pull with progress lines every 1 ms"
run D "${pull[@]}" -quiet -fftw_measure false
run E "${pull[@]}" -quiet -fftw_measure false
summaries D E "pull twice with -fftw_measure false"
files D E "pull twice with -fftw_measure false"
run S1 "${static[@]}" -quiet
run S2 "${static[@]}" -quiet
summaries S1 S2 "static twice (default planner)"
files S1 S2 "static twice"
exit $fail
