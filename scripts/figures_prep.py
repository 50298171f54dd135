#!/usr/bin/env python3
"""Data preparation for scripts/figures.gp (called by scripts/figures.sh).

Usage: figures_prep.py TMPDIR SNAPOFF SERIES_SWEEP SWEEP_DIR...
Each SWEEP_DIR holds sweep.csv, static.json and vp_*.json of scripts/sweep.sh;
its E1 is read from the vp_*.json summaries. Writes to TMPDIR:
  sim_<i>.dat    vp  Fp/Fp0-1  v_at_max  w_at_max  d_max  W  sigma_c*w/Fp0-1
  th_<i>.dat     v   Fp_ratio-1   (Persson-Brener, snapoff -mode theory, default q0)
  series_<j>.dat d   F            (time series of SERIES_SWEEP, thinned)
  vars.gp        gnuplot variables: nsim, E1_<i>, nser, vp_<j>
"""
import glob, json, math, os, subprocess, sys

tmp, snapoff, series_dir = sys.argv[1:4]
sweeps = sys.argv[4:]
gp = []
for i, d in enumerate(sweeps):
    fp0 = json.load(open(os.path.join(d, "static.json")))["Fp"]
    E1 = None
    for f in glob.glob(os.path.join(d, "vp_*.json")):
        E1 = json.load(open(f)).get("E1")
        break
    rows = []
    with open(os.path.join(d, "sweep.csv")) as fh:
        hdr = None
        for line in fh:
            if line.startswith("#"):
                continue
            if hdr is None:
                hdr = line.strip().split(",")
                continue
            r = dict(zip(hdr, line.strip().split(",")))
            if r["status"] != "separated":
                continue
            rows.append(r)
    with open(os.path.join(tmp, "sim_%d.dat" % i), "w") as out:
        for r in rows:
            out.write("%s %.8g %s %s %s %s %.8g\n" % (
                r["vp"], float(r["Fp_over_Fp0"]) - 1, r["v_at_max"], r["w_at_max"],
                r["d_max"], r["W"], float(r["sigma_c_w"]) / fp0 - 1))
    vs = [10 ** (-5 + k * 10.0 / 199) for k in range(200)]
    th = os.path.join(tmp, "th_%d.json" % i)
    subprocess.run([snapoff, "-mode", "theory", "-E1", str(E1), "-theory_v",
                    ",".join("%.6g" % v for v in vs), "-summary", th, "-quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    t = json.load(open(th))
    with open(os.path.join(tmp, "th_%d.dat" % i), "w") as out:
        for v, r in zip(t["v"], t["Fp_ratio"]):
            out.write("%.8g %.8g\n" % (v, r - 1))
    gp.append("E1_%d = %g" % (i, E1))
gp.insert(0, "nsim = %d" % len(sweeps))

ser = sorted(glob.glob(os.path.join(series_dir, "vp_*.csv")),
             key=lambda f: float(os.path.basename(f)[3:-4]))
for j, f in enumerate(ser):
    vp = float(os.path.basename(f)[3:-4])
    data = []
    with open(f) as fh:
        hdr = None
        for line in fh:
            if line.startswith("#"):
                continue
            if hdr is None:
                hdr = line.strip().split(",")
                id_, iF = hdr.index("d"), hdr.index("F")
                continue
            c = line.split(",")
            data.append((float(c[id_]), float(c[iF])))
    # thin to ~4000 rows, keeping every row where F changes fast (the snap)
    keep, last = [], None
    dmax = max(x[0] for x in data) or 1.0
    fmax = max(abs(x[1]) for x in data) or 1.0
    for p in data:
        if last is None or abs(p[0] - last[0]) > dmax / 4000 or abs(p[1] - last[1]) > fmax / 400:
            keep.append(p)
            last = p
    keep.append(data[-1])
    with open(os.path.join(tmp, "series_%d.dat" % j), "w") as out:
        for p in keep:
            out.write("%.8g %.8g\n" % p)
    gp.append("vp_%d = %g" % (j, vp))
gp.append("nser = %d" % len(ser))
sj = glob.glob(os.path.join(series_dir, "vp_*.json"))
gp.append("E1_ser = %g" % (json.load(open(sj[0]))["E1"] if sj else 0))
open(os.path.join(tmp, "vars.gp"), "w").write("\n".join(gp) + "\n")
