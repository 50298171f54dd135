#!/usr/bin/env bash
# docs/options.md is the program's own -help text (scripts/gen-options-doc.sh):
# fails when an option was added or changed without regenerating the doc.
# Usage: options_doc.sh SNAPOFF SOURCE_DIR
set -euo pipefail
exe=$1 src=$2
if ! diff -u "$src/docs/options.md" <(bash "$src/scripts/gen-options-doc.sh" "$exe"); then
  echo "FAIL docs/options.md is out of date: run scripts/gen-options-doc.sh build/snapoff > docs/options.md" >&2
  exit 1
fi
echo "ok   docs/options.md matches snapoff -help"
