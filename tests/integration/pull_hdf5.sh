#!/usr/bin/env bash
# HDF5 snapshots and their XDMF index (issue 14 item 4; docs/observers.md,
# "HDF5 snapshots"): the round trip. Pulls with -pull_snapshots snap
# -pull_snapshots_format csv,hdf5 -pull_snapshot_every N, then snap.h5 is read
# back by tests/tools/snapoff_h5check (PetscViewerHDF5 + VecLoad, on 1 and 2
# ranks) and compared against what the run wrote by other routes:
#  1. snap.xmf is well-formed XML (xml.etree): a Temporal collection of
#     Uniform 2DCoRectMesh grids (1 x N on the line, n x n in 2-D) in time
#     order, one per snapshot, whose HDF DataItems name datasets that exist
#     in snap.h5 (checked one by one) with the grid's dimensions;
#  2. the snapshots: t0, every N-th accepted step (floor(steps/N) of them,
#     step = N, 2N, ...), tmax, rup; per snapshot the gap read back equals
#     h + z - u recomputed from the u, h and z read back (exact but for
#     rounding: <= 1e-13), and the F attribute is dA sum sigma_int of the
#     field read back (<= 1e-12 F_p: summation order);
#  3. against the CSV of the same run: a step snapshot's t, d, z, F equal
#     the -output row at that time (F to 1e-12 F_p; a second route to the
#     same number: the row's F is the observers' sum at the step's end);
#     the t0, tmax and rup fields u, g, sigma_int equal PREFIX_LABEL.csv
#     (printed with 17 digits; 2-D: the cut y = 0) to 1e-14 of max |field|;
#     the tmax and rup attributes equal the summary's t_max, Fp, t_rup, F_rup;
#  4. provenance: version, git hash and command line equal the CSV header's;
#     the scene attributes (N, dim, dx) equal the summary's; as many w_i as
#     the rheology has internal variables (sls_maxwell 1, prony with two arms
#     2, elastic 0) and no w_{m+1}; a failed run (-pull_max_steps) writes
#     the snapshots it reached;
#  5. 1 and 2 ranks (mpiexec -n 2): the same snapshots, attributes and fields
#     to 1e-10 relative (the reproducibility tolerance, docs/robustness.md
#     section 10; measured identical);
#  6. atomic: no temporary left; refused options (-pull_snapshot_every with
#     csv only, an unknown format) touch nothing; SIGTERM during a run that
#     streams snapshots into snap.h5.tmpPID leaves the earlier snap.h5 and
#     snap.xmf byte-identical and the temporary removed.
# Scenes: the cylinder R0 = 1 at dx = 1/256 (N = 1024) and the sphere on
# 64^2 (L = 0.5), FFTW_ESTIMATE; 27 s CPU (user + sys: 11 snapoff and 12
# snapoff_h5check processes, 8 of them started by mpiexec, whose start-up is
# most of it) and 55 s wall at load 6.
# Usage: pull_hdf5.sh SNAPOFF_BINARY SOURCE_DIR SNAPOFF_H5CHECK_BINARY   (MPIEXEC overrides mpiexec)
set -euo pipefail
exe=$1
src=$2
chk=$3
mpiexec=${MPIEXEC:-mpiexec}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
oversub=()
if "$mpiexec" --version 2>&1 | grep -qE 'Open MPI|OpenRTE'; then oversub=(--oversubscribe); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0

line=(-options_file "$src/options/cylinder-R1.opts" -mode pull -dx 0.00390625 -fftw_measure 0 -quiet)
sphere=(-options_file "$src/options/sphere-R1.opts" -mode pull -dx 0.0078125 -fftw_measure 0 -quiet)
snap=(-pull_snapshots snap -pull_snapshots_format csv,hdf5)

mkdir L1 L2 S1 S2 P E
(cd L1 && "$exe" "${line[@]}" "${snap[@]}" -pull_snapshot_every 50 -output A.csv -summary A.json)
(cd L2 && "$mpiexec" -n 2 "${oversub[@]}" "$exe" "${line[@]}" "${snap[@]}" -pull_snapshot_every 50 -output A.csv -summary A.json)
(cd S1 && "$exe" "${sphere[@]}" "${snap[@]}" -pull_snapshot_every 100 -output A.csv -summary A.json)
(cd S2 && "$mpiexec" -n 2 "${oversub[@]}" "$exe" "${sphere[@]}" "${snap[@]}" -pull_snapshot_every 100 -output A.csv -summary A.json)
# hdf5 alone, two internal variables; and none
(cd P && "$exe" "${line[@]}" -rheology prony -prony_E 30,69 -prony_tau 0.003,0.03 -pull_snapshots snap -pull_snapshots_format hdf5 -summary A.json)
# a failed run (stopped by -pull_max_steps) writes what it reached; elastic: no internal variable
rc=0
(cd E && "$exe" "${line[@]}" -rheology elastic -vp 1 -pull_max_steps 300 -pull_snapshots snap -pull_snapshots_format hdf5 -pull_snapshot_every 20 \
  -summary A.json 2> err.txt) || rc=$?
if [[ $rc -eq 1 ]] && grep -q '"status": "failed"' E/A.json; then
  echo "ok   a run stopped by -pull_max_steps 300 exits 1 with status failed (its snapshots are checked below)"
else
  fail=1
  echo "FAIL -pull_max_steps 300: exit $rc (want 1): $(cat E/err.txt)"
fi

# the XDMF index -> the groups and the dataset paths it names; then read back
for d in L1 L2 S1 S2 P E; do
  python3 - "$d" > "$d/refs.txt" <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1] + "/snap.xmf").getroot()
groups, paths = [], set()
for g in root.iter("Grid"):
    if g.get("GridType") == "Uniform":
        groups.append(g.get("Name"))
        for di in g.iter("DataItem"):
            if di.get("Format") == "HDF":
                paths.add(di.text.strip().split(":", 1)[1])
print(" ".join(groups))
print(" ".join(sorted(paths)))
PY
  groups=$(sed -n 1p "$d/refs.txt")
  paths=$(sed -n 2p "$d/refs.txt")
  mkdir -p "$d/cut1" "$d/cut2"
  # shellcheck disable=SC2086
  "$chk" "$d/snap.h5" "$d/cut1" $groups --has $paths > "$d/check1.txt"
  # shellcheck disable=SC2086
  "$mpiexec" -n 2 "${oversub[@]}" "$chk" "$d/snap.h5" "$d/cut2" $groups > "$d/check2.txt"
done

# refusals touch nothing; a kill leaves the earlier pair
mkdir K
cp L1/snap.h5 L1/snap.xmf K/
(cd K && sha256sum snap.h5 snap.xmf > before.sha)
refuse() { # expected-text args...
  local want=$1 rc=0
  shift
  (cd K && "$exe" "${line[@]}" "$@" > out.txt 2> err.txt) || rc=$?
  if [[ $rc -ne 0 && $(wc -l < K/err.txt) -eq 1 ]] && grep -q -- "$want" K/err.txt && (cd K && sha256sum -c --quiet before.sha); then
    echo "ok   refused, nothing touched: $(cat K/err.txt)"
  else
    fail=1
    echo "FAIL refusal ($*): exit $rc, stderr: $(cat K/err.txt)"
  fi
}
refuse "-pull_snapshot_every" -pull_snapshots snap -pull_snapshot_every 5
refuse "-pull_snapshot_every" -pull_snapshot_every 5
refuse "unknown type 'vtk'" -pull_snapshots snap -pull_snapshots_format csv,vtk
refuse "given twice" -pull_snapshots snap -pull_snapshots_format hdf5,hdf5
rc=0
(cd K && exec "$exe" -options_file "$src/options/cylinder-R1.opts" -mode pull -vp 1e-3 -fftw_measure 0 -quiet -pull_snapshots snap \
  -pull_snapshots_format hdf5 -pull_snapshot_every 1 > out.txt 2> err.txt) &
pid=$!
seen=0
for _ in $(seq 300); do
  seen=$(cd K && compgen -G 'snap.h5.tmp*' | wc -l || true)
  [[ $seen -eq 0 ]] || break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.1
done
sleep 0.3
kill -TERM "$pid" || true
wait "$pid" 2> /dev/null || rc=$?
left=$(cd K && ls -a | grep -cE '\.tmp' || true)
if [[ $rc -eq 143 && $seen -eq 1 && $left -eq 0 ]] && (cd K && sha256sum -c --quiet before.sha); then
  echo "ok   SIGTERM while snap.h5.tmpPID was being written: exit 143, snap.h5 and snap.xmf unchanged, temporary removed"
else
  fail=1
  echo "FAIL SIGTERM: exit $rc (want 143), temporary seen $seen (want 1), left $left (want 0): $(cat K/err.txt)"
fi

python3 - <<'PY' || fail=1
import csv, json, math, os, sys, xml.etree.ElementTree as ET
fail = 0
def check(ok, msg):
    global fail
    print(("ok   " if ok else "FAIL ") + msg)
    fail |= not ok
def table(path):
    lines = open(path).read().splitlines()
    head = [l for l in lines if l.startswith("#")]
    rows = list(csv.reader(l for l in lines if not l.startswith("#")))
    col = {n: i for i, n in enumerate(rows[0])}
    return head, col, [[float(x) for x in r] for r in rows[1:]]
def parse_check(path):
    attrs, snaps, has = {}, {}, {}
    for l in open(path):
        w = l.split()
        if w[0] == "attr":
            attrs[w[1]] = l.split(" = ", 1)[1].rstrip("\n")
        elif w[0] == "snapshot":
            d = {w[i]: w[i + 1] for i in range(2, len(w) - 1, 2)}
            for k in ("t", "d", "z", "F", "Fsum", "gdev"):
                d[k] = float(d[k])
            for k in ("step", "fields", "extra_w"):
                d[k] = int(d[k])
            snaps[w[1]] = d
        elif w[0] == "has":
            has[w[1]] = w[2] == "yes"
    return attrs, snaps, has
def cut(path):
    return [[float(x) for x in l.split()] for l in open(path)]
for case, every, m in (("L1", 50, 1), ("L2", 50, 1), ("S1", 100, 1), ("S2", 100, 1), ("P", 0, 2), ("E", 20, 0)):
    s = json.load(open(f"{case}/A.json"))
    Fp = s["Fp"]
    dim = s.get("dim", 1)
    n = s["N"]
    N = n ** dim
    attrs, snaps, has = parse_check(f"{case}/check1.txt")
    _, snaps2, _ = parse_check(f"{case}/check2.txt")
    root = ET.parse(f"{case}/snap.xmf").getroot()
    coll = [g for g in root.iter("Grid") if g.get("CollectionType") == "Temporal"]
    grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
    times = [float(g.find("Time").get("Value")) for g in grids]
    topo_ok = all(g.find("Topology").get("TopologyType") == "2DCoRectMesh"
                  and g.find("Topology").get("Dimensions") == (f"{n} {n}" if dim == 2 else f"1 {N}")
                  and g.find("Geometry").get("GeometryType") == "ORIGIN_DXDY" and len(g.find("Geometry").findall("DataItem")) == 2
                  for g in grids)
    items = [di for g in grids for di in g.iter("DataItem") if di.get("Format") == "HDF"]
    dims_ok = all(di.get("Dimensions") == (f"{n} {n}" if dim == 2 else f"{N}") and di.text.startswith("snap.h5:") for di in items)
    names = [a.get("Name") for a in grids[0].findall("Attribute")]
    want = ["u", "g", "sigma_int"] + [f"w_{i + 1}" for i in range(m)] + ["h"]
    check(root.tag == "Xdmf" and len(coll) == 1 and len(grids) == len(snaps) == int(attrs["snapshots"]) and times == sorted(times)
          and topo_ok and dims_ok and names == want,
          f"{case}: snap.xmf well-formed, Temporal collection of {len(grids)} 2DCoRectMesh grids in time order, attributes {names}")
    check(len(has) > 0 and all(has.values()), f"{case}: the {len(has)} datasets snap.xmf names exist in snap.h5 ({sum(has.values())} found)")
    steps = sorted(d["step"] for d in snaps.values() if d["label"] == "step")
    nstep = s["steps"] // every if every else 0
    check(steps == [every * (k + 1) for k in range(nstep)],
          f"{case}: {len(steps)} step snapshots (steps = {s['steps']}, every {every}: want {nstep}), at steps {steps[:3]}...")
    check(sorted(d["label"] for d in snaps.values() if d["label"] != "step") == ["rup", "t0", "tmax"], f"{case}: t0, tmax, rup present")
    gdev = max(d["gdev"] for d in snaps.values())
    Fdev = max(abs(d["F"] - d["Fsum"]) for d in snaps.values())
    check(gdev <= 1e-13 and Fdev <= 1e-12 * Fp and all(d["fields"] == 3 + m and d["extra_w"] == 0 for d in snaps.values()),
          f"{case}: g = h + z - u (max dev {gdev:.2g}, tol 1e-13), F = dA sum sigma_int (max dev {Fdev:.2g}, tol 1e-12 Fp), {3 + m} fields, no w_{m + 1}")
    tm, rp = snaps["tmax"], snaps["rup"]
    check(abs(tm["t"] - s["t_max"]) <= 1e-14 * s["t_max"] and abs(tm["F"] - Fp) <= 1e-12 * Fp
          and abs(rp["t"] - s["t_rup"]) <= 1e-14 * s["t_rup"] and abs(rp["F"] - s["F_rup"]) <= 1e-12 * Fp and snaps["t0"]["t"] == 0,
          f"{case}: tmax at t_max = {s['t_max']:.10g} with F = Fp = {Fp:.10g}, rup at t_rup with F = F_rup (tol 1e-12 Fp)")
    check(int(attrs["N"]) == N and int(attrs["nside"]) == n and int(attrs["dim"]) == dim and float(attrs["dx"]) == s["dx"]
          and int(attrs["internal_variables"]) == m,
          f"{case}: attributes N = {attrs['N']}, nside = {attrs['nside']}, dim = {attrs['dim']}, dx, internal_variables = {m} as the summary")
    # 1 and 2 ranks reading the same file; and (L2, S2) the file written on 2 ranks
    same = snaps.keys() == snaps2.keys() and all(snaps[k][q] == snaps2[k][q] for k in snaps for q in ("t", "F", "step"))
    cdev = max(abs(a - b) for k in snaps for ra, rb in zip(cut(f"{case}/cut1/{k}.txt"), cut(f"{case}/cut2/{k}.txt")) for a, b in zip(ra, rb))
    check(same and cdev == 0, f"{case}: read back on 2 ranks = on 1 rank (max field dev {cdev:.2g})")
    if case in ("L1", "S1"):
        head, col, rows = table(f"{case}/A.csv")
        prov = f"# snapoff {attrs['version']} (git {attrs['git_hash']})"
        check(head[0] == prov and head[1] == "# command: " + attrs["command_line"],
              f"{case}: provenance = the CSV header's ('{prov}', the command line)")
        worst = 0
        ok = True
        for d in snaps.values():
            if d["label"] != "step":
                continue
            r = [r for r in rows if abs(r[col["t"]] - d["t"]) <= 1e-14 * d["t"]]
            ok &= len(r) == 1
            if r:
                worst = max(worst, abs(r[0][col["F"]] - d["F"]) / Fp)
                ok &= abs(r[0][col["d"]] - d["d"]) <= 1e-14 * d["d"] and abs(r[0][col["z"]] - d["z"]) <= 1e-14
        check(ok and worst <= 1e-12, f"{case}: every step snapshot's t, d, z, F = the -output row at its t (F max dev {worst:.2g} Fp, tol 1e-12)")
        for lab in ("t0", "tmax", "rup"):
            _, c, r = table(f"{case}/snap_{lab}.csv")
            h = cut(f"{case}/cut1/{lab}.txt")
            dev = 0
            for j, name in enumerate(("u", "g", "sigma_int")):
                scale = max(abs(x[c[name]]) for x in r) or 1
                dev = max(dev, max(abs(x[c[name]] - y[j]) for x, y in zip(r, h)) / scale)
            check(len(h) == len(r) == n and dev <= 1e-14, f"{case}: {lab} u, g, sigma_int = snap_{lab}.csv ({len(r)} points, max dev {dev:.2g} of max |field|, tol 1e-14)")
for a, b in (("L1", "L2"), ("S1", "S2")):
    _, s1, _ = parse_check(f"{a}/check1.txt")
    _, s2, _ = parse_check(f"{b}/check1.txt")
    same = s1.keys() == s2.keys()
    rel = 0
    for k in s1.keys() & s2.keys():
        for q in ("t", "d", "z"):
            rel = max(rel, abs(s1[k][q] - s2[k][q]) / max(abs(s1[k][q]), 1e-300))
        rel = max(rel, abs(s1[k]["F"] - s2[k]["F"]) / json.load(open(f"{a}/A.json"))["Fp"])
        for ra, rb in zip(cut(f"{a}/cut1/{k}.txt"), cut(f"{b}/cut1/{k}.txt")):
            for x, y in zip(ra, rb):
                rel = max(rel, abs(x - y) / max(abs(x), 1e-300) if abs(x) > 1e-12 else abs(x - y))
    check(same and rel <= 1e-10, f"{a} (1 rank) = {b} (written on 2 ranks): {len(s1)} snapshots, max rel. dev {rel:.2g} (tol 1e-10)")
left = [f for d in ("L1", "L2", "S1", "S2", "P", "E") for f in os.listdir(d) if ".tmp" in f]
check(not left, f"no temporary files left ({left})")
sys.exit(fail)
PY
exit $fail
