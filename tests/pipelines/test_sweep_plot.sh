#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith sweep plot` on two small sweeps of the tiny --test-size bed (3 cycles: nothing
# surfaces, so every rise cycle is a lower bound):
#  1. a product plan of two axes (a map by default; one seed) and a zip plan of two tied axes
#     (a line against the first axis that varies; two seeds: mean +- se);
#  2. each figure is a PNG that decodes (png_check), of the size the command printed and was
#     asked for (--width/--height), not blank and in colour;
#  3. --y COLUMN (a line over a product plan: one series per value of the other axis),
#     --z COLUMN (a map), --x by key name;
#  4. bad names: --x, --y, --z naming no axis or column, a map asked of a zip plan, a folder
#     that is not a sweep, a sweep not collected, -o that is not .png or is an existing
#     non-PNG file: a clear one-line error naming what there is, exit 2, no file written; -o in
#     a folder that does not exist: one line, exit 1.
# usage: test_sweep_plot.sh REGOLITH PNG_CHECK SOURCE_ROOT
set -u
regolith=$1 png_check=$2 src=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
scene=$src/data/scenes/quick.ini

cat >"$tmp/map.ini" <<EOF
[plan]
name = plot-map
scene = $scene
seeds = 1
stop = surfaced
[axis eps]
keys = material.eps_n, material.eps_t
values = 0.3, 0.7
[axis mu_s]
keys = material.mu_s
values = 0.2, 0.7
EOF
cat >"$tmp/zip.ini" <<EOF
[plan]
name = plot-zip
scene = $scene
seeds = 1..2
stop = cycles
combine = zip
[axis eps]
keys = material.eps_n
values = 0.3, 0.7
[axis mu]
keys = material.mu_s
values = 0.5, 0.6
EOF
for p in map zip; do
  "$regolith" sweep run "$tmp/$p.ini" -o "$tmp/$p" --test-size -j 2 --quiet >"$tmp/run.out" 2>&1 \
    || { fail "sweep run $p: $(tail -5 "$tmp/run.out")"; echo "$n_fail failure(s)"; exit 1; }
done
ok "two sweeps (4 runs each) run and collected"
# the collected tables carry regolith's version and git revision on every row
ver=$("$regolith" version | awk '{print $NF}')
for t in summary points; do
  awk -F, -v v="$ver" 'NR==1 { for (i = 1; i <= NF; i++) { if ($i=="regolith_version") a=i; if ($i=="git_revision") b=i } next }
       !(a && b && $a==v && $b!="") { bad=1 } END { exit bad || !a }' "$tmp/map/$t.csv" \
    && ok "$t.csv: regolith_version ($ver) and git_revision on every row" || fail "$t.csv lacks the version columns: $(head -2 "$tmp/map/$t.csv")"
done

# size: the PNG's IHDR says W x H
png_size() { "$png_check" --min-ink 0 "$1" | sed -n 's/^measure: .*: \([0-9]*\) x \([0-9]*\),.*/\1x\2/p'; }

# 1-2. defaults
"$regolith" sweep plot "$tmp/map" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && [ -f "$tmp/map/plot.png" ] && grep -q "plot.png (1000 x 750 pixels): rise_cycle map over eps and mu_s" "$tmp/out" \
  && ok "default: $(cat "$tmp/out")" || fail "default map: exit $rc: $(cat "$tmp/out" "$tmp/err")"
[ "$(png_size "$tmp/map/plot.png")" = 1000x750 ] && "$png_check" --min-ink 0.05 --min-colours 20 "$tmp/map/plot.png" >/dev/null \
  && ok "the map is a 1000 x 750 PNG with ink and colour" || fail "map PNG: $("$png_check" "$tmp/map/plot.png" 2>&1)"
"$regolith" sweep plot "$tmp/zip" -o "$tmp/zip.png" --width 640 --height 480 >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && grep -q "zip.png (640 x 480 pixels): final_intruder_z_cm against eps$" "$tmp/out" \
  && [ "$(png_size "$tmp/zip.png")" = 640x480 ] && "$png_check" --min-ink 0.02 --min-colours 10 "$tmp/zip.png" >/dev/null \
  && ok "zip plan, stop = cycles: final height against eps, 640 x 480" \
  || fail "zip line: exit $rc: $(cat "$tmp/out" "$tmp/err") $("$png_check" "$tmp/zip.png" 2>&1)"

# 3. chosen columns and axes
"$regolith" sweep plot "$tmp/map" -o "$tmp/series.png" --y rise_speed_cm_s --x material.mu_s >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && grep -q "rise_speed_cm_s against mu_s and eps" "$tmp/out" && [ "$(png_size "$tmp/series.png")" = 1000x750 ] \
  && ok "--y COLUMN --x KEY: $(cat "$tmp/out" | sed "s|$tmp/||g")" || fail "--y column: exit $rc: $(cat "$tmp/out" "$tmp/err")"
"$regolith" sweep plot "$tmp/map" -o "$tmp/z.png" --z final_intruder_z_cm --x mu_s --y eps >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && grep -q "final_intruder_z_cm map over mu_s and eps" "$tmp/out" && "$png_check" --min-colours 50 "$tmp/z.png" >/dev/null \
  && ok "--z COLUMN --x AXIS --y AXIS: a map" || fail "--z map: exit $rc: $(cat "$tmp/out" "$tmp/err")"

# 3b. --x COLUMN: each point at its runs' mean of the column; the numbers printed are the
# table's means (checked here against awk over summary.csv)
"$regolith" sweep plot "$tmp/zip" -o "$tmp/xcol.png" --x run_time_s --y final_intruder_z_cm >"$tmp/out" 2>"$tmp/err"; rc=$?
want=$(awk -F, 'NR==1 { for (i = 1; i <= NF; i++) { if ($i=="run_time_s") t=i; if ($i=="final_intruder_z_cm") z=i; if ($i=="material.eps_n") e=i } next }
  $e==0.3 { n++; st+=$t; sz+=$z } END { printf "run_time_s %.6g +- .*, final_intruder_z_cm %.6g +- .* over %d runs", st/n, sz/n, n }' "$tmp/zip/summary.csv")
[ $rc -eq 0 ] && grep -q "xcol.png (1000 x 750 pixels): final_intruder_z_cm against run_time_s (mean per point)" "$tmp/out" \
  && grep -q "^  point 1 (eps 0.3): $want\$" "$tmp/out" && "$png_check" --min-ink 0.02 --min-colours 4 "$tmp/xcol.png" >/dev/null \
  && ok "--x run_time_s: per-point means as the table's ($(grep 'point 1' "$tmp/out"))" \
  || fail "--x COLUMN: exit $rc, want '$want': $(cat "$tmp/out" "$tmp/err")"

# 4. bad names and files: exit 2, a clear message, nothing written
bad() { # WANT-IN-MESSAGE ARGS...
  local want=$1; shift
  rm -f "$tmp/bad.png"
  "$regolith" sweep plot "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  [ $rc -eq 2 ] && grep -q -- "$want" "$tmp/err" && [ ! -e "$tmp/bad.png" ] && [ ! -s "$tmp/out" ] \
    && ok "$* -> 2: $(head -1 "$tmp/err" | sed "s|$tmp/||g" | cut -c1-150)" \
    || fail "$*: exit $rc, want 2 and '$want': $(cat "$tmp/err")"
}
bad "--x nope: not an axis of this sweep (axes: eps (material.eps_n,material.eps_t), mu_s (material.mu_s); or a numeric column of summary.csv: surfaced," \
  "$tmp/map" -o "$tmp/bad.png" --x nope
bad "--y rise_cycles: not a numeric column of summary.csv nor an axis (columns: surfaced, rise_cycle," \
  "$tmp/map" -o "$tmp/bad.png" --y rise_cycles
bad "--y run_id: not a numeric column" "$tmp/map" -o "$tmp/bad.png" --y run_id
bad "--z nope: not a numeric column of summary.csv (columns: " "$tmp/map" -o "$tmp/bad.png" --z nope
bad "--y mu does not vary independently of eps" "$tmp/zip" -o "$tmp/bad.png" --y mu
bad "--z rise_cycle: a map needs two axes that vary independently" "$tmp/zip" -o "$tmp/bad.png" --z rise_cycle
bad "--x run_time_s is a column: each point at its mean, no map" "$tmp/map" -o "$tmp/bad.png" --x run_time_s --z rise_cycle
bad "--y mu_s: with --x run_time_s (a column), --y is a numeric column" "$tmp/map" -o "$tmp/bad.png" --x run_time_s --y mu_s
bad "unknown option '--colour'" "$tmp/map" -o "$tmp/bad.png" --colour
bad "--width: " "$tmp/map" -o "$tmp/bad.png" --width 10
bad "not a sweep folder" "$tmp" -o "$tmp/bad.png"
"$regolith" sweep run "$tmp/map.ini" -o "$tmp/nocollect" --test-size --slurm-dry-run >/dev/null 2>&1
bad "run \`regolith sweep collect $tmp/nocollect\` first" "$tmp/nocollect" -o "$tmp/bad.png"
bad "the figure is a PNG file" "$tmp/map" -o "$tmp/bad.csv"
cp "$tmp/map/summary.csv" "$tmp/table.png"
bad "exists and is not a PNG file; not replacing it" "$tmp/map" -o "$tmp/table.png"
cmp -s "$tmp/map/summary.csv" "$tmp/table.png" && ok "the non-PNG file is untouched" || fail "a non-PNG -o was overwritten"
# -o in a folder that does not exist: one line naming it, exit 1 (before: PLplot's driver said
# "Can't open" eleven times, then "Too many tries", and its buffers leaked under ASan)
"$regolith" sweep plot "$tmp/map" -o "$tmp/nowhere/x.png" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "nowhere/x.png: cannot write: No such file" "$tmp/err" \
  && ok "-o in a missing folder -> 1: $(sed "s|$tmp/||g" "$tmp/err")" \
  || fail "-o in a missing folder: exit $rc, want 1 and one line: $(head -3 "$tmp/err")"
# an existing PNG is replaced
"$regolith" sweep plot "$tmp/map" -o "$tmp/zip.png" >/dev/null 2>&1 && [ "$(png_size "$tmp/zip.png")" = 1000x750 ] \
  && ok "an existing PNG is replaced" || fail "replacing a PNG"

echo "$n_fail failure(s)"
[ $n_fail -eq 0 ]
