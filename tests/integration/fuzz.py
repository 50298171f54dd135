#!/usr/bin/env python3
"""Fuzz test of snapoff's input handling (issue 13 item 6; docs/robustness.md, "Fuzz test").

A few hundred seeded random cases, each a command line and often an options file made of
random option sets: values that are finite and in range, or inf, nan, negative, zero, huge,
tiny, out of double range, empty, lists with empty entries, words; misspelled option names;
bad paths (folders, missing folders, /proc, /dev/full, a trailing '/', the same file twice);
snapshot formats (csv, hdf5, unknown, repeated) and series (-pull_snapshot_every);
bad state files (cut in half, a NaN, junk, a folder); options files that include themselves
or each other, nest too deep, are folders, hold lines without a dash, binary junk, CRLF
line ends or very long lines. The scenes are tiny (N = 128 or 256 points: a pull takes
0.1-0.2 s), so every run that starts finishes quickly.

Each run must, with an earlier pre.csv (-output) and pre.json (-summary) and a sentinel file
in its folder:
  * never crash: exit status < 128 and no timeout (60 s);
  * exit 0 with a valid summary (valid JSON; a pull's status "separated") when -summary
    names pre.json, or else
  * exit != 0 with exactly one line on stderr, "snapoff: error: ...", and pre.csv and
    pre.json untouched (same SHA-256 and mtime), unless the run started and then failed:
    then pre.json is a complete summary with "status": "failed" (outputs are atomic);
  * never touch the sentinel, never leave a temporary file (*.tmp*) behind.
Usage: fuzz.py SNAPOFF [-n CASES] [-s SEED] [-j JOBS] [--keep]
The seed (default 13, or $SNAPOFF_FUZZ_SEED) is printed; a failing case is printed as the
exact command line (and its options file), to be re-run by hand.
"""
import argparse
import concurrent.futures as cf
import hashlib
import json
import os
import random
import shlex
import shutil
import struct
import subprocess
import sys
import tempfile
import time

BASE = ["-R0", "1", "-L", "4", "-dx", "0.015625", "-gc_lattice_rule", "-quiet"]
# option -> values that are in range for the tiny scene
GOOD = {
    "-R0": ["1", "1.5"], "-L": ["4", "2"], "-dx": ["0.015625", "0.03125"], "-E0": ["1", "0.5"], "-E1": ["100", "10", "1000"],
    "-tau": ["1", "0.5"], "-dgamma": ["0.01", "0.02"], "-vp": ["1", "0.1", "10", "0.03"],
    "-geometry": ["cylinder"], "-czm": ["wang"], "-rheology": ["sls_maxwell", "sls_kelvin", "elastic", "prony"],
    "-prony_E": ["30,69", "99"], "-prony_tau": ["0.003,0.3", "0.01"], "-integrator": ["ida", "ts", "gfmd"],
    "-mode": ["theory", "static", "pull", "pull"], "-ida_rtol": ["1e-6", "1e-4"], "-ida_atol": ["0", "1e-8"],
    "-ts_rtol": ["1e-5", "1e-4"], "-gfmd_dt": ["0", "1e-4"], "-gfmd_lpf": ["0", "1"], "-gfmd_variant": ["paper", "exponential"],
    "-reg_eta": ["0", "1e-4"], "-pull_output_dd": ["0", "0.01"], "-pull_energy": ["true", "false"],
    "-static_rtol": ["1e-10", "1e-8"], "-static_start": ["forcefree", "near_max"], "-static_dz": ["0", "0.01"],
    "-theory_q0": ["330"], "-theory_v": ["0.1,1", "1e-3"], "-theory_method": ["closed_form", "quadrature"],
    "-contact_pc_type": ["nystrom", "fourier", "woodbury"], "-quiet": ["true", "1"], "-gc": ["0.07"],
    "-gc_lattice_rule": ["true", "false"], "-fftw_wisdom": ["none"], "-pull_dmax": ["0", "1"],
}
BADNUM = ["inf", "-inf", "nan", "NaN", "-1", "0", "1e300", "-1e300", "1e-300", "1e400", "-1e400", "", "abc", "1,,2", "1,2",
          ",", "--1", "1e", "0x", "99999999999999999999", "-0", "1.5.2", "+-3", "1e-320"]
BADWORD = ["", "nosuch", "x" * 300, "ida,ts", "-1", "inf", "Cylinder", "wang ", "pull2"]
PATHS = ["pre.csv", "pre.json", "adir", "adir/", "nodir/x.json", "new.json/", "/proc/snapoff_fuzz.json", "/dev/full",
         "/dev/null", "out.csv", ""]
STATES = ["good.bin", "half.bin", "nan.bin", "junk.bin", "empty.bin", "adir", "new.bin", "nodir/s.bin"]


FORMAT_RNG = random.Random(0)  # reseeded from the seed in main()


def misspell(rng, name):
    s = list(name[1:])
    k = rng.randrange(4)
    i = rng.randrange(len(s))
    if k == 0 and len(s) > 2:
        del s[i]
    elif k == 1:
        s.insert(i, rng.choice("abcdeilnoprstuvx_01"))
    elif k == 2 and i + 1 < len(s):
        s[i], s[i + 1] = s[i + 1], s[i]
    else:
        s[i] = rng.choice("abcdeilnoprstuvx_")
    return "-" + "".join(s)


def value(rng, opt):
    r = rng.random()
    if r < 0.45 and opt in GOOD:
        return rng.choice(GOOD[opt])
    if opt in ("-geometry", "-czm", "-rheology", "-integrator", "-mode", "-gfmd_variant", "-static_start", "-theory_method",
               "-contact_pc_type") and r < 0.8:
        return rng.choice(BADWORD)
    return rng.choice(BADNUM)


def option_pairs(rng, n, clean=False):
    """n random (option, value) pairs; some with a misspelled name, some paths and state files
    (clean: only in-range values of known options)."""
    pairs = []
    for _ in range(n):
        r = rng.random()
        if clean:
            opt = rng.choice(sorted(o for o in GOOD if o != "-mode"))
            pairs.append((opt, rng.choice(GOOD[opt])))
            continue
        if r < 0.08:
            pairs.append(("-output", rng.choice(PATHS)))
        elif r < 0.16:
            pairs.append(("-summary", rng.choice(PATHS)))
        elif r < 0.22:
            pairs.append(("-static_state", rng.choice(STATES)))
        elif r < 0.26:
            pairs.append(("-pull_snapshots", rng.choice(["snap", "adir/", "nodir/s", "pre"])))
            # the formats (docs/observers.md): known, unknown, repeated; a series with and without hdf5.
            # Drawn from a generator of their own, so the cases of a seed are those before, plus these.
            f = FORMAT_RNG
            if f.random() < 0.5:
                pairs.append(("-pull_snapshots_format", f.choice(["csv", "hdf5", "csv,hdf5", "hdf5,csv", "vtk", "hdf5,hdf5", ""])))
            if f.random() < 0.3:
                pairs.append(("-pull_snapshot_every", f.choice(["0", "3", "-1", "inf"])))
        else:
            opt = rng.choice(sorted(GOOD))
            v = value(rng, opt)
            if rng.random() < 0.12:
                opt, v = misspell(rng, opt), rng.choice(GOOD[opt])
            pairs.append((opt, v))
    if rng.random() < 0.05:
        pairs.append(("-snapoff_allow_unused", ""))
    return pairs


def options_file_lines(rng, pairs, clean=False):
    lines = [f"{o} {v}".rstrip() for o, v in pairs]
    r = rng.random() + (1 if clean else 0)
    bad = None
    if r < 0.10:
        bad = "-options_file self.opts"            # includes itself
    elif r < 0.15:
        bad = "-options_file b.opts"               # b includes a, a includes b (written below)
    elif r < 0.20:
        bad = "-options_file adir"                 # a folder
    elif r < 0.25:
        bad = "-options_file missing.opts"
    elif r < 0.30:
        bad = "R0 1"                               # no dash
    elif r < 0.35:
        bad = "\x00\x01junk\xff"                   # binary
    elif r < 0.40:
        bad = "-R0 1 -L 4"                         # two options on a line
    elif r < 0.44:
        bad = "-options_file"                      # no file name
    elif r < 0.48:
        bad = "-options_file deep0.opts"           # nests 20 deep
    elif r < 0.52:
        bad = "# " + "x" * 20000                   # a very long comment
    elif r < 0.56:
        bad = "-vp " + "1" * 5000                  # a very long number
    if bad is not None:
        lines.insert(rng.randrange(len(lines) + 1), bad)
    return lines, bad


def make_case(rng, idx):
    """(argv after the binary, options file text or None, description)."""
    clean = rng.random() < 0.3
    pairs = option_pairs(rng, rng.randrange(1, 5), clean)
    mode = rng.choice(["theory", "static", "pull", "pull"])
    args = BASE + ["-mode", mode] + (["-fftw_measure", "0"] if mode != "theory" else [])
    text = None
    if rng.random() < 0.35:
        lines, _ = options_file_lines(rng, option_pairs(rng, rng.randrange(0, 4), clean), clean)
        crlf = rng.random() < 0.1
        text = ("\r\n" if crlf else "\n").join(lines) + "\n"
        args += ["-options_file", "self.opts"]
    for o, v in pairs:
        args += [o] if v == "" and o == "-snapoff_allow_unused" else [o, v]
    if "-output" not in args:
        args += ["-output", "pre.csv"]
    if "-summary" not in args:
        args += ["-summary", "pre.json"]
    return args, text


def digest(p):
    try:
        st = os.stat(p)
        return hashlib.sha256(open(p, "rb").read()).hexdigest(), st.st_mtime_ns
    except OSError:
        return None


def run_case(exe, shared, root, idx, args, text, timeout=60):
    d = os.path.join(root, f"case{idx:04d}")
    os.makedirs(os.path.join(d, "adir"))
    words = " ".join(args) + " " + (text or "")
    for f in ("pre.csv", "pre.json", "sentinel.txt", "good.bin", "half.bin", "nan.bin", "junk.bin", "empty.bin", "b.opts"):
        if f in ("pre.csv", "pre.json", "sentinel.txt") or f in words:  # the others only where a case names them
            shutil.copy2(os.path.join(shared, f), os.path.join(d, f))
    if "deep0" in words:
        for k in range(20):
            with open(os.path.join(d, f"deep{k}.opts"), "w") as f:
                f.write(f"-options_file deep{k + 1}.opts\n" if k < 19 else "-R0 1\n")
    if text is not None:
        with open(os.path.join(d, "self.opts"), "w", newline="") as f:
            f.write(text)
    before = {f: digest(os.path.join(d, f)) for f in ("pre.csv", "pre.json", "sentinel.txt")}
    t0 = time.time()
    try:
        # TMPDIR of its own: two MPI singletons starting at once can race on
        # Open MPI's session folder in a shared /tmp ("A call to mkdir was
        # unable to create the desired directory", about 1 start in 500)
        mt = os.path.join(root, f"mpitmp{idx:04d}")
        os.makedirs(mt)
        p = subprocess.run([exe] + args, cwd=d, capture_output=True, timeout=timeout,
                           env=dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", TMPDIR=mt))
        rc, err = p.returncode, p.stderr.decode(errors="replace")
    except subprocess.TimeoutExpired:
        rc, err = "timeout", ""
    wall = time.time() - t0
    problems = []
    lines = [l for l in err.splitlines()]
    summary_arg = args[len(args) - 1 - args[::-1].index("-summary") + 1] if "-summary" in args else None
    if rc == "timeout":
        problems.append(f"timed out after {timeout} s")
    elif rc < 0 or rc >= 128:
        problems.append(f"crashed: exit status {rc}")
    elif rc == 0:
        if summary_arg == "pre.json":
            try:
                s = json.load(open(os.path.join(d, "pre.json")))
                if s.get("mode") == "pull" and s.get("status") != "separated":
                    problems.append(f"exit 0 but the pull's status is {s.get('status')!r}")
            except Exception as e:
                problems.append(f"exit 0 but pre.json is not valid JSON ({e})")
    else:
        if len(lines) != 1:
            problems.append(f"{len(lines)} lines on stderr, expected 1")
        elif not lines[0].startswith("snapoff: error: "):
            problems.append("the stderr line is not 'snapoff: error: ...'")
        elif "option -" not in lines[0] and "failed" not in lines[0]:
            problems.append("the error does not name an option")
        changed = [f for f in ("pre.csv", "pre.json") if digest(os.path.join(d, f)) != before[f]]
        if changed:
            try:
                failed = json.load(open(os.path.join(d, "pre.json"))).get("status") == "failed"
            except Exception:
                failed = False
            if not failed:
                problems.append(f"refused, but {', '.join(changed)} changed")
    if digest(os.path.join(d, "sentinel.txt")) != before["sentinel.txt"]:
        problems.append("sentinel.txt changed")
    left = [f for f in os.listdir(d) if ".tmp" in f or "snapoff-probe" in f]
    if left:
        problems.append(f"left behind: {left}")
    return dict(idx=idx, rc=rc, wall=wall, problems=problems, err=lines[:3], dir=d, args=args, text=text)


def setup_shared(exe, shared):
    os.makedirs(shared)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    subprocess.run([exe] + BASE + ["-mode", "pull", "-vp", "1", "-quiet", "-output", "pre.csv", "-summary", "pre.json",
                                   "-static_state", "good.bin"], cwd=shared, check=True, env=env)
    b = open(os.path.join(shared, "good.bin"), "rb").read()
    open(os.path.join(shared, "half.bin"), "wb").write(b[:len(b) // 2])
    nb = bytearray(b)
    off = len(nb) - 8 * 50
    nb[off:off + 8] = struct.pack(">d", float("nan"))
    open(os.path.join(shared, "nan.bin"), "wb").write(nb)
    open(os.path.join(shared, "junk.bin"), "wb").write(bytes(random.Random(1).randrange(256) for _ in range(3000)))
    open(os.path.join(shared, "empty.bin"), "wb").close()
    open(os.path.join(shared, "sentinel.txt"), "w").write("an earlier result that no run names\n")
    open(os.path.join(shared, "b.opts"), "w").write("-options_file self.opts\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("-n", type=int, default=250)
    ap.add_argument("-s", "--seed", type=int, default=int(os.environ.get("SNAPOFF_FUZZ_SEED", "13")))
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--keep", action="store_true", help="keep the case folders")
    a = ap.parse_args()
    exe = os.path.abspath(a.exe)
    root = tempfile.mkdtemp(prefix="snapoff-fuzz-")
    print(f"fuzz: seed {a.seed}, {a.n} cases, {a.j} at a time, in {root} (re-run: fuzz.py SNAPOFF -s {a.seed} -n {a.n})", flush=True)
    t0 = time.time()
    try:
        setup_shared(exe, os.path.join(root, "shared"))
        rng = random.Random(a.seed)
        FORMAT_RNG.seed(a.seed + 1)
        cases = [make_case(rng, i) for i in range(a.n)]
        with cf.ThreadPoolExecutor(max_workers=a.j) as pool:
            res = list(pool.map(lambda ic: run_case(exe, os.path.join(root, "shared"), root, ic[0], *ic[1]), enumerate(cases)))
        bad = [r for r in res if r["problems"]]
        n0 = sum(r["rc"] == 0 for r in res)
        nref = sum(isinstance(r["rc"], int) and 0 < r["rc"] < 128 for r in res)
        slow = max(res, key=lambda r: r["wall"])
        print(f"fuzz: {len(res)} cases: {n0} ran to a summary, {nref} stopped with an error; slowest case {slow['idx']} "
              f"({slow['wall']:.2f} s); {time.time() - t0:.1f} s in all")
        kinds = {}
        for r in res:
            if r["rc"] != 0 and r["err"]:
                k = r["err"][0].split(":")[2].strip().split(" ")[0:2] if r["err"][0].count(":") >= 2 else ["?"]
                kinds[" ".join(k)] = kinds.get(" ".join(k), 0) + 1
        print("fuzz: refusals by first words: " + ", ".join(f"{k} {v}" for k, v in sorted(kinds.items(), key=lambda x: -x[1])[:12]))
        for r in bad:
            print(f"FAIL case {r['idx']} (seed {a.seed}): {'; '.join(r['problems'])}")
            print(f"  command: cd {shlex.quote(r['dir'])} && {shlex.quote(exe)} {shlex.join(r['args'])}")
            if r["text"] is not None:
                print("  self.opts: " + repr(r["text"][:400]))
            for l in r["err"]:
                print("  stderr: " + l[:300])
        if not bad:
            print(f"ok   fuzz: every one of {len(res)} cases ran to a valid summary or stopped with one line, no crash, no file touched")
        return 1 if bad else 0
    finally:
        if a.keep or ("bad" in locals() and bad):
            print(f"fuzz: case folders kept in {root}")
        else:
            shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
