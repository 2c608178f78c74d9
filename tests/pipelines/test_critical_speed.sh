#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith scaling critical-speed --from DIR ...` (M14 Fig. 9 refitted from sweep tables) on
# small synthetic summary.csv tables whose answers are known:
#  1. bed a (two folders, merged by --bed a): a_g = 4 pi^2 cm/s^2, d_s = 1 cm, w~ = 1 give a
#     period of 1 s, so a run's speed is bed_depth_cm / k. First crossings at k = 10 with
#     depths 10, 30, 50, 70 at A~ = 1..4 lie on v = 2 (v~ - 0.5): v~_c = 0.5 from 4 points.
#     Persistent rises at k = 20 for A~ = 1, 2 only (A~ = 3 did not persist, A~ = 4 has two
#     seeds, one without): a line through 2 points, v~_c = 0.5, se checked against the closed
#     form written out here (w = 1/sigma^2, sigma = v/(k sqrt 12); var = cov00/c1^2 -
#     2 c0 cov01/c1^3 + c0^2 cov11/c1^4).
#  2. bed b1: --where keeps two of three rows (one point, two seeds at k = 10, depths 10 and 30,
#     M14's a_g = 980 by default and w~ = 3: mean 2 f, se f, f = 3 sqrt(980) / 2 pi), --set
#     gives its A~ and w~: one point, so no v~_c, said plainly.
#  3. the figure is a PNG that decodes; the tables have the Godoy columns (Gamma' = 8/pi^2 A~
#     w~^2, zeta' = sqrt 2 A~ w~).
#  4. --opt=VALUE reads as --opt VALUE (--from=DIR ... gives the same fits);
#  5. bad input: a missing table, a missing column, --set of a column, --where of no column,
#     --bed before --from: exit 2 and a message naming it.
# usage: test_critical_speed.sh REGOLITH PNG_CHECK
set -u
regolith=$1 png_check=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
g=39.478417604357432 # 4 pi^2
head="run_id,plan,shaking.amplitude_ratio,seed,bed_depth_cm,rise_cycle_first,rise_cycle_persist,cycles_run"
mkdir -p "$tmp/a1" "$tmp/a2" "$tmp/b1"
printf '%s\n' "$head" r1,p,1,1,10,10,20,30 r2,p,2,1,30,10,20,30 r3,p,3,1,50,10,nan,30 \
    >"$tmp/a1/summary.csv"
printf '%s\n' "$head" r4,p,4,1,70,10,20,30 r5,p,4,2,70,10,nan,30 >"$tmp/a2/summary.csv"
printf '%s\n' \
    run_id,plan,material.eps_n,seed,bed_depth_cm,rise_cycle_first,rise_cycle_persist,cycles_run \
    s1,q,0.5,1,10,10,nan,30 s2,q,0.5,2,30,10,nan,30 s3,q,0.9,1,500,1,nan,30 \
    >"$tmp/b1/summary.csv"
args=(scaling critical-speed --from "$tmp/a1" --bed a --set shaking.omega_ratio=1
      --set gravity.magnitude=$g --from "$tmp/a2" --bed a --set shaking.omega_ratio=1
      --set gravity.magnitude=$g --from "$tmp/b1" --where material.eps_n=0.5
      --set shaking.amplitude_ratio=2 --set shaking.omega_ratio=3)
# b1 is bed "b1" (its folder name: no --bed)
"$regolith" "${args[@]}" -o "$tmp/fig.png" --points "$tmp/p.csv" --fits "$tmp/f.csv" \
    --persist 3 >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc = 0 ] && ok "refit ran" || fail "exit $rc: $(cat "$tmp/err")"
cat "$tmp/out"
field() { awk -F, -v b="$1" -v k="$2" -v c="$3" 'NR > 1 && $1 == b && $2 == k { print $c }' "$tmp/f.csv"; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && d <= t) }'; }
v=$(field a first 4) n=$(field a first 3)
near "$v" 0.5 1e-9 && [ "$n" = 4 ] && ok "bed a, first crossing: v~_c = $v from $n points" ||
    fail "bed a, first crossing: v~_c = '$v' from '$n' points, want 0.5 from 4"
v=$(field a persist 4) n=$(field a persist 3) se=$(field a persist 5)
want_se=$(awk 'BEGIN { k = 20; x1 = 1; x2 = 2; y1 = 10 / k; y2 = 30 / k;
    s1 = y1 / (k * sqrt(12)); s2 = y2 / (k * sqrt(12)); w1 = 1 / s1^2; w2 = 1 / s2^2;
    S = w1 + w2; Sx = w1 * x1 + w2 * x2; Sxx = w1 * x1^2 + w2 * x2^2; D = S * Sxx - Sx^2;
    c00 = Sxx / D; c01 = -Sx / D; c11 = S / D; c1 = (y2 - y1) / (x2 - x1); c0 = y1 - c1 * x1;
    printf "%.12g", sqrt(c00 / c1^2 - 2 * c0 * c01 / c1^3 + c0^2 * c11 / c1^4) }')
near "$v" 0.5 1e-9 && [ "$n" = 2 ] && near "$se" "$want_se" 1e-9 &&
    ok "bed a, persistent: v~_c = $v +- $se from 2 points (closed form $want_se)" ||
    fail "bed a, persistent: v~_c = '$v' +- '$se' from '$n', want 0.5 +- $want_se from 2"
grep -q "^  b1, first crossing: no v~_c: 1 point where every run rose" "$tmp/out" &&
    [ "$(field b1 first 4)" = nan ] && ok "bed b: one point, no v~_c, said plainly" ||
    fail "bed b: want 'no v~_c: 1 point' (got: $(grep '^  b1, first' "$tmp/out"))"
row=$(awk -F, '$1 == "b1"' "$tmp/p.csv")
IFS=, read -r _ _ _ vo _ gg zg runs fr fm fse _ <<<"$row"
f=$(awk 'BEGIN { printf "%.15g", 3 * sqrt(980) / (2 * atan2(0, -1)) }') # M14's a_g, w~ = 3
near "$fm" "$(awk -v f="$f" 'BEGIN { printf "%.15g", 2 * f }')" 1e-9 && near "$fse" "$f" 1e-9 &&
    [ "$runs" = 2 ] && [ "$fr" = 2 ] &&
    ok "bed b: --where kept 2 rows, mean 2 f +- f cm/s (f = 3 sqrt(980)/2 pi = $f)" ||
    fail "bed b: runs '$runs' rose '$fr' mean '$fm' se '$fse', want 2 2 2f f, f = $f"
near "$gg" "$(awk 'BEGIN { printf "%.15g", 8 / (atan2(0, -1) ^ 2) * 2 * 9 }')" 1e-9 &&
    near "$zg" "$(awk 'BEGIN { printf "%.15g", sqrt(2) * 6 }')" 1e-9 && near "$vo" 6 1e-12 &&
    ok "bed b: v~_osc 6, Gamma' $gg, zeta' $zg" || fail "bed b groups: $vo $gg $zg"
row=$(awk -F, '$1 == "a" && $2 == 4' "$tmp/p.csv")
IFS=, read -r _ _ _ _ _ _ _ runs fr fm _ _ fit pr pm _ _ pfit <<<"$row"
[ "$runs" = 2 ] && [ "$fr" = 2 ] && [ "$fit" = 1 ] && [ "$pr" = 1 ] && [ "$pfit" = 0 ] &&
    near "$pm" 3.5 1e-12 && ok "A~ = 4: two seeds merged from a2, persistent point not fitted" ||
    fail "A~ = 4 row: $row"
if [ -x "$png_check" ]; then
    "$png_check" --min-size 1400x650 --min-colours 4 "$tmp/fig.png" >/dev/null 2>&1 && ok "figure decodes, 1400 x 650, in colour" ||
        fail "figure: $("$png_check" --min-size 1400x650 --min-colours 4 "$tmp/fig.png" 2>&1)"
fi
# --opt=VALUE is --opt VALUE, as for every other command (before: "unknown option '--from'")
eq_args=()
for ((i = 2; i < ${#args[@]}; i += 2)); do eq_args+=("${args[i]}=${args[i + 1]}"); done
"$regolith" scaling critical-speed "${eq_args[@]}" --output="$tmp/fig-eq.png" --fits="$tmp/f-eq.csv" \
    --persist=3 >/dev/null 2>"$tmp/err" && cmp -s "$tmp/f.csv" "$tmp/f-eq.csv" &&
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
printf 'run_id,bed_depth_cm\nr,1\n' >"$tmp/b1/summary.csv"
bad "no column 'rise_cycle'" --from "$tmp/b1"
[ $n_fail = 0 ] && echo "all passed" || echo "$n_fail failed"
exit $((n_fail > 0))
