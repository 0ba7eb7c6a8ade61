#!/usr/bin/env bash
# Regenerates the key table of docs/scenes.md from the key table compiled
# into the tools (`bin/mkgrid --list-keys`, lib/core/scene_keys.cpp): the lines
# between the BEGIN and END markers are replaced. Run after `make`.
set -euo pipefail
cd "$(dirname "$0")/.."
doc=docs/scenes.md
table=$(mktemp)
bin/mkgrid --list-keys > "$table"
awk -v table="$table" '
  /<!-- BEGIN KEYS/ { print; while ((getline line < table) > 0) print line; skip = 1; next }
  /<!-- END KEYS/   { skip = 0 }
  !skip
' "$doc" > "$doc.new"
mv "$doc.new" "$doc"
rm -f "$table"
echo "updated $doc"
