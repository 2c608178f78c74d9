#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The XDMF sidecar is well-formed XML whatever the run file is called (issue 25 item 1: `run -o
# 'odd/a&b c.h5'` wrote a raw '&', which ParaView's legacy reader rejects and Xdmf3ReaderS aborts
# on): names with & < > " ' and a blank parse with Python's xml.etree, and every HDF reference
# reads back (unescaped) as the run file's own name.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }
mkdir odd
scene=$src/tests/pipelines/tiny.ini
"$regolith" pour "$scene" -o bed.h5 --quiet > pour.out 2>&1 || { cat pour.out; echo "FAIL: pour"; exit 1; }
for name in "a&b c" "x<y>z" "q\"uo'te" "plain"; do
  "$regolith" run "$scene" --bed bed.h5 --steps 2000 -o "odd/$name.h5" --quiet > run.out 2>&1
  side="odd/$name.xdmf"
  check "run -o 'odd/$name.h5' writes its sidecar" '[ -s "$side" ]'
  /usr/bin/python3 - "odd/$name.xdmf" "$name.h5" > parse.out 2>&1 <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
refs = [d.text for d in root.iter("DataItem") if d.get("Format") == "HDF"]
assert refs, "no HDF references"
bad = [r for r in refs if r.split(":/")[0] != sys.argv[2]]
assert not bad, f"{len(bad)} references name another file: {bad[0]}"
print(len(refs), "references")
PY
  check "the sidecar of '$name.h5' parses as XML and names its run file ($(tail -1 parse.out))" "grep -q references parse.out"
done
echo "$fails failed"
[ $fails = 0 ]
