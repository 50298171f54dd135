#!/usr/bin/env bash
# The fast-pull limit of the cohesive bound (spec section 7: "F <= sigma_c w at
# t_max"; spec section 8: "F_p approaches sigma_c w" at large v_p, R0 = 1).
#
# Second method (analytic limit, no dynamics): for v_p -> infinity the pull
# takes ~gc/v_p << tau_R, so the internal variables stay frozen at the relaxed
# state and the solid answers with E1 only; for E1/E0 -> infinity it does not
# deform at all. The gap is then g(x) = g0(x) + s, g0 the relaxed force-free
# gap (the t = 0 snapshot), s the pulled distance, and the force is
# F(s) = dx sum V'(g0 + s): its maximum F_rigid over s, and the crack-tip
# width w_rigid (outermost g = gc/2) at that s, are computed here from the
# snapshot with the spec's cohesive law, independently of the integrator.
#
# Checks (R0 = 1, dx = 1/1024, the scene file):
#  1. E1/E0 = 1000, v_p = 100: F_p within 1 % of F_rigid (measured -0.44 %;
#     the residual is the finite instantaneous compliance, O(E0/E1)).
#  2. E1/E0 = 100 deviates more (measured -6.3 %) and 1000 is at least 5x
#     closer: the simulation converges to the limit as E1 grows.
#  3. The ratio F_p/(sigma_c w) at E1/E0 = 1000, v_p = 100 is within 3 % of the
#     rigid limit's F_rigid/(sigma_c w_rigid) (measured 1.451 vs 1.427), and
#     that limit is > 1.3: with w between the g = gc/2 crack tips the spec's
#     "bound" is exceeded by ~40 % in the very regime it is meant for, because
#     the tails gc/2 < g < gc outside the tips carry about a third of the force
#     (docs/validation.md section 5). The rigorous bound sigma_c w_attr is
#     checked in pull_monotone.sh.
# Cost: about 15 s.
# Usage: pull_cohesive_limit.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
for E1 in 100 1000; do
  "$exe" -options_file "$src/options/cylinder-R1.opts" -mode pull -vp 100 -E1 $E1 -static_state ff.bin -quiet \
    -pull_snapshots "snap_$E1" -summary "pull_$E1.json"
done
python3 - <<'PY'
import json, math
dg, gc, dx = 0.01, 0.0175156, 1.0 / 1024      # options/cylinder-R1.opts
sc = math.pi * dg / (2 * gc)                    # sigma_c, spec section 1
def Vp(g):                                      # V'(g), spec section 4 ("/4" branch)
    if g < 0: return dg * (math.pi / gc) ** 2 * g / 2
    if g < gc: return sc * math.sin(math.pi * g / gc)
    return 0.0
def load(f):
    rows = [l.strip().split(",") for l in open(f) if not l.startswith("#")]
    h = rows[0]
    return [float(r[h.index("x")]) for r in rows[1:]], [float(r[h.index("g")]) for r in rows[1:]]
x, g0 = load("snap_1000_t0.csv")
F = lambda s: dx * sum(Vp(g + s) for g in g0)
def width(s):                                   # outermost g = gc/2 crossings, linear interpolation
    gs = [g + s for g in g0]
    idx = [i for i, g in enumerate(gs) if g < gc / 2]
    i, j = idx[0], idx[-1]
    xl = x[i - 1] + (x[i] - x[i - 1]) * (gc / 2 - gs[i - 1]) / (gs[i] - gs[i - 1])
    xr = x[j] + (x[j + 1] - x[j]) * (gc / 2 - gs[j]) / (gs[j + 1] - gs[j])
    return xr - xl
# coarse scan of s in [0, gc], then golden section around the best point
ss = [k * gc / 100 for k in range(101)]
k = max(range(101), key=lambda k: F(ss[k]))
a, b = ss[max(k - 1, 0)], ss[min(k + 1, 100)]
r = (math.sqrt(5) - 1) / 2
for _ in range(40):
    c, d = b - r * (b - a), a + r * (b - a)
    if F(c) > F(d): b = d
    else: a = c
s = 0.5 * (a + b)
Fr, wr = F(s), width(s)
ratio_r = Fr / (sc * wr)
print(f"rigid frozen limit from the t = 0 gap: F_rigid = {Fr:.6f} at s = {s / gc:.4f} gc, w_rigid = {wr:.6f}, F/(sigma_c w) = {ratio_r:.4f}")
fail = 0
def check(ok, what):
    global fail
    fail |= not ok
    print(("ok   " if ok else "FAIL ") + what)
p = {E: json.load(open(f"pull_{E}.json")) for E in (100, 1000)}
for E in (100, 1000):
    check(p[E]["status"] == "separated", f"E1/E0 = {E}, v_p = 100: separated")
dev = {E: p[E]["Fp"] / Fr - 1 for E in (100, 1000)}
check(abs(dev[1000]) < 0.01, f"E1/E0 = 1000: F_p = {p[1000]['Fp']:.6f}, {100 * dev[1000]:+.3f} % from F_rigid (tol 1 %)")
check(abs(dev[100]) > 5 * abs(dev[1000]), f"E1/E0 = 100: {100 * dev[100]:+.3f} %, at least 5x farther than 1000 (converges as E1 grows)")
ratio = p[1000]["Fp"] / p[1000]["sigma_c_w_at_max"]
check(abs(ratio / ratio_r - 1) < 0.03, f"F_p/(sigma_c w) = {ratio:.4f} at E1/E0 = 1000 vs rigid limit {ratio_r:.4f} (tol 3 %)")
check(ratio_r > 1.3, f"rigid-limit F/(sigma_c w) = {ratio_r:.4f} > 1.3: sigma_c w (w between the gc/2 tips) is not an upper bound")
raise SystemExit(1 if fail else 0)
PY
