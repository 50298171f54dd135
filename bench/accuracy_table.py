#!/usr/bin/env python3
"""The target table of issue 12: whole-process cost of a pull at -pull_accuracy EPS
against snapoff's own explicit GFMD at the same accuracy (docs/performance.md,
docs/convergence.md section 7).

For each v_p (R0 = 1 cylinder, options/cylinder-R1.opts, E1/E0 = 100) it runs, one
process at a time and interleaved (IDA, GFMD, IDA, GFMD, ...) so that both see the same
load:
  * snapoff -mode pull -pull_accuracy EPS (IDA, the default integrator), and
  * snapoff -mode pull -integrator gfmd at the step that meets EPS = 1e-3 in F_p and W
    (the convergence study's robust pick, docs/convergence.md section 3: paper variant
    dt 5e-4 at v_p = 1e-3, 1.25e-4 at 1e-2; exponential 5e-5 at 0.1, 1.25e-5 at 1;
    -gfmd_lpf 0.5, -gfmd_growth 1000),
each the whole process: the force-free state is computed (no -static_state cache), FFTW
plans as by default; -pull_energy false (the energies belong to neither integrator).
Wall and CPU time (user + sys, os.wait4) of the process, the minimum over --repeats
(noise on a shared machine only adds); the errors of F_p and W against the stored
references (IDA rtol 1e-11, docs/convergence.md section 2); the load average at the start
and the end. Prints a Markdown table and writes it to --out if given.

Usage: bench/accuracy_table.py -b build/snapoff [--src .] [--vp 1e-3,1e-2,0.1,1]
           [--accuracy 1e-3] [--repeats 1] [--no-gfmd] [--out table.md]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

REF = {1e-3: (0.09817581578, 0.01462005888), 1e-2: (0.1463013107, 0.02959940872),
       0.1: (0.2501623548, 0.06519454732), 1.0: (0.7059755169, 0.01720359481),
       10.0: (0.774538779, 0.009799098546)}
# GFMD at 1e-3 (docs/convergence.md section 3, robust picks): variant, dt
GFMD = {1e-3: ("paper", 5e-4), 1e-2: ("paper", 1.25e-4), 0.1: ("exponential", 5e-5),
        1.0: ("exponential", 1.25e-5)}
# issue 12 targets, whole process wall [s] at -pull_accuracy 1e-3
TARGET = {1e-3: 0.5, 1e-2: 0.35, 0.1: 0.3, 1.0: 0.25}


def run(cmd, summary):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.monotonic() - t0
    err = p.stderr.read().decode(errors="replace").strip()
    p.stderr.close()
    if status != 0:
        sys.exit(f"failed ({status}): {' '.join(cmd)}\n{err}")
    s = json.load(open(summary))
    return wall, ru.ru_utime + ru.ru_stime, s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-b", "--snapoff", required=True)
    ap.add_argument("--src", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--vp", default="1e-3,1e-2,0.1,1")
    ap.add_argument("--accuracy", type=float, default=1e-3)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--no-gfmd", action="store_true")
    ap.add_argument("--out")
    a = ap.parse_args()
    opts = os.path.join(a.src, "options", "cylinder-R1.opts")
    tmp = tempfile.mkdtemp(prefix="acctable")
    base = [a.snapoff, "-options_file", opts, "-mode", "pull", "-E1", "100", "-quiet", "-pull_energy", "false"]
    load0 = os.getloadavg()
    rows = []
    for vs in a.vp.split(","):
        vp = float(vs)
        best = {}
        for rep in range(a.repeats):
            jobs = [("ida", base + ["-vp", vs, "-pull_accuracy", repr(a.accuracy)])]
            if not a.no_gfmd and vp in GFMD:
                var, dt = GFMD[vp]
                jobs.append(("gfmd", base + ["-vp", vs, "-integrator", "gfmd", "-gfmd_variant", var, "-gfmd_dt", repr(dt),
                                             "-gfmd_lpf", "0.5", "-gfmd_growth", "1000"]))
            for name, cmd in jobs:
                sj = os.path.join(tmp, f"{name}_{vs}_{rep}.json")
                wall, cpu, s = run(cmd + ["-summary", sj], sj)
                b = best.get(name)
                best[name] = (min(wall, b[0]) if b else wall, min(cpu, b[1]) if b else cpu, s)
        Fr, Wr = REF.get(vp, (None, None))
        r = {"vp": vp}
        for name, (wall, cpu, s) in best.items():
            r[name] = dict(wall=wall, cpu=cpu, steps=s["steps"], pairs=s.get("fft_pairs_pull", 0),
                           eF=(s["Fp"] - Fr) / Fr if Fr else None, eW=(s["W"] - Wr) / Wr if Wr else None,
                           rtol=s.get("rtol"), static=s.get("forcefree_cpu_s"))
        rows.append(r)
    load1 = os.getloadavg()

    def e(x):
        return "–" if x is None else f"{x:+.1e}"
    out = [f"R0 = 1, E1/E0 = 100, -pull_accuracy {a.accuracy:g} (IDA) against -integrator gfmd at 1e-3; whole process, "
           f"min of {a.repeats}; load average {load0[0]:.1f} at the start, {load1[0]:.1f} at the end", "",
           "| v_p | IDA: rtol, steps | err F_p, W | wall [s] | CPU [s] | target [s] | GFMD: variant, dt, steps | err F_p, W | wall [s] | CPU [s] | ratio wall | ratio CPU |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        i, g = r["ida"], r.get("gfmd")
        t = TARGET.get(r["vp"])
        if t and a.accuracy == 1e-3:
            # the target is one core's wall time; on a loaded machine the CPU time is its better proxy
            v = ["%s %s" % (what, "met" if x <= t else "missed %.1f×" % (x / t)) for what, x in (("wall", i["wall"]), ("CPU", i["cpu"]))]
            tgt = f"≤ {t}: {', '.join(v)}"
        else:
            tgt = "–"
        line = f"| {r['vp']:g} | {i['rtol']:.3g}, {i['steps']} | {e(i['eF'])}, {e(i['eW'])} | {i['wall']:.2f} | {i['cpu']:.2f} | {tgt} |"
        if g:
            var, dt = GFMD[r["vp"]]
            line += (f" {var}, {dt:g}, {g['steps']} | {e(g['eF'])}, {e(g['eW'])} | {g['wall']:.2f} | {g['cpu']:.2f} |"
                     f" {g['wall'] / i['wall']:.1f} | {g['cpu'] / i['cpu']:.1f} |")
        else:
            line += " – | – | – | – | – | – |"
        out.append(line)
    text = "\n".join(out)
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
