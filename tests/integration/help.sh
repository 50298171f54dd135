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
# a list of names never ends in a separator ("(cylinder, )" would mean an
# empty name: the NULL terminator of PETSc 3.18's PetscFunctionListGet)
if grep -nE ', \)|: [a-z_, ]+, $' "$tmp/help.txt"; then
  echo "FAIL: a list of registered names ends with ', ' (see the lines above)"
  fail=1
else
  echo "ok   no list of names ends with ', '"
fi
exit $fail
