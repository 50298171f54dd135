#!/usr/bin/env bash
# Energy balance of the pull-off (spec section 6): along any solution of the
# continuous model
#   W = int F dd = (E_el - E_el(0)) + (E_int - E_int(0)) + E_diss
# exactly (E_el the stored elastic energy of the rheology, E_int = dx sum V(g),
# E_diss the dissipation of the rheology's dashpots and of the regularisation
# dashpot eta), so the residual measures only the time-integration and
# quadrature error. Checked for both forms of the standard solid, -rheology
# sls_maxwell and sls_kelvin:
#  1. summary: |energy_balance_rel| <= 5e-7 (measured 1.87e-8 maxwell, -2.2e-9
#     kelvin at -ida_rtol 1e-9, session 9: the tolerance is ~30x the larger;
#     was 1e-3);
#  2. CSV (-pull_output_dd 0.01): the balance at every row within 1e-6 W
#     (measured worst 4.7e-8 W maxwell, 6.6e-8 W kelvin; was 1e-3 W), the
#     energy columns present, E_int = 0 and F = 0 in the last row;
#  3. the two forms store and dissipate the same energies (they are the same
#     E(omega)): E_el_final and E_diss agree to 1e-6 relative (measured
#     6.3e-8 and 3.6e-8; was 1e-5);
#  4. snapshots (-pull_snapshots): PREFIX_{t0,tmax,rup}.csv exist with N rows;
#     at t = 0 (relaxed equilibrium) sigma_el = sigma_int to 1e-9 sigma_c and
#     dx sum sigma_int = F = 0; at t_max and t_rup dx sum sigma_int = Fp, F_rup.
# Cheap scene, as tests/integration/pull_forms.sh: dx = 1/512 (N = 2048),
# -gc_lattice_rule, E1/E0 = 100, vp = 0.1, -ida_rtol 1e-9: about 5 s per run.
# Usage: pull_energy.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
args=(-mode pull -dx 0.001953125 -gc_lattice_rule -E1 100 -vp 0.1 -ida_rtol 1e-9 -quiet -pull_output_dd 0.01)
"$exe" "${args[@]}" -rheology sls_maxwell -summary M.json -output M.csv -pull_snapshots snapM
"$exe" "${args[@]}" -rheology sls_kelvin -summary K.json -output K.csv
python3 - <<'PY'
import csv, json, sys
fail = 0
def check(ok, msg):
    global fail
    print(("ok   " if ok else "FAIL ") + msg)
    fail |= not ok
def table(path):
    rows = [r for r in csv.reader(l for l in open(path) if not l.startswith("#"))]
    col = {n: i for i, n in enumerate(rows[0])}
    return col, [[float(x) for x in r] for r in rows[1:]]
S = {}
for f in ("M", "K"):
    s = S[f] = json.load(open(f + ".json"))
    check(s["status"] == "separated", f"{f}: status {s['status']}")
    W, bal = s["W"], s["energy_balance_rel"]
    lhs = s["E_el_final"] - s["E_el_0"] + s["E_int_final"] - s["E_int_0"] + s["E_diss"]
    check(abs(bal) <= 5e-7 and abs(W - lhs) <= 5e-7 * abs(W),
          f"{f} ({s['rheology']}): W = {W:.10g}, dE_el + dE_int + E_diss = {lhs:.10g}, energy_balance_rel = {bal:.3g} (tol 5e-7)")
    check(s["E_int_final"] == 0.0 and s["E_diss"] > 0 and s["E_diss_reg"] >= 0 and s["E_el_0"] > 0 and s["E_int_0"] < 0,
          f"{f}: E_int_final = 0, E_diss = {s['E_diss']:.6g} > 0, E_el_0 = {s['E_el_0']:.6g} > 0, E_int_0 = {s['E_int_0']:.6g} < 0")
    col, data = table(f + ".csv")
    need = ["E_el", "E_int", "E_diss", "W"]
    check(all(k in col for k in need), f"{f}.csv has the columns {need}")
    e0, i0 = data[0][col["E_el"]], data[0][col["E_int"]]
    worst = max(abs(r[col["W"]] - (r[col["E_el"]] - e0 + r[col["E_int"]] - i0 + r[col["E_diss"]])) for r in data)
    check(worst <= 1e-6 * W, f"{f}.csv: balance at every one of {len(data)} rows, worst {worst:.3g} = {worst / W:.3g} W (tol 1e-6 W)")
    check(data[-1][col["F"]] == 0.0 and data[-1][col["E_int"]] == 0.0, f"{f}.csv: last row F = 0, E_int = 0")
m, k = S["M"], S["K"]
for key in ("E_el_final", "E_diss", "E_el_0", "E_int_0"):
    x, y = m[key], k[key]
    rel = abs(x - y) / max(abs(x), abs(y))
    check(rel <= 1e-6, f"{key}: maxwell {x:.10g}, kelvin {y:.10g}, rel. diff {rel:.3g} (tol 1e-6)")
sc = 3.141592653589793 * m["dgamma"] / (2 * m["gc"])  # sigma_c
for snap, Fwant in (("t0", 0.0), ("tmax", m["Fp"]), ("rup", m["F_rup"])):
    try:
        col, data = table(f"snapM_{snap}.csv")
    except OSError as e:
        check(False, f"snapshot {snap}: {e}")
        continue
    names = ["x", "u", "g", "sigma_int", "sigma_el", "sigma_el_inst", "sigma_ve"]
    check(list(col) == names and len(data) == m["N"], f"snapM_{snap}.csv: columns {list(col)}, {len(data)} rows (N = {m['N']})")
    F = sum(r[col["sigma_int"]] for r in data) * m["dx"]
    if Fwant is not None:
        check(abs(F - Fwant) <= 1e-9 * max(1.0, abs(Fwant)) + 1e-12, f"snapM_{snap}.csv: dx sum sigma_int = {F:.10g} (expected {Fwant:.10g})")
    if snap == "t0":
        dev = max(abs(r[col["sigma_el"]] - r[col["sigma_int"]]) for r in data)
        check(dev <= 1e-9 * sc, f"snapM_t0.csv: relaxed equilibrium, max |sigma_el - sigma_int| = {dev:.3g} (tol 1e-9 sigma_c)")
sys.exit(1 if fail else 0)
PY
