#!/usr/bin/env python3
"""Data preparation for scripts/figures.gp (called by scripts/figures.sh).

Usage: figures_prep.py TMPDIR SNAPOFF SWEEPROOT [S3CSV ...]

SWEEPROOT holds the sweeps of scripts/sweep.sh, one folder per scene named
R<R0>-E<E1> (sweep.csv, static.json, vp_*.json, kept series vp_<vp>.csv,
snapshots vp_<vp>_snap_{t0,tmax,rup}.csv). Missing sweeps are skipped and
listed (stderr and the figure titles). S3CSV: time-series CSVs (-output of
-mode pull) for fig. S3; default: the kept series of R64-E100, else of
R8-E100 (a stand-in, labelled as such), else of R1-E100.

Writes to TMPDIR (all plain columns for gnuplot):
  b_sim_<i>.dat  fig2b, R0 = 1 at E1/E0 = E1b_<i>:
                 vp  Fp/Fp0-1  v_at_max  w_at_max  d_max  W  sigma_c*w/Fp0-1  G/G0
                 (G/G0 = (Fp/Fp0)^(3/2), the inversion of F_p ratio = (G/G0)^(2/3))
  b_th_<i>.dat   v  PB Fp_ratio-1  PB G/G0  (snapoff -mode theory -E1 E1b_<i>, default q0)
  a_sim_<i>.dat  fig2a, E1/E0 = 100 at R0 = R0a_<i>: columns as b_sim
  a_th.dat       Persson-Brener at E1/E0 = 100 (same for every R0: q0 is a length)
  series_<j>.dat fig3c: d  F   (kept series of R1-E100, thinned)
  c1_<p>_<k>.dat fig1c panel p (one per R0 with snapshots), curve k:
                 X = (x - x_lc) q_c(v)/q0   sigma_int/sigma_c   sigma_el/sigma_c
                 (snapshot at t_max of v_p in FIG1C_VP, or else of up to 4 other
                 v_p <= 1 with snapshots; x_lc = left g = g_c/2
                 crossing of that snapshot, x up to the contact centre;
                 k = 0 is t = 0, the force-free static state, v = 0)
  s3_<k>.dat     figS3: d  w  F   (one file per series)
  s3_W.dat       figS3(c): vp  W  of the sweep of the S3 series' R0 (if any)
  vars.gp        gnuplot variables (counts, labels, what is missing)
"""
import glob, json, math, os, re, subprocess, sys

tmp, snapoff, root = sys.argv[1:4]
s3_given = sys.argv[4:]
gp = []          # lines of vars.gp
notes = []       # what is missing (stderr)
FIG1C_VP = [0.001, 0.01, 0.1, 1.0]   # pulls whose t_max snapshot fig1c shows


def q(s):
    """gnuplot string literal"""
    return '"' + s.replace('\\', '\\\\').replace('"', '\\"') + '"'


def read_csv(path):
    """(header list, rows as lists of strings); skips '#' lines"""
    hdr, rows = None, []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#") or not line.strip():
                continue
            c = line.strip().split(",")
            if hdr is None:
                hdr = c
            else:
                rows.append(c)
    return hdr, rows


def sweep_dir(R0, E1):
    d = os.path.join(root, "R%g-E%g" % (R0, E1))
    if os.path.isfile(os.path.join(d, "sweep.csv")) and os.path.isfile(os.path.join(d, "static.json")):
        return d
    return None


def scene_dir(R0, E1):
    """folder of a sweep with at least one summary (static.json not needed)"""
    d = os.path.join(root, "R%g-E%g" % (R0, E1))
    return d if glob.glob(os.path.join(d, "vp_*.json")) else None


def theory(E1, vs, name):
    th = os.path.join(tmp, name + ".json")
    subprocess.run([snapoff, "-mode", "theory", "-E1", "%g" % E1, "-theory_v",
                    ",".join("%.6g" % v for v in vs), "-summary", th, "-quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    return json.load(open(th))


def pb_curve(E1, name):
    vs = [10 ** (-5 + k * 10.0 / 199) for k in range(200)]   # 1e-5 ... 1e5
    t = theory(E1, vs, name)
    with open(os.path.join(tmp, name + ".dat"), "w") as out:
        for v, r, g in zip(t["v"], t["Fp_ratio"], t["G_over_G0"]):
            out.write("%.8g %.8g %.8g\n" % (v, r - 1, g))


def sim_table(d, name):
    """writes NAME.dat from sweep d; returns (#points, #not separated)"""
    fp0 = json.load(open(os.path.join(d, "static.json")))["Fp"]
    hdr, rows = read_csv(os.path.join(d, "sweep.csv"))
    n = bad = 0
    with open(os.path.join(tmp, name + ".dat"), "w") as out:
        for c in rows:
            r = dict(zip(hdr, c))
            if r["status"] != "separated":
                bad += 1
                continue
            ratio = float(r["Fp_over_Fp0"])
            out.write("%s %.8g %s %s %s %s %.8g %.8g\n" % (
                r["vp"], ratio - 1, r["v_at_max"], r["w_at_max"], r["d_max"], r["W"],
                float(r["sigma_c_w"]) / fp0 - 1, ratio ** 1.5))
            n += 1
    return n, bad


def series_files(d):
    """kept series vp_<vp>.csv of sweep d (not the snapshots), sorted by v_p"""
    out = []
    for f in glob.glob(os.path.join(d, "vp_*.csv")):
        m = re.match(r"vp_([0-9.eE+-]+)\.csv$", os.path.basename(f))
        if m:
            out.append((float(m.group(1)), f))
    return sorted(out)


def read_series(path, cols):
    hdr, rows = read_csv(path)
    idx = [hdr.index(c) for c in cols]
    return [tuple(float(r[i]) for i in idx) for r in rows]


def thin(data, n=4000):
    """keep ~n rows evenly in d (column 0) plus every row where a later column
    changes fast (the snap)"""
    if not data:
        return data
    span = [max(abs(p[k]) for p in data) or 1.0 for k in range(len(data[0]))]
    keep, last = [], None
    for p in data:
        if last is None or abs(p[0] - last[0]) > span[0] / n or \
           any(abs(p[k] - last[k]) > span[k] / 400 for k in range(1, len(p))):
            keep.append(p)
            last = p
    if keep[-1] is not data[-1]:
        keep.append(data[-1])
    return keep


# ---------------------------------------------------------------- fig 2b, 3d, dmax
nb = 0
for E1 in (10, 100, 1000):
    d = sweep_dir(1, E1)
    if d is None:
        notes.append("R1-E%g" % E1)
        continue
    n, bad = sim_table(d, "b_sim_%d" % nb)
    pb_curve(E1, "b_th_%d" % nb)
    gp.append("E1b_%d = %g" % (nb, E1))
    print("figures_prep: R0 = 1, E1/E0 = %g: %d points%s" % (E1, n, " (%d not separated, left out)" % bad if bad else ""),
          file=sys.stderr)
    nb += 1
gp.append("nb = %d" % nb)
gp.append("missing_b = %s" % q(", ".join(n for n in notes)))

# ---------------------------------------------------------------- fig 2a
na, miss_a = 0, []
for R0 in (1, 8, 64):
    d = sweep_dir(R0, 100)
    if d is None:
        part = scene_dir(R0, 100) is not None
        miss_a.append("R_0 = %g%s" % (R0, " (no static.json yet)" if part else ""))
        notes.append("R%g-E100%s" % (R0, " (points exist, but no static.json: no F_p(0))" if part else ""))
        continue
    n, bad = sim_table(d, "a_sim_%d" % na)
    gp.append("R0a_%d = %g" % (na, R0))
    if R0 != 1:   # R0 = 1 was reported above
        print("figures_prep: R0 = %g, E1/E0 = 100: %d points%s" % (R0, n, " (%d not separated, left out)" % bad if bad else ""),
              file=sys.stderr)
    na += 1
pb_curve(100, "a_th")
gp.append("na = %d" % na)
gp.append("missing_a = %s" % q(", ".join(miss_a)))

# ---------------------------------------------------------------- fig 3c
d1 = sweep_dir(1, 100)
ser = series_files(d1) if d1 else []
for j, (vp, f) in enumerate(ser):
    data = thin(read_series(f, ("d", "F")))
    with open(os.path.join(tmp, "series_%d.dat" % j), "w") as out:
        for p in data:
            out.write("%.8g %.8g\n" % p)
    gp.append("vp_%d = %g" % (j, vp))
gp.append("nser = %d" % len(ser))
gp.append("E1_ser = 100")

# ---------------------------------------------------------------- fig 1c
def snapshot(path):
    hdr, rows = read_csv(path)
    ix, ig, isi, ise = (hdr.index(c) for c in ("x", "g", "sigma_int", "sigma_el"))
    return [(float(r[ix]), float(r[ig]), float(r[isi]), float(r[ise])) for r in rows]


def left_tip(snap, gc):
    """x of the leftmost g = gc/2 crossing (linear interpolation), spec section 6"""
    for i in range(1, len(snap)):
        g0, g1 = snap[i - 1][1], snap[i][1]
        if g0 >= gc / 2 > g1:
            return snap[i - 1][0] + (gc / 2 - g0) / (g1 - g0) * (snap[i][0] - snap[i - 1][0])
    return None


np1c = 0     # panels: one per R0 (E1/E0 = 100) with t_max snapshots
for R0 in (1, 8, 64):   # the paper's fig. 1 is R0 = 64
    d = scene_dir(R0, 100)
    if d is None:
        continue
    avail = []   # (v_p, snapshot path, summary) of every finished point with snapshots, v_p <= 1
    for f in glob.glob(os.path.join(d, "vp_*_snap_tmax.csv")):
        m = re.match(r"vp_([0-9.eE+-]+)_snap_tmax\.csv$", os.path.basename(f))
        js = os.path.join(d, "vp_%s.json" % m.group(1)) if m else ""
        if m and float(m.group(1)) <= 1 and os.path.isfile(js):
            avail.append((float(m.group(1)), f, json.load(open(js))))
    avail.sort(key=lambda x: x[0])
    picks = [a for a in avail if any(abs(a[0] / v - 1) < 1e-6 for v in FIG1C_VP)]
    if len(picks) < 3 and len(avail) > len(picks):
        # other v_p than FIG1C_VP (e.g. a custom R0 = 64 list): up to 4, spread
        picks = avail if len(avail) <= 4 else [avail[round(i * (len(avail) - 1) / 3)] for i in range(4)]
    if not picks:
        continue
    p = np1c
    s0 = picks[0][2]
    gc, sc = s0["gc"], math.pi * s0["dgamma"] / (2 * s0["gc"])
    vs = [x[2]["v_at_max"] for x in picks]
    t = theory(100, vs, "c1_th_%d" % p)
    entries = [(0.0, 0.0, 1.0, os.path.join(d, "vp_%g_snap_t0.csv" % picks[0][0]), None)]
    for (vp, f, js), v, qr in zip(picks, vs, t["qc_over_q0"]):
        entries.append((vp, v, qr, f, js))
    for k, (vp, v, qr, f, js) in enumerate(entries):
        snap = snapshot(f)
        xl = left_tip(snap, gc)
        if js is not None and abs(xl - js["x_lc_at_max"]) > 2 * js["dx"]:
            print("figures_prep: warning: %s: x_lc %.6g from the snapshot, %.6g in the summary"
                  % (f, xl, js["x_lc_at_max"]), file=sys.stderr)
        # up to the contact centre (midpoint of the crack tips; x = 0 at t = 0)
        xc = 0.0 if js is None else 0.5 * (js["x_lc_at_max"] + js["x_rc_at_max"])
        with open(os.path.join(tmp, "c1_%d_%d.dat" % (p, k)), "w") as out:
            for x, g, si, se in snap:
                X = (x - xl) * qr
                if -0.06 <= X <= 0.16 and x <= xc:
                    out.write("%.8g %.8g %.8g\n" % (X, si / sc, se / sc))
        gp.append("c1v_%d_%d = %.3g" % (p, k, v))
        gp.append("c1vp_%d_%d = %g" % (p, k, vp))
        gp.append("c1q_%d_%d = %.3g" % (p, k, qr))
    gp.append("c1n_%d = %d" % (p, len(entries)))
    gp.append("c1R0_%d = %g" % (p, R0))
    np1c += 1
if np1c == 0:
    notes.append("fig1c: no t_max snapshots (vp_<vp>_snap_tmax.csv) in R1/R8/R64-E100")
gp.append("np1c = %d" % np1c)

# ---------------------------------------------------------------- fig S3
def csv_R0(path):
    """R0 of a series CSV: its summary (same name .json), else the command line"""
    js = path[:-4] + ".json"
    if os.path.isfile(js):
        try:
            return json.load(open(js))["R0"], json.load(open(js)).get("vp")
        except Exception:
            pass
    cmd = ""
    with open(path) as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            if line.startswith("# command:"):
                cmd = line
    R0 = vp = None
    m = re.search(r"-options_file\s+(\S+)", cmd)
    if m and os.path.isfile(m.group(1)):
        for line in open(m.group(1)):
            mm = re.match(r"\s*-R0\s+(\S+)", line)
            if mm:
                R0 = float(mm.group(1))
    for key in ("R0", "vp"):
        ms = re.findall(r"\s-%s\s+(\S+)" % key, cmd)
        if ms:
            if key == "R0":
                R0 = float(ms[-1])
            else:
                vp = float(ms[-1])
    return R0, vp


s3 = []     # (R0, vp, path)
standin = ""
if s3_given:
    for f in s3_given:
        R0, vp = csv_R0(f)
        s3.append((R0, vp, f))
else:
    for R0 in (64, 8, 1):
        d = scene_dir(R0, 100)
        ser = [(vp, f) for vp, f in series_files(d)] if d else []
        ser = [(vp, f) for vp, f in ser if os.path.isfile(f[:-4] + ".json")
               and json.load(open(f[:-4] + ".json")).get("status") == "separated"]
        if ser:
            s3 = [(R0, vp, f) for vp, f in ser]
            if R0 != 64:
                standin = "STAND-IN for the paper's R_0 = 64, not run yet"
                notes.append("figS3: no R0 = 64 series, R0 = %g used as a stand-in" % R0)
            break
s3 = [x for x in s3 if x[1] is not None]
s3.sort(key=lambda x: x[1])
# at most 6 curves: spread over the v_p range
if len(s3) > 6:
    idx = sorted({round(i * (len(s3) - 1) / 5) for i in range(6)})
    s3 = [s3[i] for i in idx]
for k, (R0, vp, f) in enumerate(s3):
    data = thin(read_series(f, ("d", "w", "F")))
    with open(os.path.join(tmp, "s3_%d.dat" % k), "w") as out:
        for p in data:
            out.write("%.8g %.8g %.8g\n" % p)
    gp.append("s3vp_%d = %g" % (k, vp))
R0s = sorted({x[0] for x in s3 if x[0] is not None})
gp.append("ns3 = %d" % len(s3))
gp.append("s3_R0 = %s" % q(",".join("%g" % r for r in R0s) if R0s else "?"))
gp.append("s3_standin = %s" % q(standin))
nW = 0
if len(R0s) == 1:
    d = scene_dir(R0s[0], 100)
    if d:
        Ws = []
        for f in glob.glob(os.path.join(d, "vp_*.json")):
            try:
                js = json.load(open(f))
            except Exception:
                continue
            if js.get("status") == "separated":
                Ws.append((js["vp"], js["W"]))
        with open(os.path.join(tmp, "s3_W.dat"), "w") as out:
            for vp, W in sorted(Ws):
                out.write("%.8g %.8g\n" % (vp, W))
                nW += 1
gp.append("ns3W = %d" % nW)

open(os.path.join(tmp, "vars.gp"), "w").write("\n".join(gp) + "\n")
for n in notes:
    print("figures_prep: missing: %s" % n, file=sys.stderr)

# ---------------------------------------------------------------- tables.md
# Markdown tables of every sweep (docs/sweeps.md quotes them): the sweep
# values, Persson-Brener at the simulated crack-tip speed (default q0), and
# a q0 fitted to the slow points (F_p/F_p(0) < 1.15, linear response).
md = []
for R0, E1 in ((1, 100), (1, 1000), (1, 10), (8, 100), (64, 100)):
    d = sweep_dir(R0, E1)
    if d is None:
        md.append("### R0 = %g, E1/E0 = %g: %s\n" % (R0, E1, "points exist, but no static.json (F_p(0)) yet"
                  if scene_dir(R0, E1) else "not run"))
        continue
    st = json.load(open(os.path.join(d, "static.json")))
    fp0 = st["Fp"]
    hdr, rows = read_csv(os.path.join(d, "sweep.csv"))
    rows = [dict(zip(hdr, c)) for c in rows]
    ok = [r for r in rows if r["status"] == "separated"]
    if not ok:
        md.append("### R0 = %g, E1/E0 = %g: no finished point\n" % (R0, E1))
        continue
    sc = math.pi * st["dgamma"] / (2 * st["gc"])
    t = theory(E1, [float(r["v_at_max"]) for r in ok], "tab_R%g_E%g" % (R0, E1))
    slow = [r for r in ok if float(r["Fp_over_Fp0"]) < 1.15]   # linear response
    fit = None
    if len(slow) >= 1:   # one point determines q0 (no redundancy); the line below says how many
        fj = os.path.join(tmp, "fit_R%g_E%g.json" % (R0, E1))
        try:
            subprocess.run([snapoff, "-mode", "theory", "-E1", "%g" % E1,
                            "-theory_fit_v", ",".join(r["v_at_max"] for r in slow),
                            "-theory_fit_Fp_ratio", ",".join(r["Fp_over_Fp0"] for r in slow),
                            "-theory_v", "1", "-summary", fj, "-quiet"],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            fit = json.load(open(fj))
        except Exception:
            fit = None
    md.append("### R0 = %g, E1/E0 = %g (%d points%s)\n" % (R0, E1, len(ok),
              ", %d not separated: %s" % (len(rows) - len(ok), ", ".join(r["vp"] for r in rows if r["status"] != "separated"))
              if len(rows) > len(ok) else ""))
    md.append("F_p(0) = %.6f (static saw-tooth average; continuum %.6f, %+.3f %%)\n"
              % (fp0, st["Fp_theory"], 100 * (fp0 / st["Fp_theory"] - 1)))
    md.append("| v_p | F_p | F_p/F_p(0) | v at F_p | w at F_p | d_max | W | σ_c w/F_p | PB F_p/F_p(0) | sim/PB − 1 | G/G0 | steps | CPU [s] |")
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    devs = []
    for r, pb in zip(ok, t["Fp_ratio"]):
        ratio = float(r["Fp_over_Fp0"])
        dev = ratio / pb - 1
        devs.append((float(r["v_at_max"]), dev, r["vp"]))
        md.append("| %s | %.4f | %.4f | %.3g | %.4f | %.4f | %.5f | %.3f | %.4f | %+.1f %% | %.2f | %s | %s |" % (
            r["vp"], float(r["Fp"]), ratio, float(r["v_at_max"]), float(r["w_at_max"]), float(r["d_max"]),
            float(r["W"]), sc * float(r["w_at_max"]) / float(r["Fp"]), pb, 100 * dev, ratio ** 1.5,
            r["steps"], r.get("cpu_s", "") or "–"))
    md.append("")
    W = [(float(r["W"]), r["vp"]) for r in ok]
    wmax = max(W)
    fps = [float(r["Fp"]) for r in ok]
    mono = all(b > a for a, b in zip(fps, fps[1:]))
    mid = [x for x in devs if x[0] <= 1.0]
    lines = [
        "W maximal at v_p = %s (W = %.5f); W = %.5f at v_p = %s, %.5f at v_p = %s; static W = %s"
        % (wmax[1], wmax[0], W[0][0], W[0][1], W[-1][0], W[-1][1],
           # a static run started near the maximum (-static_start near_max) has no W_static
           "%.5f" % st["W_static"] if "W_static" in st else "not computed (static run started near the maximum)"),
        "F_p increases monotonically with v_p: %s" % ("yes" if mono else "NO"),
        "largest v_p = %s: F_p/F_p(0) = %.4f, G/G0 = (F_p/F_p(0))^(3/2) = %.2f = %.3f E1/E0 (PB plateaus: G/G0 = E1/E0 = %g, F_p/F_p(0) = (E1/E0)^(2/3) = %.3f)"
        % (ok[-1]["vp"], float(ok[-1]["Fp_over_Fp0"]), float(ok[-1]["Fp_over_Fp0"]) ** 1.5,
           float(ok[-1]["Fp_over_Fp0"]) ** 1.5 / E1, E1, E1 ** (2.0 / 3)),
        "sim/PB − 1 at the slowest point (v = %.3g): %+.2f %%" % (devs[0][0], 100 * devs[0][1]),
    ]
    if mid:
        m = max(mid, key=lambda x: abs(x[1]))
        lines.append("largest |sim/PB − 1| for v ≤ 1: %+.1f %% at v = %.3g (v_p = %s)" % (100 * m[1], m[0], m[2]))
    m = max(devs, key=lambda x: abs(x[1]))
    lines.append("largest |sim/PB − 1| overall: %+.1f %% at v = %.3g (v_p = %s)" % (100 * m[1], m[0], m[2]))
    if fit:
        lines.append("q0 fitted to the %d points with F_p/F_p(0) < 1.15 (v = %s): q0 = %.1f, a0 = 2π/q0 = %.4f (π/q0 = %.4f)"
                     % (len(slow), ", ".join("%.3g" % float(r["v_at_max"]) for r in slow), fit["q0"], fit["a0_2pi"], fit["a0_pi"]))
    md.extend("- " + x for x in lines)
    md.append("")
open(os.path.join(tmp, "tables.md"), "w").write("\n".join(md) + "\n")
