#!/usr/bin/env bash
# The commit a binary reports (summary "program", CSV header, snapshots) is
# the one it was built from: include/snapoff/version.h is written at every
# build by cmake/git_hash.cmake, not once at configure time (until session 17
# an incremental build kept the configure-time commit: a binary built at
# 1e78718 reported 58dc535).
#  1. the script on a scratch repository: a commit's hash; after a second
#     commit, the new hash; a modified tracked file: "-dirty"; an untracked
#     file: not dirty; no change: the header is not rewritten (nothing
#     recompiles); no .git: "unknown";
#  2. the binary under test against its source tree (skipped without git or
#     .git): its commit is `git rev-parse --short=12 HEAD` (a commit made
#     after the build fails here: the binary is stale, rebuild). Its "-dirty"
#     is printed, not compared: an edit after the build (a document, say)
#     changes the tree's state but not the binary.
# Usage: provenance.sh SNAPOFF_BINARY SOURCE_DIR CMAKE
set -euo pipefail
exe=$1
src=$2
cmake=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # what, got, expected
  if [[ "$2" == "$3" ]]; then echo "ok   $1: $2"; else
    echo "FAIL $1: got '$2', expected '$3'"
    fail=1
  fi
}
hash_of() { sed -n 's/^#define SNAPOFF_GIT_HASH "\(.*\)"$/\1/p' "$1"; }
if command -v git > /dev/null; then
  r=$tmp/repo
  mkdir -p "$r"
  git -C "$r" init -q
  git -C "$r" config user.email t@example.org
  git -C "$r" config user.name test
  echo a > "$r/f"
  git -C "$r" add f
  git -C "$r" commit -qm one
  gen() { "$cmake" -DSRC="$r" -DIN="$src/include/snapoff/version.h.in" -DOUT="$tmp/version.h" -DGIT="$(command -v git)" \
    -DPROJECT_VERSION=9.9.9 -P "$src/cmake/git_hash.cmake"; }
  gen
  check "first commit" "$(hash_of "$tmp/version.h")" "$(git -C "$r" rev-parse --short=12 HEAD)"
  echo b > "$r/f"
  git -C "$r" commit -qam two
  gen
  check "second commit" "$(hash_of "$tmp/version.h")" "$(git -C "$r" rev-parse --short=12 HEAD)"
  touch -d '2000-01-01' "$tmp/version.h"
  gen
  check "unchanged commit: header not rewritten" "$(stat -c %Y "$tmp/version.h")" "$(date -d '2000-01-01' +%s)"
  echo untracked > "$r/g"
  gen
  check "untracked file" "$(hash_of "$tmp/version.h")" "$(git -C "$r" rev-parse --short=12 HEAD)"
  echo c > "$r/f"
  gen
  check "modified tracked file" "$(hash_of "$tmp/version.h")" "$(git -C "$r" rev-parse --short=12 HEAD)-dirty"
  rm -rf "$r/.git"
  gen
  check "no .git" "$(hash_of "$tmp/version.h")" "unknown"
else
  echo "skip 1: no git on this machine"
fi

# 2. the binary under test
"$exe" -mode theory -theory_v 0.1 -quiet -summary "$tmp/s.json" > "$tmp/out.txt" 2>&1 || {
  echo "FAIL: snapoff -mode theory exited with an error"
  cat "$tmp/out.txt"
  exit 1
}
got=$(python3 -c "import json,sys; p=json.load(open(sys.argv[1]))['program']; print(p[p.index('(git ')+5:-1])" "$tmp/s.json")
if command -v git > /dev/null && [[ -e "$src/.git" ]]; then
  want=$(git -C "$src" rev-parse --short=12 HEAD)
  check "binary's commit (summary 'program')" "${got%-dirty}" "$want"
  tree=clean
  [[ -n "$(git -C "$src" status --porcelain --untracked-files=no)" ]] && tree="modified tracked files"
  echo "info binary '$got', source tree now: $tree"
else
  echo "skip 2: the source tree is not a git checkout (the binary says '$got')"
fi
[[ $fail -eq 0 ]] && echo "provenance: all checks passed"
exit $fail
