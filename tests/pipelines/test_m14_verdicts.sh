#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# pipelines/scripts/m14-verdicts.py (issue 22 item 8) on fake committed rows with known answers:
#  1. five default-set-up seeds whose first crossings average 92 (M14 R1: 92.0 +- 6.7) agree;
#     the same at 120 disagree; three seeds are not decided; an unsurfaced seed leaves it
#     undecided (a lower bound);
#  2. a bed depth of 22.8 cm against M14's "just under 22" agrees within the 10 % rule;
#  3. critical-speed fits near 1 for the four beds agree with v~_c ~ 1, one alone does not
#     decide, one at 2.0 +- 0.2 disagrees;
#  4. an unreadable table is exit 2 with its name.
# usage: test_m14_verdicts.sh SOURCE_ROOT
set -u
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
py=/usr/bin/python3; [ -x $py ] || py=python3
script=$src/pipelines/scripts/m14-verdicts.py
cat > "$tmp/ref.csv" <<'CSV'
id,quantity,value,units,where_in_paper,status_notes
S11,bed height after fill (1800+1),just under 22,cm,§2.2,
R1,"mean rise cycle, default (10 realisations)",92.0,cycles,§3.1,sigma = 6.7
O7,critical conditions (summary),Gamma~ >~ 1 AND v~_osc >~ v~_c ~ 1,-,§3.3,
CSV
rows() { # DIR N RISE... : a fig04 table of N seeds at eps 0.5 with the given rise cycles
  local d=$1/fig04-restitution n=$2; shift 2; mkdir -p "$d"
  echo "run_id,plan,material.eps_n,seed,surfaced,rise_cycle,bed_depth_cm,cycles_run" > "$d/summary.csv"
  for s in $(seq 1 "$n"); do
    local rc=$1; shift
    if [ "$rc" = nan ]; then echo "r$s,p,0.5,$s,0,nan,22.8,150" >> "$d/summary.csv"
    else echo "r$s,p,0.5,$s,1,$rc,22.8,150" >> "$d/summary.csv"; fi
  done
}
line() { "$py" "$script" --results "$1" --reference "$tmp/ref.csv" | grep "^| $2 |"; }
rows "$tmp/a" 5 86 90 92 94 98
line "$tmp/a" R1 | grep -q '\*\*agree\*\*' && ok "R1: 92 +- 2 over 5 seeds agrees" || fail "R1 agree: $(line "$tmp/a" R1)"
rows "$tmp/b" 5 116 120 122 118 124
line "$tmp/b" R1 | grep -q '\*\*disagree\*\*' && ok "R1: 120 disagrees" || fail "R1 disagree: $(line "$tmp/b" R1)"
rows "$tmp/c" 3 90 92 94
line "$tmp/c" R1 | grep -q '\*\*not decided\*\*' && ok "R1: 3 seeds not decided" || fail "R1 3 seeds: $(line "$tmp/c" R1)"
rows "$tmp/d" 5 90 92 94 96 nan
line "$tmp/d" R1 | grep -q '\*\*not decided\*\*.*lower' && ok "R1: an unsurfaced seed: not decided (lower bound)" || fail "R1 unsurfaced: $(line "$tmp/d" R1)"
line "$tmp/a" S11 | grep -q '\*\*agree\*\*' && ok "S11: 22.8 cm agrees with just under 22 (10 %)" || fail "S11: $(line "$tmp/a" S11)"
mkdir -p "$tmp/a/fig09-critical-speed"
printf 'bed,series_key,series_value,runs,censored,seeds,v_c,v_c_err\ndefault,amplitude_ratio,1,21,6,3,1.1,0.2\n' > "$tmp/a/fig09-critical-speed/fits.csv"
line "$tmp/a" O7 | grep -q '\*\*not decided\*\*' && ok "O7: one bed's 1.1 +- 0.2 does not decide" || fail "O7 one bed: $(line "$tmp/a" O7)"
for b in shallow deep wide; do printf '%s,amplitude_ratio,1,21,6,3,0.9,0.2\n' $b >> "$tmp/a/fig09-critical-speed/fits.csv"; done
line "$tmp/a" O7 | grep -q '\*\*agree\*\*' && ok "O7: four beds near 1 agree" || fail "O7 agree: $(line "$tmp/a" O7)"
printf 'bed,series_key,series_value,runs,censored,seeds,v_c,v_c_err\ndefault,amplitude_ratio,1,21,6,3,2.0,0.2\n' > "$tmp/a/fig09-critical-speed/fits.csv"
line "$tmp/a" O7 | grep -q '\*\*disagree\*\*' && ok "O7: 2.0 +- 0.2 disagrees" || fail "O7 disagree: $(line "$tmp/a" O7)"
mkdir -p "$tmp/e/fig04-restitution"; printf 'run_id,seed\n"r1,1\n' > "$tmp/e/fig04-restitution/summary.csv"
printf '\xff\xfe\n' > "$tmp/e/fig04-restitution/summary.csv"
"$py" "$script" --results "$tmp/e" --reference "$tmp/ref.csv" > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q 'fig04-restitution/summary.csv' "$tmp/err" && ok "an unreadable table: exit 2 naming it" || fail "bad table: exit $rc: $(cat "$tmp/err")"
echo "$n_fail failed"
[ $n_fail -eq 0 ]
