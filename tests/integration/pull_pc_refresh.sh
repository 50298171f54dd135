#!/usr/bin/env bash
# The contact preconditioner's refresh at Newton iterates (-ida_pc_refresh_krylov,
# default 1; SnapDAEPCRefresh in src/dae/dae.c, docs/numerics.md section 5)
# against the same pulls with IDA's set-ups only (-ida_pc_refresh_krylov -1).
# The refresh changes only the preconditioner of the linear solves, never the
# residual or the error tests, so it must
#   - leave the answer as accurate as before: at R0 = 1 against the stored
#     tight references of pull_accuracy.sh (IDA at rtol 1e-11, checked by a
#     second method to 1.2e-5; docs/convergence.md section 2):
#       scene 1, v_p = 1 at the default tolerance: |error| of F_p and W with
#         the refresh <= 2 x the error without it + 1e-6 (the errors are
#         IDA's global error at rtol 1e-6, measured -3.3e-7 and -1.9e-5);
#       scene 2, v_p = 1e-3 at -pull_accuracy 1e-3: both runs meet 1e-3
#         (the accuracy ladder's criterion);
#     at R0 = 8 (scene 3, v_p = 1 at the default tolerance; no stored
#     reference) the two runs agree within 1e-4 (measured 1.7e-5 and 2.2e-5,
#     the size of IDA's global error at rtol 1e-6 in scene 1);
#   - do what it is for: refreshes happen (pc_refreshes > 0; 0 when off),
#     the contact preconditioner is nystrom in the DAE at R0 = 1 too (the
#     -contact_nystrom_max_fraction rule applies to the static solver only
#     unless given), and at the default tolerance (scenes 1 and 3) the Krylov
#     iterations per Newton iteration fall by at least 20 % (measured 45 %
#     and 40 %: docs/performance.md, session 13). Under -pull_accuracy 1e-3
#     (scene 2) most Newton iterations need at most one Krylov iteration
#     either way (0.82 per Newton with and without), and the refresh is
#     there neither a gain nor a loss in FFT pairs; nothing is asserted.
# The FFT pairs per step are the benchmark's business (bench_scaling), not
# asserted here. The force-free states are computed once per R0 and read back.
# ~10 s in all.
# Usage: pull_pc_refresh.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
run() { # name R0-options-file extra options...
  local name=$1 opts=$2
  shift 2
  "$exe" -options_file "$src/options/$opts" -mode pull -E1 100 -quiet -pull_energy false -fftw_measure false \
    -static_state "ff_$opts.state" "$@" -summary "$name.json"
}
scene=0
for spec in "cylinder-R1.opts|-vp 1" "cylinder-R1.opts|-vp 1e-3 -pull_accuracy 1e-3" "cylinder-R8.opts|-vp 1"; do
  scene=$((scene + 1))
  opts=${spec%%|*}
  extra=${spec##*|}
  # shellcheck disable=SC2086
  run on "$opts" $extra
  # shellcheck disable=SC2086
  run off "$opts" $extra -ida_pc_refresh_krylov -1
  python3 - on.json off.json "$scene" <<'PY' || fail=1
import json, sys
on, off = (json.load(open(f)) for f in sys.argv[1:3])
scene = int(sys.argv[3])
bad = []
for s, tag in ((on, "on"), (off, "off")):
    if s["status"] != "separated":
        bad.append(f"{tag}: status {s['status']}")
if on["pc_refreshes"] <= 0 or off["pc_refreshes"] != 0:
    bad.append(f"pc_refreshes on {on['pc_refreshes']}, off {off['pc_refreshes']}: must be > 0 and 0")
if on["contact_pc_type"] != "nystrom":
    bad.append(f"contact_pc_type {on['contact_pc_type']}, not nystrom")
kn_on, kn_off = on["krylov_per_newton"], off["krylov_per_newton"]
if scene != 2 and not kn_on <= 0.8 * kn_off:
    bad.append(f"Krylov per Newton {kn_on:.3f} with the refresh, {kn_off:.3f} without: must fall by >= 20 %")
ref = {1: (0.7059755169, 0.01720359481), 2: (0.09817581578, 0.01462005888)}
acc = []
for k, i in (("Fp", 0), ("W", 1)):
    a, b = float(on[k]), float(off[k])
    if scene == 1:
        r = ref[1][i]
        ea, eb = a / r - 1, b / r - 1
        ok = abs(ea) <= 2 * abs(eb) + 1e-6
        acc.append(f"{k} error {ea:+.2e} (off {eb:+.2e}; must be <= 2 x off + 1e-6)")
    elif scene == 2:
        r = ref[2][i]
        ea, eb = a / r - 1, b / r - 1
        ok = abs(ea) <= 1e-3 and abs(eb) <= 1e-3
        acc.append(f"{k} error {ea:+.2e} (off {eb:+.2e}; both must be <= 1e-3)")
    else:
        d = a / b - 1
        ok = abs(d) <= 1e-4
        acc.append(f"{k} on/off {d:+.2e} (must be <= 1e-4)")
    if not ok:
        bad.append(acc[-1])
for b in bad:
    print(f"FAIL scene {scene}: {b}")
print(f"{'FAIL' if bad else 'ok  '} scene {scene}: Krylov/Newton {kn_on:.3f} (off {kn_off:.3f}), refreshes {on['pc_refreshes']}, "
      f"pairs/step {on['fft_pairs_dae_per_step']:.2f} (off {off['fft_pairs_dae_per_step']:.2f}), steps {on['steps']} (off {off['steps']}); "
      + "; ".join(acc))
sys.exit(1 if bad else 0)
PY
done
exit $fail
