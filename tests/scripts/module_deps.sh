#!/usr/bin/env bash
# Every module and program declares its direct dependencies once, in DEPS,
# and the declaration is the truth: each DEPS file equals the set of modules
# the folder's own #include lines reach (tools/build/module_deps.py). A stale
# entry or a missing one fails here, not as a link error on another machine.
set -u
cd "$(dirname "$0")/../.." || exit 2
python3 tools/build/module_deps.py --check || exit 1
# The checker itself must see a wrong declaration: plant one in a copy.
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
git ls-files -z -co --exclude-standard 2>/dev/null | tar --null -T - -cf - 2>/dev/null | tar -xf - -C "$tmp" 2>/dev/null ||
  cp -r control drivers hil firmware platform tools tests "$tmp"/
[ -f "$tmp/tools/build/module_deps.py" ] || cp -r tools "$tmp"/
echo "drivers/can" >> "$tmp/control/qp/DEPS"
if python3 "$tmp/tools/build/module_deps.py" --check >/dev/null; then
  echo "module_deps.py --check accepted a DEPS file with an entry its sources never include"; exit 1
fi
echo "planted stale entry caught"
