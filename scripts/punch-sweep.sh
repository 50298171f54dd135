#!/usr/bin/env bash
# W(v_p) of the flat punches (docs/punch.md): the viscoelastic pull-off over
# v_p, the two elastic limits on the same grid (an elastic pull at E0 and at
# E1: the v_p -> 0 and v_p -> inf ends of the same discrete model), the table
# docs/data/punch_W_<scene>.csv and the figure docs/figures/punch_W.png with
# both limits marked. Resumable: a point whose summary exists is not run
# again, so a rerun only tabulates and plots.
#
# Usage: scripts/punch-sweep.sh [-n] [-b SNAPOFF] [-d DIR] [-s "line circular"] [-v "VP ..."]
#   -n        tabulate and plot only, run nothing
#   -b PATH   snapoff binary (default: $SNAPOFF, else build/snapoff)
#   -d DIR    sweep folder (default sweeps/punch, ignored by git)
#   -s LIST   scenes: line (options/punch-line.opts, 1-D, N = 16384, ~30-90 s
#             CPU per point) and/or circular (options/punch-circular.opts,
#             128 x 128, ~10-40 s per point); default "line circular"
#   -v LIST   pull-off velocities (default 1e-6 1e-5 1e-4 1e-3 1e-2 0.1 1 10 100 1000)
# One simulation at a time (the machine is shared). Needs python3 and
# gnuplot (scripts/install-deps.sh --figures).
set -euo pipefail
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ROOT=$(dirname "$HERE")
RUN=1 BIN=${SNAPOFF:-$ROOT/build/snapoff} SW=$ROOT/sweeps/punch SCENES="line circular"
VPS="1e-6 1e-5 1e-4 1e-3 1e-2 0.1 1 10 100 1000"
while getopts "nb:d:s:v:h" o; do
  case $o in
    n) RUN=0 ;;
    b) BIN=$OPTARG ;;
    d) SW=$OPTARG ;;
    s) SCENES=$OPTARG ;;
    v) VPS=$OPTARG ;;
    *) sed -n '2,18p' "$0"; exit 2 ;;
  esac
done
mkdir -p "$SW"
run() { # scene tag args...: one pull, skipped when its summary exists
  local scene=$1 tag=$2
  shift 2
  local out=$SW/$scene-$tag.json
  [ -e "$out" ] && return 0
  [ "$RUN" = 1 ] || { echo "punch-sweep: missing $out (not run: -n)" >&2; return 0; }
  echo "punch-sweep: $scene $tag" >&2
  nice "$BIN" -options_file "$ROOT/options/punch-$scene.opts" -mode pull -quiet -summary "$out.tmp" "$@" && mv "$out.tmp" "$out" ||
    echo "punch-sweep: $scene $tag failed" >&2
}
for scene in $SCENES; do
  # the elastic ends: E0 (v_p -> 0) and E1 (v_p -> inf; E1 of the .opts file, 10)
  run "$scene" elastic-E0 -rheology elastic -vp 0.1
  run "$scene" elastic-E1 -rheology elastic -E0 10 -E1 10 -vp 0.1
  for vp in $VPS; do run "$scene" "vp$vp" -vp "$vp"; done
done
python3 - "$SW" "$ROOT" "$SCENES" <<'PY'
import json, os, sys
sw, root, scenes = sys.argv[1], sys.argv[2], sys.argv[3].split()
os.makedirs(root + "/docs/data", exist_ok=True)
gp = open(sw + "/vars.gp", "w")
for scene in scenes:
    def load(tag):
        p = f"{sw}/{scene}-{tag}.json"
        return json.load(open(p)) if os.path.exists(p) else None
    e0, e1 = load("elastic-E0"), load("elastic-E1")
    rows = []
    for f in sorted(os.listdir(sw)):
        if f.startswith(scene + "-vp") and f.endswith(".json"):
            s = json.load(open(f"{sw}/{f}"))
            if s.get("status") == "separated":
                rows.append(s)
    rows.sort(key=lambda s: s["vp"])
    ref = rows[0] if rows else (e0 or e1)
    if ref is None:
        continue
    A2 = ref["W_2dgamma_area"]  # 2 dgamma x (discrete) face area
    with open(f"{root}/docs/data/punch_W_{scene}.csv", "w") as o:
        o.write("# scripts/punch-sweep.sh, options/punch-%s.opts; W_over_2dgA = W/(2 dgamma face_area)\n" % scene)
        o.write("vp,Fp,d_max,W,W_over_2dgA,steps,cpu_s\n")
        for s in rows:
            o.write("%.6g,%.10g,%.10g,%.10g,%.6g,%d,%.3g\n" % (s["vp"], s["Fp"], s["d_max"], s["W"], s["W"] / A2, s["steps"], s["cpu_s"]))
    with open(f"{sw}/{scene}.dat", "w") as o:
        for s in rows:
            o.write("%.6g %.10g\n" % (s["vp"], s["W"] / A2))
    gp.write(f"have_{scene} = {1 if rows else 0}\n")
    gp.write(f"th_{scene} = {ref['W_theory_relaxed'] / A2:.10g}\n")  # continuum, periodic cell (= instant)
    gp.write(f"e0_{scene} = {(e0['W'] / A2) if e0 else -1:.10g}\n")
    gp.write(f"e1_{scene} = {(e1['W'] / A2) if e1 else -1:.10g}\n")
    print(f"{scene}: {len(rows)} points; W/(2 dgamma A): theory {ref['W_theory_relaxed'] / A2:.4f}, "
          f"elastic E0 {e0['W'] / A2 if e0 else float('nan'):.4f}, elastic E1 {e1['W'] / A2 if e1 else float('nan'):.4f}")
    for s in rows:
        print(f"  vp {s['vp']:8.3g}  Fp {s['Fp']:.6g}  d_max {s['d_max']:.6g}  W {s['W']:.6g}  W/(2dgA) {s['W'] / A2:.4f}  cpu {s['cpu_s']:.1f}")
for scene in ("line", "circular"):
    if scene not in scenes:
        gp.write(f"have_{scene} = 0\n")
gp.close()
PY
mkdir -p "$ROOT/docs/figures"
gnuplot -e "tmp='$SW'; out='$ROOT/docs/figures/punch_W.png'" "$HERE/punch.gp"
echo "punch-sweep: wrote docs/figures/punch_W.png, docs/data/punch_W_*.csv" >&2
