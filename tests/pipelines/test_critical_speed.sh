#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith scaling critical-speed --from DIR ...` (M14 Fig. 9 refitted from sweep tables, every
# run used) on small synthetic summary.csv tables whose answers are known:
#  1. bed a (two folders, merged by --bed a): a_g = 4 pi^2 cm/s^2, d_s = 1 cm, w~ = 1 give a
#     period of 1 s. Speeds D / rise time (D = 10 cm) at A~ = 1..4 and seeds 1..3 are
#     2 (v~ - 0.5) + {0, 0.1, -0.1}: the least-squares line is exactly v = 2 v~ - 1. Seed 3's rows
#     give rise_cycle, not rise_time_s (the fallback: t = k * 2 pi / omega). Seed 4's run did not
#     surface and ended at cycles_run = 0.01 (no t_end_s column: t_end = 0.01 s), a bound of
#     1000 cm/s that the line never reaches: it carries no information, so the censored ML fit
#     equals least squares, v~_c = 0.5, with 13 runs, 1 censored, 4 seeds, and the error
#     max(ML, seed bootstrap). Convection 0.1 (A~ - 0.5) cm/cycle in every run: its zero is 0.5.
#  2. bed b1: --where keeps 2 of 3 rows, both at one (A~, w~) from --set: no series, said.
#  3. the figure is a PNG that decodes; the points table has the Godoy columns (Gamma' =
#     8/pi^2 A~ w~^2, zeta' = sqrt 2 A~ w~) and the tightest bound.
#  4. --opt=VALUE reads as --opt VALUE (--from=DIR ... gives the same fits);
#  5. bad input: a missing table, a missing column, --set of a column, --where of no column,
#     --bed before --from, surfaced not 0/1: exit 2 and a message naming it.
# usage: test_critical_speed.sh REGOLITH PNG_CHECK
set -u
regolith=$1 png_check=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
g=39.478417604357432 # 4 pi^2
head="run_id,plan,shaking.amplitude_ratio,seed,surfaced,rise_time_s,rise_cycle,cycles_run,bed_depth_cm,convection_cm_cycle"
mkdir -p "$tmp/a1" "$tmp/a2" "$tmp/b1"
row() { # id A seed dv time-column?
    awk -v id="$1" -v a="$2" -v s="$3" -v dv="$4" -v tc="$5" 'BEGIN { v = 2 * (a - 0.5) + dv; t = 10 / v;
        printf "%s,p,%s,%s,1,%s,%s,40,10,%.17g\n", id, a, s, tc ? sprintf("%.17g", t) : "nan",
            tc ? "nan" : sprintf("%.17g", t), 0.1 * (a - 0.5) }'
}
{
    echo "$head"
    for a in 1 2; do row r1$a $a 1 0 1; row r2$a $a 2 0.1 1; row r3$a $a 3 -0.1 0; done
    echo "r41,p,1,4,0,nan,nan,0.01,10,0.05"
} >"$tmp/a1/summary.csv"
{
    echo "$head"
    for a in 3 4; do row r1$a $a 1 0 1; row r2$a $a 2 0.1 1; row r3$a $a 3 -0.1 0; done
} >"$tmp/a2/summary.csv"
printf '%s\n' \
    run_id,plan,material.eps_n,seed,surfaced,rise_time_s,rise_cycle,cycles_run,bed_depth_cm \
    s1,q,0.5,1,1,5,nan,30,10 s2,q,0.5,2,0,nan,nan,30,30 s3,q,0.9,1,1,1,nan,30,500 \
    >"$tmp/b1/summary.csv"
args=(scaling critical-speed --from "$tmp/a1" --bed a --set shaking.omega_ratio=1
      --set gravity.magnitude=$g --from "$tmp/a2" --bed a --set shaking.omega_ratio=1
      --set gravity.magnitude=$g --from "$tmp/b1" --where material.eps_n=0.5
      --set shaking.amplitude_ratio=2 --set shaking.omega_ratio=3)
"$regolith" "${args[@]}" -o "$tmp/fig.png" --points "$tmp/p.csv" --fits "$tmp/f.csv" \
    >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc = 0 ] && ok "refit ran" || fail "exit $rc: $(cat "$tmp/err")"
cat "$tmp/out"
col() { awk -F, -v b="$1" -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i }
    NR > 1 && $1 == b { print $k }' "$tmp/f.csv"; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && d <= t) }'; }
v=$(col a v_c) n=$(col a runs) nc=$(col a censored) ns=$(col a seeds) m=$(col a err_method)
near "$v" 0.5 1e-6 && [ "$n/$nc/$ns" = 13/1/4 ] && [ "$m" = max_ml_seed_bootstrap ] &&
    ok "bed a: censored v~_c = $v from $n runs, $nc censored, $ns seeds ($m)" ||
    fail "bed a: v~_c '$v', runs/censored/seeds '$n/$nc/$ns', method '$m'; want 0.5, 13/1/4"
b=$(col a b_cm_s) e=$(col a v_c_err) eml=$(col a v_c_se_ml) eb=$(col a v_c_se_boot)
near "$b" 2 1e-6 && awk -v e="$e" -v a="$eml" -v b="$eb" 'BEGIN { m = a > b ? a : b; exit !(e == m && a > 0 && b > 0) }' &&
    ok "bed a: b = $b cm/s, error $e = max(ML $eml, bootstrap $eb)" ||
    fail "bed a: b '$b', error '$e' ML '$eml' bootstrap '$eb'"
near "$(col a conv_v_c)" 0.5 1e-9 && [ "$(col a conv_runs)" = 13 ] &&
    ok "bed a: convection zero $(col a conv_v_c) from every run" ||
    fail "bed a: convection zero '$(col a conv_v_c)' from '$(col a conv_runs)' runs, want 0.5 from 13"
[ "$(awk -F, '$1 == "b1"' "$tmp/f.csv")" = "" ] && grep -q "^  a, w~ = 1: v~_c = 0.5" "$tmp/out" &&
    ok "bed b1: one point, no series" || fail "bed b1 has a series, or bed a's line is missing"
row=$(awk -F, '$1 == "b1"' "$tmp/p.csv")
IFS=, read -r _ _ _ vo _ gg zg runs up sp _ bound _ <<<"$row"
f=$(awk 'BEGIN { printf "%.15g", 3 * sqrt(980) / (2 * atan2(0, -1)) }') # period 1/f s
near "$sp" 2 1e-12 && near "$bound" "$(awk -v f="$f" 'BEGIN { printf "%.15g", f }')" 1e-9 &&
    [ "$runs/$up" = 2/1 ] && ok "bed b1: --where kept 2 rows: 10 cm / 5 s, bound 30 cm / 30 cycles" ||
    fail "bed b1: runs/surfaced '$runs/$up' speed '$sp' bound '$bound' (want 2/1, 2, $f)"
near "$gg" "$(awk 'BEGIN { printf "%.15g", 8 / (atan2(0, -1) ^ 2) * 2 * 9 }')" 1e-9 &&
    near "$zg" "$(awk 'BEGIN { printf "%.15g", sqrt(2) * 6 }')" 1e-9 && near "$vo" 6 1e-12 &&
    ok "bed b1: v~_osc 6, Gamma' $gg, zeta' $zg" || fail "bed b1 groups: $vo $gg $zg"
if [ -x "$png_check" ]; then
    "$png_check" --min-size 1100x700 --min-colours 4 "$tmp/fig.png" >/dev/null 2>&1 && ok "figure decodes, 1100 x 700, in colour" ||
        fail "figure: $("$png_check" --min-size 1100x700 --min-colours 4 "$tmp/fig.png" 2>&1)"
fi
# --opt=VALUE is --opt VALUE, as for every other command (before: "unknown option '--from'")
eq_args=()
for ((i = 2; i < ${#args[@]}; i += 2)); do eq_args+=("${args[i]}=${args[i + 1]}"); done
"$regolith" scaling critical-speed "${eq_args[@]}" --output="$tmp/fig-eq.png" --fits="$tmp/f-eq.csv" \
    >/dev/null 2>"$tmp/err" && cmp -s "$tmp/f.csv" "$tmp/f-eq.csv" &&
    ok "--from=DIR --bed=a ... --fits=CSV: the same fits" ||
    fail "--opt=VALUE: $(cat "$tmp/err")"
bad() { # want-text args...
    local want=$1
    shift
    "$regolith" scaling critical-speed "$@" -o "$tmp/bad.png" >/dev/null 2>"$tmp/err"
    local rc=$?
    [ $rc = 2 ] && grep -q -- "$want" "$tmp/err" && ok "refused ($want)" ||
        fail "want exit 2 and '$want', got $rc: $(cat "$tmp/err")"
}
bad "cannot read" --from "$tmp/nowhere"
bad "shaking.omega_ratio" --from "$tmp/a1"
bad "it is a column" --from "$tmp/a1" --set shaking.omega_ratio=1 --set shaking.amplitude_ratio=1
bad "no such column" --from "$tmp/a1" --set shaking.omega_ratio=1 --where nothing=1
bad "must follow the --from" --bed x --from "$tmp/a1"
sed -i 's/^r41,p,1,4,0,/r41,p,1,4,2,/' "$tmp/a1/summary.csv"
bad "summary.csv:8: run r41: surfaced must be 0 or 1" --from "$tmp/a1" --set shaking.omega_ratio=1
printf 'run_id,bed_depth_cm\nr,1\n' >"$tmp/b1/summary.csv"
bad "no column 'surfaced'" --from "$tmp/b1"
[ $n_fail = 0 ] && echo "all passed" || echo "$n_fail failed"
exit $((n_fail > 0))
