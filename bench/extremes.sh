#!/usr/bin/env bash
# Stability at the extremes (issue 4, item 5; results in docs/robustness.md,
# section "Stability at the extremes"). The R0 = 1 cylinder
# (options/cylinder-R1.opts: N = 4096, sls_maxwell, gc fixed) pulled with
#
#  implicit (ida, ts): E1/E0 in {100, 1e4} x v_p in {1e-4, 0.1, 100} x
#      rtol in {1e-2, 1e-6 (default), 1e-10} (atol = rtol * gc, the default);
#      18 runs per integrator. Expected: every run separates.
#  explicit (gfmd, variants paper and exponential): per variant
#      - E1/E0 = 100, v_p = 100, default dt, no filter: refused at set-up
#        (gain gamma = 1.12 > 1 on this grid; the message names -gfmd_lpf);
#      - the same with -gfmd_lpf 1: separates;
#      - E1/E0 = 1e4, v_p = 100, default dt: separates;
#      - E1/E0 = 1e4, v_p = 0.1, dt = 1e-4 (100x the default 1e-2 tau_R, inside
#        the stable range since gamma = 0.011): separates;
#      - E1/E0 = 100, v_p = 1e-4, dt = 5e-3 (50x the default), lpf 1, and
#        E1/E0 = 1e4, v_p = 1e-4, dt = 5e-3, no filter: separate (5e5 steps);
#      - the default dt where a run to separation would take hours, bounded by
#        -pull_max_steps 100000 (E1/E0 = 1e4 at v_p = 0.1: dt = 1e-6, 3e6
#        steps; E1/E0 = 100 at v_p = 1e-4: dt = 1e-4, 2e7 steps): expected to
#        stop at the bound without instability ("bounded");
#      - instability on purpose: E1/E0 = 100, v_p = 0.1, no filter,
#        -gfmd_check 0 (the run-time monitor must stop it), and the paper
#        variant at dt = 0.05 for E1/E0 = 1e4 (beyond its stable range: refused).
#      GFMD runs use -pull_energy false (the energies cost 5 FFT pairs per step
#      against the scheme's 1).
# Outcome per run: separated | stability (exit != 0 with the set-up refusal
# "...linearly stable..." or the run-time "explicit scheme unstable") | bounded
# (stopped by -pull_max_steps) | timeout | failed (anything else).
#
# Results in OUTDIR: <case>.json (summary), .log (stderr), .meta.json (the
# runner's record: exit status, CPU user+sys seconds, wall seconds, timeout);
# extremes.csv and extremes.md (table). Run by the grid runner
# scripts/gridrun.py (docs/robustness.md, "Grids of runs"), points accepted
# on exit: a case that ended by itself (separated, refused, bounded, timed
# out) is not run again; one killed with the runner is (--fresh: all again).
# Cost of the full set: about 25 min of CPU time (docs/robustness.md); -s ci
# (the subset of tests/integration/extremes.sh): about 10 min.
#
# Exit status: 0 if every outcome is the expected one, 1 otherwise.
# Usage: bench/extremes.sh [-b SNAPOFF] [-o OUTDIR] [-j JOBS] [-s all|ci]
#                          [-t TIMEOUT_S] [--fresh] [--list]
# Defaults: build/snapoff, build/extremes, 2 jobs, all, 1800 s per run.
set -euo pipefail
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe=$src/build/snapoff
out=$src/build/extremes
jobs=2
subset=all
tmo=1800
fresh=0
list=0
while [[ $# -gt 0 ]]; do
  case $1 in
    -b) exe=$2; shift 2 ;;
    -o) out=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    -s) subset=$2; shift 2 ;;
    -t) tmo=$2; shift 2 ;;
    --fresh) fresh=1; shift ;;
    --list) list=1; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "extremes.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $subset == all || $subset == ci ]] || { echo "extremes.sh: -s must be all or ci" >&2; exit 2; }

# Case table: name | subsets | expected | snapoff options (besides the scene)
cases() {
  local integ e1 vp r s
  for integ in ida ts; do
    for e1 in 100 1e4; do
      for vp in 1e-4 0.1 100; do
        for r in 1e-2 1e-6 1e-10; do
          s="all ci"
          # the two long corners (v_p = 1e-4 at rtol 1e-10) only in the full set
          [[ $vp == 1e-4 && $r == 1e-10 ]] && s="all"
          echo "${integ}_E${e1}_vp${vp}_rtol${r}|$s|separated|-integrator $integ -E1 $e1 -vp $vp -${integ}_rtol $r"
        done
      done
    done
  done
  local v g
  for v in paper exponential; do
    g="-integrator gfmd -gfmd_variant $v -pull_energy false"
    echo "gfmd_${v}_E100_vp100_lpf0|all ci|stability|$g -E1 100 -vp 100"
    echo "gfmd_${v}_E100_vp100_lpf1|all ci|separated|$g -E1 100 -vp 100 -gfmd_lpf 1"
    echo "gfmd_${v}_E1e4_vp100|all ci|separated|$g -E1 1e4 -vp 100"
    echo "gfmd_${v}_E1e4_vp0.1_dt1e-4|all ci|separated|$g -E1 1e4 -vp 0.1 -gfmd_dt 1e-4"
    echo "gfmd_${v}_E100_vp1e-4_dt5e-3_lpf1|all|separated|$g -E1 100 -vp 1e-4 -gfmd_dt 5e-3 -gfmd_lpf 1"
    echo "gfmd_${v}_E1e4_vp1e-4_dt5e-3|all|separated|$g -E1 1e4 -vp 1e-4 -gfmd_dt 5e-3"
    echo "gfmd_${v}_E1e4_vp0.1_bounded|all|bounded|$g -E1 1e4 -vp 0.1 -pull_max_steps 100000"
    echo "gfmd_${v}_E100_vp1e-4_lpf1_bounded|all|bounded|$g -E1 100 -vp 1e-4 -gfmd_lpf 1 -pull_max_steps 100000"
    echo "gfmd_${v}_E100_vp0.1_nocheck|all ci|stability|$g -E1 100 -vp 0.1 -gfmd_check 0"
  done
  echo "gfmd_paper_E1e4_vp0.1_dt0.05|all ci|stability|-integrator gfmd -gfmd_variant paper -pull_energy false -E1 1e4 -vp 0.1 -gfmd_dt 0.05"
}
if [[ $list -eq 1 ]]; then
  cases | awk -F'|' -v s="$subset" '$2 ~ s'
  exit 0
fi
[[ -x $exe ]] || { echo "extremes.sh: snapoff binary '$exe' not found or not executable (-b)" >&2; exit 2; }
mkdir -p "$out"
[[ $fresh -eq 1 ]] && rm -f "$out"/*.json "$out"/*.log "$out"/*.out
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# the points (snapoff options of a case are plain words, no quoting needed)
cases | awk -F'|' -v s="$subset" '$2 ~ s { print $1 " " $4 }' | while read -r name args; do
  # shellcheck disable=SC2086
  printf '%s\texit\t-\t%s\n' "$name" "$(printf '%q ' "$exe" -options_file "$src/options/cylinder-R1.opts" -mode pull -quiet \
    -summary '{summary}' $args)"
done > "$out/points"
python3 "$src/scripts/gridrun.py" run -o "$out" -j "$jobs" --timeout "$tmo" "$out/points"

cases | awk -F'|' -v s="$subset" '$2 ~ s { print $1 "|" $3 "|" $4 }' > "$out/cases.txt"
python3 - "$out" "$src/scripts" <<'PY'
import csv, json, os, re, sys
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
import gridrun
rows, bad = [], 0
ida_ref = {}
cases = [l.rstrip("\n").split("|") for l in open(os.path.join(out, "cases.txt"))]
def load(name):
    base = os.path.join(out, name)
    s = gridrun.load_summary(out, name) or {}
    meta = gridrun.load_meta(out, name) or {}
    err = open(base + ".log").read().strip() if os.path.exists(base + ".log") else ""
    return s, meta, err
for name, expect, args in cases:
    s, meta, err = load(name)
    rc = meta.get("rc")
    if rc is None:
        outcome = "not run"
    elif rc == 0 and s.get("status") == "separated":
        outcome = "separated"
    elif meta.get("timeout"):
        outcome = "timeout"
    elif rc != 0 and ("linearly stable" in err or "explicit scheme unstable" in err):
        outcome = "stability"
    elif rc != 0 and "-pull_max_steps" in err:
        outcome = "bounded"
    else:
        outcome = "failed"
    ok = outcome == expect
    bad += not ok
    m = re.search(r"-E1 (\S+)", args); e1 = m.group(1) if m else ""
    m = re.search(r"-vp (\S+)", args); vp = m.group(1) if m else ""
    m = re.search(r"-integrator (\S+)", args); integ = m.group(1) if m else ""
    m = re.search(r"-(?:ida|ts)_rtol (\S+)", args); rtol = m.group(1) if m else ""
    if integ == "gfmd":
        integ = "gfmd " + re.search(r"-gfmd_variant (\S+)", args).group(1)
    setting = " ".join(a for a in re.findall(r"-(?:gfmd_dt|gfmd_lpf|gfmd_check|pull_max_steps) \S+", args))
    msg = err.splitlines()[-1] if err and outcome != "separated" else ""
    msg = msg.replace("snapoff: error: ", "")
    rows.append(dict(case=name, integrator=integ, E1=e1, vp=vp, rtol=rtol, setting=setting, expected=expect, outcome=outcome,
                     ok="yes" if ok else "NO", Fp=s.get("Fp", ""), W=s.get("W", ""), d_max=s.get("d_max", ""),
                     steps=s.get("steps", ""), rejected=s.get("rejected_steps", ""), d_last=s.get("d_last", ""),
                     cpu_s=round(meta["cpu_s"], 2) if "cpu_s" in meta else "", message=msg))
    if integ == "ida" and rtol == "1e-10" and outcome == "separated":
        ida_ref[(e1, vp)] = s
for r in rows:
    ref = ida_ref.get((r["E1"], r["vp"]))
    for k in ("Fp", "W"):
        r["d" + k] = (f"{(r[k] - ref[k]) / ref[k]:+.1e}" if ref and r["outcome"] == "separated" and r[k] != "" else "")
cols = ["case", "integrator", "E1", "vp", "rtol", "setting", "expected", "outcome", "ok", "Fp", "W", "d_max", "steps", "rejected",
        "d_last", "cpu_s", "dFp", "dW", "message"]
with open(os.path.join(out, "extremes.csv"), "w", newline="") as f:
    w = csv.writer(f); w.writerow(cols)
    for r in rows:
        w.writerow([r[c] for c in cols])
def fmt(v, spec):
    return format(v, spec) if isinstance(v, (int, float)) else str(v)
md = ["| integrator | E1/E0 | v_p | rtol / setting | outcome | F_p | W | rel. to IDA 1e-10 (F_p, W) | steps (rej.) | CPU [s] | message |",
      "|---|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    st = r["rtol"] or r["setting"] or "default dt"
    if r["rtol"] and r["setting"]:
        st += " " + r["setting"]
    oc = r["outcome"] + ("" if r["ok"] == "yes" else f" (expected {r['expected']})")
    rel = f"{r['dFp']}, {r['dW']}" if r["dFp"] else ""
    steps = f"{r['steps']} ({r['rejected']})" if r["steps"] != "" else ""
    if r["outcome"] == "bounded":
        rel = f"stopped at d = {fmt(r['d_last'], '.3g')}"
    md.append(f"| {r['integrator']} | {r['E1']} | {r['vp']} | {st} | {oc} | {fmt(r['Fp'], '.7g')} | {fmt(r['W'], '.7g')} | {rel} | "
              f"{steps} | {fmt(r['cpu_s'], '.3g')} | {r['message'][:200]} |")
text = "\n".join(md) + "\n"
open(os.path.join(out, "extremes.md"), "w").write(text)
print(text)
cpu = sum(r["cpu_s"] for r in rows if isinstance(r["cpu_s"], (int, float)))
print(f"extremes: {len(rows) - bad} of {len(rows)} as expected; CPU time {cpu:.0f} s in all")
sys.exit(1 if bad else 0)
PY
