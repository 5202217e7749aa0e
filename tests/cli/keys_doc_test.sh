#!/usr/bin/env bash
# docs/guide/keys.md is the output of `aerofrac keys`, byte for byte, so that the guide's key
# reference cannot drift from the key table the parser uses. Usage: keys_doc_test.sh AEROFRAC KEYS_MD
set -u
bin=$1; doc=$2
tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
"$bin" keys > "$tmp"; rc=$?
if [[ $rc -ne 0 ]]; then
  echo "FAIL: $bin keys exited $rc"; exit 1
fi
if ! diff -u --label "$doc" --label "aerofrac keys" "$doc" "$tmp"; then
  echo "FAIL: $doc differs from \`aerofrac keys\` (above: - the file, + the binary)."
  echo "Regenerate it from the source root: build/release/src/app/aerofrac keys > docs/guide/keys.md"
  exit 1
fi
echo "keys.md matches aerofrac keys ($(wc -l < "$doc") lines)"
