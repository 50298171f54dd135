#!/usr/bin/env python3
"""Convergence / work-precision study of -mode pull for one scene (docs/convergence.md).

For one scene (options file, E1, v_p) it runs
  * IDA over a ladder of -ida_rtol (optionally for several fixed -ida_atol),
  * PETSc TS (TSBDF by default) over a ladder of -ts_rtol (optionally several -ts_atol),
  * explicit GFMD over a ladder of fixed steps -gfmd_dt, per variant (paper, exponential,
    each with its low-pass filter constant -gfmd_lpf),
estimates the relative error of F_p, W and d_max of every run against a reference, and
writes a work-precision table and plots.

Reference (both are computed and compared; the first one is used):
  1. IDA at a much tighter tolerance (--ref-rtol, default 1e-11); its own error is
     estimated by its distance to IDA at 10x the tolerance (--ref-check-rtol).
  2. Richardson extrapolation of the two finest GFMD runs of each variant, first order:
     X* = (h1 X(h2) - h2 X(h1)) / (h1 - h2), h1 > h2 (= 2 X(dt/2) - X(dt) for a halving).

Cost columns: cpu_s = user + sys CPU time of the whole process (os.wait4), setup_cpu_s =
the CPU time of the same scene stopped after one step (static force-free state, plans,
GFMD's stability check), pull_cpu_s = cpu_s - setup_cpu_s (the integration and its
observation); wall_s / pull_wall_s from the summary (wall_s - wall_static_s); steps,
fft_pairs_pull (all transform pairs after the static state), krylov_iters: machine
independent. Runs cheaper than --repeat-below (5 s CPU) and the set-up run are run --repeats
(3) times and the smallest CPU time is kept. The runs use -pull_energy false unless --energy
(the energies cost 5 FFT pairs per step, five times GFMD's own work, and are not part of
any integrator).

GFMD cost control: before a GFMD run, its CPU time is estimated from the measured CPU per
step of the longest GFMD run done so far and its step count t_sep/dt (t_sep of the
reference); a run estimated above --max-cpu seconds is not launched and appears in the
table as status "not_run" with the estimated (extrapolated) cost.

Resumable: runs go through the grid runner scripts/gridrun.py (docs/robustness.md, "Grids
of runs"): every run writes OUTDIR/runs/KEY.json (the snapoff summary, atomically) and
KEY.meta.json (the runner's record, atomically: command, exit status, CPU and wall time,
last stderr line); a run that ended by itself (its .meta.json exists) is not run again, one
killed with the study is (--rerun-failed repeats those that did not separate).

Outputs in OUTDIR: workprecision.csv (one row per run), reference.csv (the reference and
its check), best.csv (per curve and rule: "robust" = the loosest setting from which on every
tighter setting of the ladder has |err F_p| and |err W| <= --target, "cheapest" = the
loosest setting that meets it; a log-log interpolated cost; for a GFMD curve that never
meets it a first-order extrapolation, marked "extrapolated"), report.md (Markdown tables), and with --plot wp_vp<VP>.png (gnuplot, pngcairo): error = max(|err F_p|,
|err W|) against pull CPU time, pull wall time and FFT pairs, one curve per integrator /
variant / atol.

Usage:
  bench/convergence_study.py -b SNAPOFF -o OUTDIR --vp 0.1 [--opts options/cylinder-R1.opts]
      [--E1 100] [--ida-rtol 1e-3,1e-4,...] [--ida-atol default,1e-9] [--ts-rtol ...]
      [--ts-atol default] [--gfmd-dt 1e-4,5e-5,...] [--gfmd-variant paper:0.5,exponential:0.5]
      [--gfmd-lpf 0.5] [--gfmd-extra '-gfmd_growth 1000'] [--ref-rtol 1e-11] [--target 1e-3]
      [--max-cpu 900] [--timeout 1200] [-j 2] [--plot] [--png FILE] [--energy] [--rerun-failed]
      [-- extra snapoff options]
  bench/convergence_study.py trade OUTDIR... [-o trade.csv] [--time N] [--retime]
      the trade at equal error: per study the cheapest robust GFMD and implicit settings and
      their cost ratios; --time N re-times both and the set-up run N times, interleaved.
An empty ladder (e.g. --ts-rtol '') leaves that integrator out.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(SRC, "scripts"))
import gridrun  # noqa: E402  the one grid runner


def floats(s):
    return [x.strip() for x in s.split(",") if x.strip()] if s else []


def parse():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                epilog="See the module docstring (head of this file) and docs/convergence.md.")
    p.add_argument("-b", "--binary", default=os.path.join(SRC, "build", "snapoff"))
    p.add_argument("-o", "--out", required=True)
    p.add_argument("--opts", default=os.path.join(SRC, "options", "cylinder-R1.opts"))
    p.add_argument("--E1", default="100")
    p.add_argument("--vp", required=True)
    p.add_argument("--ida-rtol", default="1e-2,1e-3,1e-4,1e-5,1e-6,1e-7,1e-8")
    p.add_argument("--ida-atol", default="default",
                   help="comma list of fixed -ida_atol values, one curve each; 'default' = rtol*gc")
    p.add_argument("--ts-rtol", default="1e-3,1e-4,1e-5,1e-6,1e-7,1e-8")
    p.add_argument("--ts-atol", default="default")
    p.add_argument("--gfmd-dt", default="",
                   help="comma list of fixed steps; default: (1, 1/2, 1/4, 1/8) x 1e-2 min(gc/vp, tau_R)")
    p.add_argument("--gfmd-variant", default="paper,exponential",
                   help="comma list of VARIANT or VARIANT:LPF (paper, exponential)")
    p.add_argument("--gfmd-lpf", default="0.5", help="-gfmd_lpf of variants given without :LPF")
    p.add_argument("--gfmd-extra", default="",
                   help="extra snapoff options of the GFMD runs only, e.g. '-gfmd_growth 1000' (docs/convergence.md)")
    p.add_argument("--ref-rtol", default="1e-11")
    p.add_argument("--ref-check-rtol", default="", help="default: 10 x --ref-rtol")
    p.add_argument("--target", type=float, default=1e-3)
    p.add_argument("--max-cpu", type=float, default=900.0,
                   help="do not launch a GFMD run whose estimated CPU time exceeds this [s]")
    p.add_argument("--timeout", type=float, default=1200.0, help="kill a run after this wall time [s]")
    p.add_argument("-j", "--jobs", type=int, default=2)
    p.add_argument("--repeats", type=int, default=3,
                   help="runs cheaper than --repeat-below (and the set-up run) are run this often; min CPU kept")
    p.add_argument("--repeat-below", type=float, default=5.0, help="[s CPU]")
    p.add_argument("--plot", action="store_true")
    p.add_argument("--png", default="", help="plot file (default OUTDIR/wp_vp<VP>.png)")
    p.add_argument("--energy", action="store_true", help="keep -pull_energy on (default off)")
    p.add_argument("--rerun-failed", action="store_true")
    p.add_argument("--dry-run", action="store_true", help="print the commands only")
    p.add_argument("extra", nargs="*", help="extra snapoff options (after --)")
    a = p.parse_args()
    if not a.ref_check_rtol:
        a.ref_check_rtol = "%g" % (10 * float(a.ref_rtol))
    return a


class Run:
    """One snapoff invocation (one point of a curve)."""

    def __init__(self, integ, variant, group, setting, param, args, atol="", lpf=""):
        self.integ, self.variant, self.group, self.setting = integ, variant, group, setting
        self.param, self.args, self.atol, self.lpf = param, args, atol, lpf
        self.key = (group + "_" + setting).replace("=", "").replace(" ", "")
        self.summary, self.meta = {}, {}
        self.estimated_cpu = None


def scene_args(a):
    args = ["-options_file", a.opts, "-mode", "pull", "-E1", a.E1, "-vp", a.vp, "-quiet"]
    if not a.energy:
        args += ["-pull_energy", "false"]
    return args + a.extra


def build_runs(a):
    runs = []
    for atol in floats(a.ida_atol):
        grp = "ida" if atol == "default" else f"ida_atol{atol}"
        for r in floats(a.ida_rtol):
            extra = [] if atol == "default" else ["-ida_atol", atol]
            runs.append(Run("ida", "", grp, f"rtol{r}", float(r),
                            ["-integrator", "ida", "-ida_rtol", r] + extra, atol))
    for atol in floats(a.ts_atol):
        grp = "ts" if atol == "default" else f"ts_atol{atol}"
        for r in floats(a.ts_rtol):
            extra = [] if atol == "default" else ["-ts_atol", atol]
            runs.append(Run("ts", "bdf", grp, f"rtol{r}", float(r),
                            ["-integrator", "ts", "-ts_rtol", r] + extra, atol))
    dts = floats(a.gfmd_dt)
    if not dts:
        t = 1e-2 * min(0.0175156 / float(a.vp), 0.01 * 100.0 / float(a.E1))
        dts = ["%.4g" % (t / k) for k in (1, 2, 4, 8)]
    for vs in floats(a.gfmd_variant):
        v, _, lpf = vs.partition(":")
        lpf = lpf or a.gfmd_lpf
        grp = f"gfmd_{v}_lpf{lpf}"
        for dt in sorted(dts, key=lambda x: -float(x)):
            runs.append(Run("gfmd", v, grp, f"dt{dt}", float(dt),
                            ["-integrator", "gfmd", "-gfmd_variant", v, "-gfmd_lpf", lpf, "-gfmd_dt", dt,
                             "-pull_max_steps", "2000000000"] + a.gfmd_extra.split(), lpf=lpf))
    return runs


def run_one(a, run, always_repeat=False):
    """Run snapoff (unless done), return run with .summary and .meta filled in."""
    d = os.path.join(a.out, "runs")
    js = os.path.join(d, run.key + ".json")
    # rerun_failed: a run that did not separate (and was not refused) is not finished
    meta0 = gridrun.load_meta(d, run.key)
    summ0 = gridrun.load_summary(d, run.key) or {}
    rerun = a.rerun_failed and meta0 is not None and summ0.get("status") != "separated" and not meta0.get("refused")
    cmd = [a.binary] + scene_args(a) + run.args + ["-summary", "{summary}"]
    if a.dry_run:
        print(" ".join(c.replace("{summary}", js) for c in cmd))
        return run
    point = gridrun.Point(run.key, cmd, accept="exit")

    def extra(p, meta):
        # cheap runs: repeat and keep the smallest CPU time (noise on a shared machine only adds)
        samples = [meta["cpu_s"]]
        nrep = a.repeats if (meta["rc"] == 0 or always_repeat) and meta["cpu_s"] < a.repeat_below else 1
        errf = os.path.join(d, run.key + ".rep.log")
        for _ in range(nrep - 1):
            tmpjs = js + ".rep"
            samples.append(gridrun.execute([x if x != js else tmpjs for x in meta["cmd"]], errf, timeout=a.timeout)["cpu_s"])
            for f in (tmpjs, errf):
                if os.path.exists(f):
                    os.remove(f)
        return {"cpu_s": min(samples), "cpu_samples": samples, "shell_wall_s": meta["wall_s"],
                "refused": meta["rc"] != 0 and "is not allowed" in meta["stderr_last"],
                "load": open("/proc/loadavg").read().split()[:3]}

    what, meta = gridrun.run_point(d, point, force=rerun, timeout=a.timeout,
                                   log=lambda m: print(m, flush=True), extra_meta=extra)
    run.meta = meta or gridrun.load_meta(d, run.key) or {}
    run.summary = gridrun.load_summary(d, run.key) or {}
    if what == "ran":
        print(f"conv: {run.key}: rc {run.meta['rc']} {run.summary.get('status', '-')} "
              f"cpu {run.meta['cpu_s']:.2f} s (min of {len(run.meta['cpu_samples'])}) wall {run.meta['wall_s']:.1f} s", flush=True)
    return run


def status_of(run):
    if run.estimated_cpu is not None and not run.meta:
        return "not_run"
    if run.summary.get("status") == "separated":
        return "separated"
    if run.meta.get("timeout"):
        return "timeout"
    if run.meta.get("refused"):
        return "refused"
    return run.summary.get("status", "error") if run.meta else "missing"


def rel(x, ref):
    return (x - ref) / ref if ref else float("nan")


def gfmd_cpu_per_step(runs, setup_cpu, group=None):
    """CPU per step of the pull (pull_cpu / steps) of the completed GFMD run (of group, if given) with the
    most steps: the least affected by the noise of the subtracted set-up time."""
    done = [r for r in runs if r.integ == "gfmd" and status_of(r) == "separated" and r.summary.get("steps", 0) > 0
            and (group is None or r.group == group)]
    if not done:
        return None
    r = max(done, key=lambda r: r.summary["steps"])
    return max(r.meta["cpu_s"] - setup_cpu, 0.0) / r.summary["steps"], r


def fmt(x, f=".4g"):
    if x is None or x == "" or (isinstance(x, float) and math.isnan(x)):
        return ""
    return format(x, f)


def main():
    a = parse()
    a.binary = os.path.abspath(a.binary)
    a.opts = os.path.abspath(a.opts)
    if not os.access(a.binary, os.X_OK):
        sys.exit(f"convergence_study: snapoff binary '{a.binary}' not found or not executable (-b)")
    os.makedirs(os.path.join(a.out, "runs"), exist_ok=True)
    runs = build_runs(a)
    ref = Run("ida", "", "ref", f"rtol{a.ref_rtol}", float(a.ref_rtol),
              ["-integrator", "ida", "-ida_rtol", a.ref_rtol])
    refchk = Run("ida", "", "ref", f"rtol{a.ref_check_rtol}", float(a.ref_check_rtol),
                 ["-integrator", "ida", "-ida_rtol", a.ref_check_rtol])
    setup = Run("ida", "", "setup", "steps1", 1, ["-integrator", "ida", "-pull_max_steps", "1"])
    pool = cf.ThreadPoolExecutor(max_workers=max(1, a.jobs))

    # phase 1: set-up cost, reference, implicit ladders, the coarsest step of each GFMD variant
    first = {}
    for r in runs:
        if r.integ == "gfmd" and r.group not in first:
            first[r.group] = r
    phase1 = [ref, refchk, setup] + [r for r in runs if r.integ != "gfmd"] + list(first.values())
    # longest first (tight tolerances) so that the slots stay busy
    order = sorted(phase1, key=lambda r: (r is not ref, r.integ == "gfmd", r.param if r.integ != "gfmd" else 0))
    list(pool.map(lambda r: run_one(a, r, always_repeat=r is setup), order))
    if a.dry_run:
        for r in runs:
            if r.integ == "gfmd" and r not in first.values():
                run_one(a, r)
        return 0
    setup_cpu = setup.meta.get("cpu_s", 0.0)
    rs = ref.summary
    if rs.get("status") != "separated":
        sys.exit(f"convergence_study: the reference run {ref.key} did not separate: {ref.meta.get('stderr_last')}")
    t_sep = rs["t_sep"]

    # phase 2: the remaining GFMD steps, coarse to fine per variant, each after a cost estimate
    def gfmd_chain(group):
        for r in [r for r in runs if r.group == group and r is not first[group]]:
            cps = gfmd_cpu_per_step(runs, setup_cpu)
            if cps and not os.path.exists(os.path.join(a.out, "runs", r.key + ".meta.json")):
                est = cps[0] * t_sep / r.param + setup_cpu
                if est > a.max_cpu:
                    r.estimated_cpu = est
                    print(f"conv: {r.key}: not run, estimated {est:.0f} s CPU > --max-cpu {a.max_cpu:g} "
                          f"({t_sep / r.param:.3g} steps x {cps[0] * 1e3:.3f} ms/step from {cps[1].key})", flush=True)
                    continue
            run_one(a, r)
    list(pool.map(gfmd_chain, list(first)))
    pool.shutdown()

    # ---------------------------------------------------------------- errors
    keys = ("Fp", "W", "d_max")
    refv = {k: rs[k] for k in keys}
    rows = []
    for r in runs:
        s, m, st = r.summary, r.meta, status_of(r)
        row = {"vp": a.vp, "E1": a.E1, "integrator": r.integ, "variant": r.variant, "group": r.group,
               "setting": r.setting, "param": r.param, "atol": r.atol, "lpf": r.lpf, "status": st}
        ok = st == "separated"
        for k in keys:
            row[k] = s.get(k) if ok else None
            row["err_" + k] = rel(s[k], refv[k]) if ok and k in s else None
        row["err_max"] = max(abs(row["err_Fp"]), abs(row["err_W"])) if ok else None
        row["cpu_s"] = m.get("cpu_s")
        row["setup_cpu_s"] = setup_cpu
        row["pull_cpu_s"] = max(m["cpu_s"] - setup_cpu, 0.0) if ok else None
        row["wall_s"] = s.get("wall_s") if ok else None
        row["pull_wall_s"] = s["wall_s"] - s["wall_static_s"] if ok else None
        for k in ("steps", "rejected_steps", "newton_iters", "krylov_iters", "residual_evals",
                  "fft_pairs", "fft_pairs_pull"):
            row[k] = s.get(k) if ok else None
        row["fft_per_step"] = s["fft_pairs_pull"] / max(s["steps"], 1) if ok else None
        row["cost_estimated"] = 0
        row["note"] = "" if ok else (m.get("stderr_last", "") or "")[:200]
        if st == "not_run":
            row["cost_estimated"] = 1
            row["cpu_s"] = r.estimated_cpu
            row["pull_cpu_s"] = r.estimated_cpu - setup_cpu
            row["steps"] = int(round(t_sep / r.param))
            done = [x for x in runs if x.group == r.group and status_of(x) == "separated"]
            fps = done[0].summary["fft_pairs_pull"] / max(done[0].summary["steps"], 1) if done else 1.0
            row["fft_pairs_pull"] = int(round(row["steps"] * fps))
            row["note"] = f"not run: estimated {r.estimated_cpu:.0f} s CPU > --max-cpu {a.max_cpu:g}"
        rows.append(row)
    cols = ["vp", "E1", "integrator", "variant", "group", "setting", "param", "atol", "lpf", "status",
            "Fp", "W", "d_max", "err_Fp", "err_W", "err_d_max", "err_max", "cpu_s", "setup_cpu_s", "pull_cpu_s",
            "wall_s", "pull_wall_s", "steps", "rejected_steps", "newton_iters", "krylov_iters", "residual_evals",
            "fft_pairs", "fft_pairs_pull", "fft_per_step", "cost_estimated", "note"]

    def cell(v):
        if v is None:
            return ""
        if isinstance(v, float):
            return "%.10g" % v
        return v
    with open(os.path.join(a.out, "workprecision.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for row in rows:
            w.writerow([cell(row[c]) for c in cols])

    # ---------------------------------------------------------------- reference and its check
    refrows = [("ida", f"rtol {a.ref_rtol} (reference)", rs, None)]
    if refchk.summary.get("status") == "separated":
        refrows.append(("ida", f"rtol {a.ref_check_rtol} (check)", refchk.summary, None))
    rich_info = {}
    for grp in first:
        done = sorted([r for r in runs if r.group == grp and status_of(r) == "separated"], key=lambda r: r.param)
        if len(done) >= 2:
            r2, r1 = done[0], done[1]      # finest, second finest
            h1, h2 = r1.param, r2.param
            x = {k: (h1 * r2.summary[k] - h2 * r1.summary[k]) / (h1 - h2) for k in keys}
            order = None
            if len(done) >= 3 and abs(done[2].param / h1 - h1 / h2) < 1e-9:
                r0 = done[2]
                num = r0.summary["W"] - r1.summary["W"]
                den = r1.summary["W"] - r2.summary["W"]
                if num * den > 0:
                    order = math.log(num / den) / math.log(h1 / h2)
            rich_info[grp] = (h1, h2, order)
            refrows.append(("gfmd", f"{grp} Richardson dt {h1:g}/{h2:g}", x, order))
    with open(os.path.join(a.out, "reference.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["vp", "method", "setting", "Fp", "W", "d_max", "diff_Fp", "diff_W", "diff_d_max",
                    "observed_order_W"])
        for m, lab, x, order in refrows:
            w.writerow([a.vp, m, lab] + ["%.10g" % x[k] for k in keys] +
                       ["%.3e" % rel(x[k], refv[k]) for k in keys] + [fmt(order, ".3f")])

    # ---------------------------------------------------------------- best setting at the target
    best = []
    groups = []
    for r in runs:
        if r.group not in groups:
            groups.append(r.group)
    byg = {g: [x for x in rows if x["group"] == g] for g in groups}

    def meets(x):
        return abs(x["err_Fp"]) <= a.target and abs(x["err_W"]) <= a.target

    for g in groups:
        meas = sorted([x for x in byg[g] if x["status"] == "separated"], key=lambda y: -y["param"])  # loose first
        for rule in ("cheapest", "robust"):
            b = {"vp": a.vp, "group": g, "integrator": byg[g][0]["integrator"], "variant": byg[g][0]["variant"],
                 "rule": rule}
            if rule == "cheapest":
                good = [x for x in meas if meets(x)]
            else:  # the loosest setting from which on every tighter measured setting meets the target
                good = [x for i, x in enumerate(meas) if all(meets(y) for y in meas[i:])][:1]
            if good:
                x = good[0]  # the loosest (cheapest in steps; CPU times of cheap runs are noisy)
                b.update(kind="measured", setting=x["setting"], err_Fp=x["err_Fp"], err_W=x["err_W"],
                         pull_cpu_s=x["pull_cpu_s"], cpu_s=x["cpu_s"], pull_wall_s=x["pull_wall_s"],
                         steps=x["steps"], fft_pairs_pull=x["fft_pairs_pull"], krylov_iters=x["krylov_iters"])
                # log-log interpolation of the cost at err_max = target between the next looser
                # (failing) setting and this one
                i = meas.index(x)
                if i > 0 and meas[i - 1]["err_max"] > a.target and meas[i - 1]["pull_cpu_s"] > 0 \
                        and x["pull_cpu_s"] > 0:
                    y = meas[i - 1]
                    e0, e1 = math.log(y["err_max"]), math.log(max(x["err_max"], 1e-300))
                    c0, c1 = math.log(y["pull_cpu_s"]), math.log(x["pull_cpu_s"])
                    f0, f1 = math.log(y["fft_pairs_pull"]), math.log(x["fft_pairs_pull"])
                    t = (math.log(a.target) - e0) / (e1 - e0) if e1 != e0 else 1.0
                    b["interp_pull_cpu_s"] = math.exp(c0 + t * (c1 - c0))
                    b["interp_fft_pairs_pull"] = math.exp(f0 + t * (f1 - f0))
            elif g.startswith("gfmd") and meas and gfmd_cpu_per_step(runs, setup_cpu, g):
                # extrapolate: first order, error proportional to dt (from the finest measured run);
                # cost from the CPU per step of this variant's longest run
                cps = gfmd_cpu_per_step(runs, setup_cpu, g)
                x = meas[-1]
                dtn = x["param"] * min(a.target / max(abs(x["err_Fp"]), 1e-300),
                                       a.target / max(abs(x["err_W"]), 1e-300))
                steps = t_sep / dtn
                b.update(kind="extrapolated", setting=f"dt{dtn:.3g}", err_Fp=None, err_W=None,
                         pull_cpu_s=cps[0] * steps, cpu_s=cps[0] * steps + setup_cpu, pull_wall_s=None,
                         steps=int(steps), fft_pairs_pull=int(steps * x["fft_per_step"]), krylov_iters=0,
                         note=f"first-order extrapolation from {x['setting']} (errors {x['err_Fp']:.2e}, "
                              f"{x['err_W']:.2e}) and {cps[0] * 1e3:.3f} ms CPU/step of {cps[1].key}")
            else:
                b.update(kind="none", setting="", note="no setting reached the target")
            best.append(b)
    bcols = ["vp", "group", "integrator", "variant", "rule", "kind", "setting", "err_Fp", "err_W", "pull_cpu_s", "cpu_s",
             "pull_wall_s", "steps", "fft_pairs_pull", "krylov_iters", "interp_pull_cpu_s", "interp_fft_pairs_pull",
             "note"]
    with open(os.path.join(a.out, "best.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(bcols)
        for b in best:
            w.writerow([cell(b.get(c)) for c in bcols])

    # ---------------------------------------------------------------- report.md
    md = [f"# Work-precision study: {os.path.basename(a.opts)}, E1 = {a.E1}, v_p = {a.vp}", "",
          f"Reference: IDA -ida_rtol {a.ref_rtol}: F_p = {rs['Fp']:.10g}, W = {rs['W']:.10g}, "
          f"d_max = {rs['d_max']:.8g} ({rs['steps']} steps, {ref.meta['cpu_s']:.1f} s CPU). "
          f"Set-up CPU (static state, one step): {setup_cpu:.2f} s. Target {a.target:g}.", "",
          "| method | setting | F_p | W | d_max | diff F_p | diff W | diff d_max | order (W) |",
          "|---|---|---|---|---|---|---|---|---|"]
    for m, lab, x, order in refrows:
        md.append(f"| {m} | {lab} | {x['Fp']:.10g} | {x['W']:.10g} | {x['d_max']:.8g} | "
                  + " | ".join("%.2e" % rel(x[k], refv[k]) for k in keys) + f" | {fmt(order, '.2f')} |")
    md += ["", "| curve | setting | status | err F_p | err W | err d_max | steps | Krylov | FFT pairs | "
           "FFT/step | pull CPU [s] | pull wall [s] |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for x in rows:
        md.append(f"| {x['group']} | {x['setting']} | {x['status']} | {fmt(x['err_Fp'], '.2e')} | "
                  f"{fmt(x['err_W'], '.2e')} | {fmt(x['err_d_max'], '.2e')} | {fmt(x['steps'], 'd')} | "
                  f"{fmt(x['krylov_iters'], 'd')} | {fmt(x['fft_pairs_pull'], 'd')} | {fmt(x['fft_per_step'], '.1f')} | "
                  f"{fmt(x['pull_cpu_s'], '.3g')}{' (est.)' if x['cost_estimated'] else ''} | "
                  f"{fmt(x['pull_wall_s'], '.3g')} |")
    md += ["", f"Cheapest setting with |err F_p| and |err W| <= {a.target:g} (rule cheapest: any measured point; "
           "robust: every tighter setting of the ladder meets it too):", "",
           "| curve | rule | kind | setting | err F_p | err W | pull CPU [s] | steps | FFT pairs | interpolated pull CPU [s] |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for b in best:
        md.append(f"| {b['group']} | {b['rule']} | {b['kind']} | {b.get('setting', '')} | {fmt(b.get('err_Fp'), '.2e')} | "
                  f"{fmt(b.get('err_W'), '.2e')} | {fmt(b.get('pull_cpu_s'), '.3g')} | {fmt(b.get('steps'), 'd')} | "
                  f"{fmt(b.get('fft_pairs_pull'), 'd')} | {fmt(b.get('interp_pull_cpu_s'), '.3g')} |")
    notes = [f"- {x['group']} {x['setting']}: {x['note']}" for x in rows if x["note"]]
    notes += [f"- best {b['group']} ({b['rule']}): {b['note']}" for b in best if b.get("note")]
    if notes:
        md += ["", "Notes:", ""] + notes
    open(os.path.join(a.out, "report.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))

    if a.plot:
        plot(a, rows, groups)
    return 0


def plot(a, rows, groups):
    gp = shutil.which("gnuplot")
    if not gp:
        print("convergence_study: gnuplot not found (bash scripts/install-deps.sh --figures); no plot", file=sys.stderr)
        return
    files = []
    for g in groups:
        pts = [x for x in rows if x["group"] == g and x["status"] == "separated"]
        if not pts:
            continue
        fn = os.path.join(a.out, f"plot_{g}.dat")
        with open(fn, "w") as f:
            f.write("# pull_cpu_s pull_wall_s fft_pairs_pull err_max setting\n")
            for x in sorted(pts, key=lambda y: -y["param"]):
                f.write(f"{max(x['pull_cpu_s'], 1e-3):.6g} {max(x['pull_wall_s'], 1e-3):.6g} "
                        f"{x['fft_pairs_pull']} {max(x['err_max'], 1e-12):.6g} {x['setting']}\n")
        files.append((g, fn))
    if not files:
        return
    png = a.png or os.path.join(a.out, f"wp_vp{a.vp}.png")
    lines = ["set terminal pngcairo size 1500,520 font 'Sans,10'", f"set output '{png}'",
             "set logscale xy", "set format y '10^{%L}'", "set format x '10^{%L}'", "set grid",
             "set key bottom left font ',9'", "set ylabel 'max(|err F_p|, |err W|)'",
             f"set multiplot layout 1,3 title 'R0 = 1 cylinder, E1/E0 = {a.E1}, v_p = {a.vp}: "
             f"error against the IDA reference (rtol {a.ref_rtol}); dashed: target {a.target:g}'"]
    for col, lab in ((1, "pull CPU time [s] (user+sys, minus set-up)"), (2, "pull wall time [s] (shared machine)"),
                     (3, "FFT pairs of the pull")):
        lines.append(f"set xlabel '{lab}'")
        parts = []
        for i, (g, fn) in enumerate(files):
            dash = 1 if "atol" not in g else 2
            parts.append(f"'{fn}' using {col}:4 with linespoints lw 2 pt {i + 4} dt {dash} lc {i + 1} "
                         f"title '{g.replace('_', ' ')}'")
        parts.append(f"{a.target} with lines dt 3 lc rgb 'black' notitle")
        lines.append("plot " + ", ".join(parts))
    lines.append("unset multiplot")
    gpf = os.path.join(a.out, "wp.gp")
    open(gpf, "w").write("\n".join(lines) + "\n")
    subprocess.run([gp, gpf], check=True)
    print(f"convergence_study: wrote {png}")


def timed(a, d, r):
    """Interleaved re-timing of the robust picks (see trade --time); {} if not asked and not stored."""
    tf = os.path.join(d, "timing.json")
    keys = {"setup": "setup_steps1"}
    for lab in ("implicit", "gfmd"):
        if r[f"robust_{lab}_kind"] != "measured":
            return {}
        keys[lab] = r[f"robust_{lab}_group"] + "_" + r[f"robust_{lab}_setting"]
    t = json.load(open(tf)) if os.path.exists(tf) and not a.retime else {}
    if t.get("keys") != keys:
        t = {}
    if not t and a.time > 0:
        t = {"keys": keys, "samples": {k: [] for k in keys}, "pull_wall": {k: [] for k in keys}}
        os.makedirs(os.path.join(d, "timing"), exist_ok=True)
        cmds = {}
        for lab, key in keys.items():
            cmd = json.load(open(os.path.join(d, "runs", key + ".meta.json")))["cmd"]
            js = os.path.join(d, "timing", key + ".json")
            cmds[lab] = [js if c.endswith(key + ".json") else c for c in cmd]
        for n in range(a.time):
            for lab in ("setup", "implicit", "gfmd"):
                js = os.path.join(d, "timing", keys[lab] + ".json")
                cpu = gridrun.execute(cmds[lab], os.path.join(d, "timing", keys[lab] + ".err"), timeout=a.timeout)["cpu_s"]
                t["samples"][lab].append(cpu)
                if lab != "setup" and os.path.exists(js):
                    s = json.load(open(js))
                    t["pull_wall"][lab].append(s["wall_s"] - s["wall_static_s"])
                print(f"conv: timing {d} {keys[lab]} #{n + 1}: cpu {cpu:.2f} s", flush=True)
        json.dump(t, open(tf, "w"), indent=1)
    if not t:
        return {}
    su = min(t["samples"]["setup"])
    out = {"timed_n": len(t["samples"]["setup"]), "timed_setup_cpu_s": su}
    for lab in ("implicit", "gfmd"):
        out[f"timed_{lab}_pull_cpu_s"] = min(t["samples"][lab]) - su
        out[f"timed_{lab}_pull_wall_s"] = min(t["pull_wall"][lab]) if t["pull_wall"][lab] else ""
    ip, gp = out["timed_implicit_pull_cpu_s"], out["timed_gfmd_pull_cpu_s"]
    out["timed_ratio_pull_cpu"] = gp / ip if ip > 0 else ""
    iw, gw = out["timed_implicit_pull_wall_s"], out["timed_gfmd_pull_wall_s"]
    out["timed_ratio_pull_wall"] = gw / iw if iw and gw else ""
    return out


GOALS = {0.001: (30.0, "implicit >= 30x faster"), 0.1: (1.0, "implicit faster"), 10.0: (1.0, "implicit not slower")}


def trade(argv):
    """trade DIR... [-o FILE.csv]: the speed-accuracy trade from the best.csv of several studies."""
    p = argparse.ArgumentParser(prog="convergence_study.py trade",
                                description="GFMD against the best implicit setting at equal error, per v_p")
    p.add_argument("dirs", nargs="+")
    p.add_argument("-o", "--out", default="")
    p.add_argument("--time", type=int, default=0,
                   help="re-time the two chosen (robust) settings and the set-up run N times each, interleaved "
                        "(set-up, implicit, GFMD, set-up, ...), one process at a time; min CPU kept (DIR/timing.json)")
    p.add_argument("--retime", action="store_true", help="discard an existing DIR/timing.json")
    a = p.parse_args(argv)
    a.timeout = 3600.0
    rows = []
    for d in a.dirs:
        best = list(csv.DictReader(open(os.path.join(d, "best.csv"))))
        vp = best[0]["vp"]
        r = {"vp": vp}
        for rule in ("robust", "cheapest"):
            def pick(pred):
                c = [b for b in best if b["rule"] == rule and pred(b["group"]) and b["pull_cpu_s"]]
                return min(c, key=lambda b: float(b["pull_cpu_s"])) if c else None
            g = pick(lambda x: x.startswith("gfmd"))
            i = pick(lambda x: not x.startswith("gfmd"))
            for lab, b in (("gfmd", g), ("implicit", i)):
                for k in ("group", "kind", "setting", "err_Fp", "err_W", "pull_cpu_s", "cpu_s", "pull_wall_s",
                          "steps", "fft_pairs_pull", "krylov_iters"):
                    r[f"{rule}_{lab}_{k}"] = b[k] if b else ""
            ok = g and i
            r[f"{rule}_ratio_pull_cpu"] = float(g["pull_cpu_s"]) / float(i["pull_cpu_s"]) if ok else ""
            r[f"{rule}_ratio_cpu"] = float(g["cpu_s"]) / float(i["cpu_s"]) if ok else ""
            r[f"{rule}_ratio_fft_pairs"] = float(g["fft_pairs_pull"]) / float(i["fft_pairs_pull"]) if ok else ""
            r[f"{rule}_ratio_pull_wall"] = (float(g["pull_wall_s"]) / float(i["pull_wall_s"])
                                            if ok and g["pull_wall_s"] and i["pull_wall_s"] else "")
        r.update(timed(a, d, r))
        goal = GOALS.get(float(vp))
        r["goal"] = goal[1] if goal else ""
        x = r["timed_ratio_pull_cpu"] if r.get("timed_ratio_pull_cpu", "") != "" else r["robust_ratio_pull_cpu"]
        if goal and x != "":
            r["verdict"] = "met" if (x > goal[0] if float(vp) == 0.1 else x >= goal[0]) else "missed"
        else:
            r["verdict"] = ""
        rows.append(r)
    rows.sort(key=lambda r: float(r["vp"]))
    cols = []
    for r in rows:
        cols += [c for c in r if c not in cols]
    if a.out:
        with open(a.out, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for r in rows:
                w.writerow([r.get(c, "") for c in cols])
    f = lambda x, s=".2e": format(float(x), s) if x not in ("", None) else ""
    print("Robust picks (every tighter setting of the ladder also meets the target). Pull CPU: interleaved re-timing "
          "(trade --time, min of n) where marked 't', else from the study. Ratios GFMD / implicit.\n")
    print("| v_p | GFMD: curve, setting | err F_p, W | steps | FFT pairs | pull CPU [s] "
          "| implicit: curve, setting | err F_p, W | steps | FFT pairs | pull CPU [s] "
          "| ratio pull CPU | ratio pull wall | ratio FFT pairs | goal | verdict | cheapest implicit point: setting, "
          "ratio FFT pairs |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        p = "robust_"
        tm = r.get("timed_ratio_pull_cpu", "") != ""
        ext = " (extrapolated)" if r[p + "gfmd_kind"] == "extrapolated" else ""
        cpu = {lab: (f(r[f"timed_{lab}_pull_cpu_s"], ".3g") + " t") if tm else f(r[p + lab + "_pull_cpu_s"], ".3g")
               for lab in ("gfmd", "implicit")}
        rc = f(r["timed_ratio_pull_cpu"], ".3g") if tm else f(r[p + "ratio_pull_cpu"], ".3g")
        rw = f(r["timed_ratio_pull_wall"], ".3g") if tm else f(r[p + "ratio_pull_wall"], ".3g")
        print(f"| {r['vp']} | {r[p + 'gfmd_group']} {r[p + 'gfmd_setting']}{ext} "
              f"| {f(r[p + 'gfmd_err_Fp'])}, {f(r[p + 'gfmd_err_W'])} | {r[p + 'gfmd_steps']} "
              f"| {r[p + 'gfmd_fft_pairs_pull']} | {cpu['gfmd']} "
              f"| {r[p + 'implicit_group']} {r[p + 'implicit_setting']} "
              f"| {f(r[p + 'implicit_err_Fp'])}, {f(r[p + 'implicit_err_W'])} | {r[p + 'implicit_steps']} "
              f"| {r[p + 'implicit_fft_pairs_pull']} | {cpu['implicit']} "
              f"| {rc}{' t' if tm else ''} | {rw} | {f(r[p + 'ratio_fft_pairs'], '.3g')} | {r['goal']} "
              f"| {r['verdict']} | {r['cheapest_implicit_group']} {r['cheapest_implicit_setting']}, "
              f"{f(r['cheapest_ratio_fft_pairs'], '.3g')} |")
    return 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "trade":
        sys.exit(trade(sys.argv[2:]))
    sys.exit(main())
