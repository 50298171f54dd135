#!/usr/bin/env bash
# `snapoff -help` exits 0, runs nothing, and lists every scene option, each
# physical one with its unit in brackets.
# Usage: help.sh SNAPOFF_BINARY SOURCE_DIR
set -euo pipefail
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rc=0
timeout 60 "$exe" -help > "$tmp/help.txt" 2>&1 || rc=$?
fail=0
if [[ $rc -ne 0 ]]; then
  echo "FAIL: snapoff -help exited with status $rc"
  tail -n 40 "$tmp/help.txt"
  exit 1
fi
# option  unit ('' for non-physical options)
while read -r opt unit; do
  line=$(grep -E -m1 -- "^ *${opt}[ :<]" "$tmp/help.txt" || true)
  if [[ -z "$line" ]]; then
    echo "FAIL: $opt is not listed"
    fail=1
  elif [[ -n "$unit" && "$line" != *"[$unit]"* ]]; then
    echo "FAIL: $opt is listed without its unit [$unit]: $line"
    fail=1
  else
    echo "ok   $opt${unit:+ [$unit]}"
  fi
done <<'LIST'
-R0 length
-L length
-dx length
-E0 stress
-E1 stress
-tau time
-dgamma stress*length
-gc length
-vp length/time
-static_dz length
-geometry
-czm
-rheology
-mode
-summary
-output
-fftw_measure
-fftw_wisdom
-prony_E stress, units of E0*
-prony_tau time, units of tau
-contact_pc_type
-contact_spd_pc_type
-contact_nystrom_eps dimensionless
-pull_checkpoint
-pull_checkpoint_interval s
-static_progress s
-pull_restart
LIST
# the component lists name what is registered
for want in "-geometry:cylinder" "-czm:wang" "-rheology:elastic" "-rheology:sls_maxwell" "-rheology:sls_kelvin" "-rheology:prony" "-mode:static"; do
  opt=${want%%:*} name=${want#*:}
  if grep -E -- "^ *${opt}[ :<]" "$tmp/help.txt" | grep -qw -- "$name"; then
    echo "ok   $opt lists $name"
  else
    echo "FAIL: $opt does not list $name"
    fail=1
  fi
done
# -help with a mode also lists the PETSc options of the solvers that mode
# creates (with their prefixes), and only those: the objects are made and
# destroyed without a solve (src/modes.c, SnapModeSolverHelp)
modehelp() { # name: args...; then lines "+opt" (listed) or "-opt" (not listed)
  local name=$1; shift
  local rc2=0
  timeout 60 "$exe" -help "$@" > "$tmp/mh.txt" 2>&1 || rc2=$?
  if [[ $rc2 -ne 0 ]]; then echo "FAIL: snapoff -help $* exited with $rc2"; fail=1; return; fi
  while read -r want; do
    [[ -z "$want" ]] && continue
    local opt=${want:1}
    if grep -qE -- "^ *${opt}[ :<]" "$tmp/mh.txt"; then have=+; else have=-; fi
    if [[ "$have" == "+" ]]; then what=listed; else what="not listed"; fi
    if [[ "$have" == "${want:0:1}" ]]; then
      echo "ok   -help $name: $opt $what"
    else
      echo "FAIL: -help $name: $opt is $what"
      fail=1
    fi
  done
}
modehelp "-mode static" -mode static <<'L'
+-static_snes_type
+-static_snes_rtol
+-static_ksp_type
+-static_pc_type
+-static_tao_type
+-static_tao_ksp_type
--ts_type
--dae_ic_ksp_type
L
modehelp "-mode pull -integrator ts" -mode pull -integrator ts <<'L'
+-static_snes_type
+-static_tao_type
+-dae_ic_ksp_type
+-ts_type
+-ts_adapt_type
+-ts_rtol
+-snes_type
+-ksp_type
L
modehelp "-mode pull (ida)" -mode pull <<'L'
+-static_snes_type
+-dae_ic_ksp_type
+-ida_rtol
--ts_type
L
modehelp "-mode theory" -mode theory <<'L'
+-theory_q0
--static_snes_type
--ts_type
L
# a list of names never ends in a separator ("(cylinder, )" would mean an
# empty name: the NULL terminator of PETSc 3.18's PetscFunctionListGet)
if grep -nE ', \)|: [a-z_, ]+, $' "$tmp/help.txt"; then
  echo "FAIL: a list of registered names ends with ', ' (see the lines above)"
  fail=1
else
  echo "ok   no list of names ends with ', '"
fi
exit $fail
