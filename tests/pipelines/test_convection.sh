#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The convection pattern of a run from its snapshots (issue 14), end to end on the tiny bed:
#  - `regolith scaling convection RUN -o DIR` prints the bands (relative to the bed's own
#    motion), axis - wall with its se, the bed's own motion and the raw axis - wall, the rings
#    and the mixing index, and writes DIR/convection.png (decoded by png_check);
#  - `regolith run` keeps them in the run file's /summary/convection; `regolith info` prints them
#    from there (the same numbers as measured now), `info --json` has them under "convection"
#    with "source": "summary";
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
check "axis - wall and the verdict" "grep -q 'same-phase snapshots, 5 intervals over 5 cycles; measured now from the snapshots): axis - wall' c.out"
check "the bands (R = 3: wall r > R - 2 d_s = 1, axis r < R/2)" "grep -q 'axis band r < 1.5 cm .*wall band r > 1 cm' c.out"
check "the bands relative to the bed's own motion" "grep -q \"^  small spheres' net vertical displacement per cycle relative to the bed's own motion: axis band\" c.out"
check "the bed's own motion and the raw axis - wall beside it" "grep -q '^  the bed.s own motion (mean of all small spheres) .* cm/cycle; without removing it axis - wall ' c.out"
check "the rings" "grep -q '^rings (r from - to \[cm\]: cm/cycle ± se): 0-0.6: ' c.out"
check "the mixing index" "grep -q '^layer mixing 1 - |Spearman rho(layer, height)|: 0\.[0-9]* at cycle 0, ' c.out"
check "the figure decodes and is drawn" "'$png_check' --min-ink 0.05 --min-colours 4 --min-size 1000x750 fig/convection.png"
"$regolith" info a.h5 > i.out
check "info prints the convection" "grep -q '^convection (same-phase snapshots, 5 intervals' i.out && grep -q '^layer mixing' i.out"
# regolith run kept the numbers in /summary/convection; info prints them from there, the same
# numbers the snapshots give now
check "the run file has /summary/convection" "h5ls a.h5/summary | grep -q '^convection *Group'"
check "info reads /summary/convection" "grep -q '^convection (same-phase snapshots, 5 intervals over 5 cycles; from /summary/convection): axis - wall' i.out"
strip() { sed -n -e 's/^convection (.*): axis - wall/axis - wall/p' -e '/^  /p' -e '/^layer mixing/p' "$1"; }
check "the same numbers from /summary as from the snapshots" "[ \"\$(strip i.out)\" = \"\$(strip c.out)\" ] && [ -n \"\$(strip i.out)\" ]"
h5dump -m %.17g -a /summary/convection/convection_cm_cycle a.h5 > h.out 2>&1
check "convection_cm_cycle stored as a double" "grep -q '(0): [-0-9]' h.out"
h5dump -m %.17g -a /summary/convection/v_bed_cm_cycle a.h5 > hb.out 2>&1
check "v_bed_cm_cycle stored (a group without it is from before issue 22 and is measured again)" "grep -q '(0): [-0-9]' hb.out"
"$regolith" info --json a.h5 > i.json
check "info --json has it" "python3 -c 'import json,sys; c=json.load(open(\"i.json\"))[\"convection\"]; assert c[\"intervals\"] == 5 and c[\"axis_minus_wall_se_cm_per_cycle\"] > 0 and c[\"source\"] == \"summary\" and \"v_bed_cm_per_cycle\" in c, c' "
# a sweep's worker keeps them too, and collect tabulates them from /summary/convection (bit for
# bit: the table's %.17g against the attribute's)
cat > sw.ini <<PLAN
[plan]
name = conv-sweep
scene = $tmp/tiny1.ini
seeds = 1
cycles = 6
snapshots = 1
stop = cycles
[axis eps]
keys = material.eps_n
values = 0.5
PLAN
"$regolith" sweep run sw.ini -o sw -j 1 --quiet > sw.out 2>&1
run=$(ls sw/runs/*.h5 2>/dev/null | head -1)
check "the sweep's run file has /summary/convection" "[ -n '$run' ] && h5ls '$run/summary' | grep -q '^convection *Group'"
col=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "convection_cm_cycle") c = i; next } { print $c }' sw/summary.csv)
att=$(h5dump -m %.17g -a /summary/convection/convection_cm_cycle "$run" 2>/dev/null | sed -n 's/^ *(0): //p')
check "collect's convection_cm_cycle is the stored attribute ($col = $att)" "[ -n '$col' ] && [ '$col' = '$att' ]"
# no snapshots
sed 's/^snapshot_every = 2$/snapshot_every = 0/' "$src/tests/pipelines/tiny.ini" > tiny0.ini
"$regolith" run tiny0.ini -o b.h5 --cycles 2 --quiet > b.out 2>&1
"$regolith" scaling convection b.h5 -o fig2 > d.out 2> d.err
rc=$?
check "no snapshots: exit 1, said so" "[ $rc = 1 ] && grep -q 'not measured: 0 snapshot' d.err && [ ! -e fig2 ]"
"$regolith" info b.h5 | grep -q '^convection: not measured (0 snapshot' ; check "info says not measured" "[ $? = 0 ]"
check "no snapshots: no /summary/convection" "! h5ls b.h5/summary | grep -q convection"
"$regolith" scaling convection > /dev/null 2> e1; rc1=$?
"$regolith" scaling convection a.h5 --frobnicate > /dev/null 2> e2; rc2=$?
"$regolith" scaling convection tiny1.ini > /dev/null 2> e3; rc3=$?
"$regolith" scaling convection a.h5 -o > /dev/null 2> e4; rc4=$?
check "usage errors exit 2" "[ $rc1 = 2 ] && [ $rc2 = 2 ] && [ $rc3 = 2 ] && [ $rc4 = 2 ] && grep -q 'not a regolith run file' e3 && grep -q \"unknown option '--frobnicate'\" e2"
"$regolith" scaling convection --help | grep -q '^usage: regolith scaling convection RUN.h5'; check "--help" "[ $? = 0 ]"
echo "$fails failed"
[ "$fails" = 0 ]
