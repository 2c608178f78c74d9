#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The convection pattern of a run from its snapshots (issue 14), end to end on the tiny bed:
#  - `regolith scaling convection RUN -o DIR` prints the bands, axis - wall with its se, the
#    rings and the mixing index, and writes DIR/convection.png (decoded by png_check);
#  - `regolith info` prints the same numbers, `info --json` has them under "convection";
#  - a run without snapshots is "not measured" (exit 1), usage errors exit 2.
set -u
regolith=$(readlink -f "$1"); png_check=$(readlink -f "$2"); src=$(readlink -f "$3")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }

sed 's/^snapshot_every = 2$/snapshot_every = 1/' "$src/tests/pipelines/tiny.ini" > tiny1.ini
"$regolith" run tiny1.ini -o a.h5 --cycles 6 --quiet > a.out 2>&1
check "tiny run with a snapshot every cycle" "[ -f a.h5 ]"
"$regolith" scaling convection a.h5 -o fig > c.out 2>c.err
rc=$?
cat c.out
check "scaling convection exits 0" "[ $rc = 0 ]"
check "axis - wall and the verdict" "grep -q 'same-phase snapshots, 5 intervals over 5 cycles): axis - wall' c.out"
check "the bands (R = 3: wall r > R - 2 d_s = 1, axis r < R/2)" "grep -q 'axis band r < 1.5 cm .*wall band r > 1 cm' c.out"
check "the rings" "grep -q '^rings (r from - to \[cm\]: cm/cycle ± se): 0-0.6: ' c.out"
check "the mixing index" "grep -q '^layer mixing 1 - |Spearman rho(layer, height)|: 0\.[0-9]* at cycle 0, ' c.out"
check "the figure decodes and is drawn" "'$png_check' --min-ink 0.05 --min-colours 4 --min-size 1000x750 fig/convection.png"
"$regolith" info a.h5 > i.out
check "info prints the convection" "grep -q '^convection (same-phase snapshots, 5 intervals' i.out && grep -q '^layer mixing' i.out"
"$regolith" info --json a.h5 > i.json
check "info --json has it" "python3 -c 'import json,sys; c=json.load(open(\"i.json\"))[\"convection\"]; assert c[\"intervals\"] == 5 and c[\"axis_minus_wall_se_cm_per_cycle\"] > 0, c' "
# no snapshots
sed 's/^snapshot_every = 2$/snapshot_every = 0/' "$src/tests/pipelines/tiny.ini" > tiny0.ini
"$regolith" run tiny0.ini -o b.h5 --cycles 2 --quiet > b.out 2>&1
"$regolith" scaling convection b.h5 -o fig2 > d.out 2> d.err
rc=$?
check "no snapshots: exit 1, said so" "[ $rc = 1 ] && grep -q 'not measured: 0 snapshot' d.err && [ ! -e fig2 ]"
"$regolith" info b.h5 | grep -q '^convection: not measured (0 snapshot' ; check "info says not measured" "[ $? = 0 ]"
"$regolith" scaling convection > /dev/null 2> e1; rc1=$?
"$regolith" scaling convection a.h5 --frobnicate > /dev/null 2> e2; rc2=$?
"$regolith" scaling convection tiny1.ini > /dev/null 2> e3; rc3=$?
"$regolith" scaling convection a.h5 -o > /dev/null 2> e4; rc4=$?
check "usage errors exit 2" "[ $rc1 = 2 ] && [ $rc2 = 2 ] && [ $rc3 = 2 ] && [ $rc4 = 2 ] && grep -q 'not a regolith run file' e3 && grep -q \"unknown option '--frobnicate'\" e2"
"$regolith" scaling convection --help | grep -q '^usage: regolith scaling convection RUN.h5'; check "--help" "[ $? = 0 ]"
echo "$fails failed"
[ "$fails" = 0 ]
