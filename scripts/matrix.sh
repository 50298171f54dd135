#!/usr/bin/env bash
# Robustness matrix of -mode pull (docs/robustness.md): the R0 = 1 cylinder
# (options/cylinder-R1.opts) for E1/E0 in {10, 100, 1000} x v_p in {1e-3,
# 1e-2, 0.1, 1, 10} x integrators {ida, ts}, two runs at a time, by the grid
# runner scripts/gridrun.py (docs/robustness.md, "Grids of runs").
#
# Resumable: a point whose summary JSON is valid with "status": "separated"
# is not run again; a failed, missing or killed one is. Results in OUTDIR:
#   <integrator>_E<E1>_vp<vp>.json / .log / .meta.json   summary, stderr and
#                the runner's record (exit status, CPU, wall, timeout) of each run
#   matrix.csv   E1, vp, integrator, status, Fp, d_max, W, steps, wall_s,
#                energy_balance_rel (one row per point)
#   matrix.md    the same as a Markdown table
# and, unless --no-docs, the table replaces the block between the markers
# <!-- matrix:begin --> and <!-- matrix:end --> of docs/robustness.md.
#
# Exit status: 0 if every run separated; 1 if any run failed (status failed,
# error exit, timeout); an integrator that the binary does not register is
# reported as "unavailable" and does not fail the matrix unless --strict.
#
# Usage: scripts/matrix.sh [-b SNAPOFF] [-o OUTDIR] [-j JOBS] [-i "ida ts"]
#                          [-e "10 100 1000"] [-v "0.001 0.01 0.1 1 10"]
#                          [-t TIMEOUT_S] [--fresh] [--no-docs] [--strict] [-- extra snapoff options]
# --fresh removes the results of OUTDIR first (run every point again).
# Defaults: SNAPOFF = build/snapoff, OUTDIR = build/matrix, JOBS = 2,
# TIMEOUT_S = 1800 per run.
set -euo pipefail
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe=$src/build/snapoff
out=$src/build/matrix
jobs=2
integrators="ida ts"
e1s="10 100 1000"
vps="0.001 0.01 0.1 1 10"
tmo=1800
docs=1
strict=0
fresh=0
extra=()
while [[ $# -gt 0 ]]; do
  case $1 in
    -b) exe=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    -i) integrators=$2; shift 2 ;;
    -e) e1s=$2; shift 2 ;;
    -v) vps=$2; shift 2 ;;
    -t) tmo=$2; shift 2 ;;
    --no-docs) docs=0; shift ;;
    --fresh) fresh=1; shift ;;
    --strict) strict=1; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,24p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "matrix.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -x $exe ]] || { echo "matrix.sh: snapoff binary '$exe' not found or not executable (-b)" >&2; exit 2; }
mkdir -p "$out"
if [[ $fresh -eq 1 ]]; then
  rm -f "$out"/*_E*_vp*.json "$out"/*_E*_vp*.log "$out"/*_E*_vp*.out
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# the points, slowest (small vp) first so that the two slots stay busy
: > "$out/points"
for vp in $vps; do for e1 in $e1s; do for integ in $integrators; do
  printf '%s\tok\t-\t%s\n' "${integ}_E${e1}_vp${vp}" "$(printf '%q ' "$exe" -options_file "$src/options/cylinder-R1.opts" -mode pull \
    -integrator "$integ" -E1 "$e1" -vp "$vp" -quiet -summary '{summary}' "${extra[@]}")" >> "$out/points"
done; done; done
python3 "$src/scripts/gridrun.py" run -o "$out" -j "$jobs" --timeout "$tmo" "$out/points"

python3 - "$out" "$src/docs/robustness.md" "$docs" "$strict" "$integrators" "$e1s" "$vps" "$src/scripts" <<'PY'
import csv, json, os, sys
sys.path.insert(0, sys.argv[8])
import gridrun
out, doc, docs, strict = sys.argv[1], sys.argv[2], sys.argv[3] == "1", sys.argv[4] == "1"
integs, e1s, vps = sys.argv[5].split(), sys.argv[6].split(), sys.argv[7].split()
rows, nfail, nunavail = [], 0, 0
for integ in integs:
    for e1 in e1s:
        for vp in vps:
            base = os.path.join(out, f"{integ}_E{e1}_vp{vp}")
            s, meta, log = gridrun.load_summary(out, os.path.basename(base)) or {}, gridrun.load_meta(out, os.path.basename(base)) or {}, ""
            if os.path.exists(base + ".log"):
                log = open(base + ".log").read().strip()
            if s.get("status") == "separated":
                status = "ok"
            elif not s and "-integrator" in log and ("not" in log or "unknown" in log.lower()):
                status, nunavail = "unavailable", nunavail + 1
            else:
                rc = meta.get("rc")
                status = "timeout" if meta.get("timeout") else ("failed" if s else f"error (rc {rc})")
                nfail += 1
            def g(k, fmt):
                return format(s[k], fmt) if k in s else ""
            rows.append({"E1": e1, "vp": vp, "integrator": integ, "status": status,
                         "Fp": g("Fp", ".8g"), "d_max": g("d_max", ".6g"), "W": g("W", ".8g"),
                         "steps": g("steps", "d"), "wall_s": g("wall_s", ".3g") or format(meta.get("wall_s", 0), ".3g"),
                         "energy_balance_rel": g("energy_balance_rel", ".2g"),
                         "note": (s.get("failure") or (log.splitlines()[-1] if log and status != "ok" else ""))[:160]})
cols = ["E1", "vp", "integrator", "status", "Fp", "d_max", "W", "steps", "wall_s", "energy_balance_rel"]
with open(os.path.join(out, "matrix.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(cols)
    for r in rows:
        w.writerow([r[c] for c in cols])
md = ["| E1/E0 | v_p | integrator | status | F_p | d_max | W | steps | wall [s] | energy balance |",
      "|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    md.append("| " + " | ".join(r[c] for c in cols) + " |")
notes = [f"- {r['integrator']} E1={r['E1']} vp={r['vp']}: {r['note']}" for r in rows if r["status"] != "ok" and r["note"]]
md_text = "\n".join(md) + ("\n\nNot ok:\n\n" + "\n".join(notes) if notes else "") + "\n"
open(os.path.join(out, "matrix.md"), "w").write(md_text)
print(md_text)
if docs and os.path.exists(doc):
    text = open(doc).read()
    b, e = "<!-- matrix:begin -->", "<!-- matrix:end -->"
    if b in text and e in text:
        pre, rest = text.split(b, 1)
        post = rest.split(e, 1)[1]
        text = pre + b + "\n" + md_text + e + post
    else:
        text += "\n" + b + "\n" + md_text + e + "\n"
    open(doc, "w").write(text)
    print(f"matrix: table written into {doc}")
ok = sum(r["status"] == "ok" for r in rows)
print(f"matrix: {ok} ok, {nfail} failed, {nunavail} unavailable (integrator not registered) of {len(rows)}")
sys.exit(1 if nfail or (strict and nunavail) else 0)
PY
