#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# pipelines/scripts/m14-page.py (issue 14) on a small fake campaign: two --test-size sweeps named
# as M14 plans, one collected from an older build (points.csv without the version columns), one
# sweep folder not run yet (not a plan's name), and the other M14 plans not started:
#  1. the page: one section per plan with the plan, the command, the figure (a PNG that decodes),
#     the per-point table (rise cycle, surfaced fraction, final height) and M14's number beside
#     ours where paper_setup.csv has it (92.0 +- 6.7 at the default eps = 0.5); the wall time from
#     the driver's "PLAN done in N s" line; the tables copied, each row with regolith's version
#     and git revision (added to the old points.csv from its summary.csv);
#  2. hand-written text between the markers survives a rerun byte for byte; a block whose plan
#     is gone is kept under "Hand-written text without a place";
#  3. the campaign folder is not written; --out inside it is refused (exit 2).
# usage: test_m14_page.sh REGOLITH PNG_CHECK SOURCE_ROOT
set -u
regolith=$1 png_check=$2 src=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
command -v python3 >/dev/null || { echo "SKIP: no python3"; exit 77; }
page=$src/pipelines/scripts/m14-page.py
camp=$tmp/campaign
mkdir -p "$camp"
cat >"$tmp/eps.ini" <<EOF
[plan]
name = fake-fig04
scene = quick
seeds = 1..2
stop = surfaced
persist = 2
[axis eps]
keys = material.eps_n, material.eps_t
values = 0.5, 0.7
EOF
cat >"$tmp/mu.ini" <<EOF
[plan]
name = fake-fig05
scene = quick
stop = cycles
[axis mu_s]
keys = material.mu_s
values = 0.3, 0.7
EOF
"$regolith" sweep run "$tmp/eps.ini" -o "$camp/fig04-rise-vs-restitution" --test-size -j 2 --quiet >"$tmp/log" 2>&1 \
  && "$regolith" sweep run "$tmp/mu.ini" -o "$camp/fig05-friction-map" --test-size -j 2 --quiet >>"$tmp/log" 2>&1 \
  && "$regolith" sweep run "$tmp/mu.ini" -o "$camp/extra-sweep" --test-size --slurm-dry-run >>"$tmp/log" 2>&1 \
  || { fail "sweeps: $(tail -5 "$tmp/log")"; exit 1; }
# an older collect: points.csv without regolith_version, git_revision
f=$camp/fig05-friction-map/points.csv
awk -F, -v OFS=, '{ NF -= 2; print }' "$f" >"$f.old" && mv "$f.old" "$f"
printf '[18:20:00] worker 1: fig04-rise-vs-restitution\n[18:21:40] worker 1: fig04-rise-vs-restitution done in 100 s\n' >"$camp/driver.log"
before=$(cd "$camp" && find . -type f -exec sha1sum {} + | sort)

out=$tmp/results
n_plans=$(ls "$src"/data/plans/m14/*.ini "$src"/data/plans/m14/reduced/*.ini | xargs -n1 basename | sort -u | wc -l)
# the reference rows the page quotes (../shared/reference is not in a clone: CI has none)
cat > "$tmp/paper_setup.csv" <<'CSV'
id,quantity,value,units,where_in_paper,status_notes
R1,"mean rise cycle, default (10 realisations)",92.0,cycles,§3.1,sigma = 6.7; intruder reaches top after ~90 cycles
R2,"std dev of rise cycle, default",6.7,cycles,§3.1,
CSV
python3 "$page" "$camp" --out "$out" --regolith "$regolith" --source "$src" --reference "$tmp/paper_setup.csv" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 0 ] && grep -q "$((n_plans + 1)) experiments (2 collected)" "$tmp/out" && ok "page: $(cat "$tmp/out" | sed "s|$tmp/||")" \
  || fail "m14-page exit $rc: $(cat "$tmp/out" "$tmp/err")"
R=$out/README.md
for want in "^## fig04-rise-vs-restitution" "^## fig05-friction-map" "^## extra-sweep" \
            "^- \*\*Status:\*\* not collected yet: 0 of 2 runs" \
            "^## fig06-layer-mixing" "^- \*\*Status:\*\* not started" \
            "^- \*\*Plan:\*\* \[\`data/plans/m14/reduced/sec4-bowl.ini\`\]" \
            "^!\[fig04-rise-vs-restitution\](fig04-rise-vs-restitution.png)" \
            "^- \*\*Wall time:\*\* 100 s (0.028 h) by the campaign driver's log" \
            "^| 0.5 | 2 | not surfaced (≥ 3) | 0/2 | — | .* ± .* | 92.0 ± 6.7 cycles (R1, R2) at M14's default ε = 0.5 |" \
            "^| 0.7 | 2 | not surfaced (≥ 3) | 0/2 | — | .* |  |" \
            "^| R1 | mean rise cycle, default (10 realisations) | 92.0 | cycles |" \
            "holding for 2 test cycles in a row" \
            "^| \[fig04-rise-vs-restitution\](#fig04-rise-vs-restitution) | 4 | 0/4 surfaced | 100 s |"; do
  grep -q -- "$want" "$R" || fail "README.md has no line matching '$want'"
done
# Fig. 9 across the beds: refitted from the copied fig04 table (its eps = 0.5 rows, A~ and w~ from
# the plan's scene), one point, so no series and no v~_c, said so
for want in "^## fig09-critical-speed" "^- \*\*Command:\*\* \`regolith scaling critical-speed --from data/results/m14/fig04-rise-vs-restitution --bed default --where material.eps_n=0.5 --set shaking.amplitude_ratio=1 --set shaking.omega_ratio=3 -o data/results/m14/fig09-critical-speed.png" \
            "^| default | 1 | 3 | 3 | 9 | 7.295 | 4.243 | 2 | " "^No series: no bed has runs at 2 or more"; do
  grep -q -- "$want" "$R" || fail "README.md has no Fig. 9 line matching '$want'"
done
[ $n_fail -eq 0 ] && ok "README.md: sections, per-point tables, M14's R1/R2 beside the eps = 0.5 point, wall time, status, Fig. 9"
"$png_check" --min-ink 0.02 "$out/fig04-rise-vs-restitution.png" "$out/fig05-friction-map.png" "$out/fig09-critical-speed.png" >/dev/null \
  && [ ! -e "$out/extra-sweep.png" ] && ok "figures: three PNGs (Fig. 9 too), none for the plan not collected" \
  || fail "figures: $(ls "$out")"
for t in fig04-rise-vs-restitution/summary.csv fig04-rise-vs-restitution/points.csv \
         fig05-friction-map/summary.csv fig05-friction-map/points.csv; do
  awk -F, 'NR==1 { for (i = 1; i <= NF; i++) { if ($i=="regolith_version") a=i; if ($i=="git_revision") b=i } next }
       !(a && b && $a!="" && $b!="") { bad=1 } END { exit bad || !a || NR < 2 }' "$out/$t" \
    || fail "$t: no version and revision on every row: $(head -2 "$out/$t")"
done
cmp -s "$camp/fig04-rise-vs-restitution/summary.csv" "$out/fig04-rise-vs-restitution/summary.csv" \
  && ok "tables copied; the old points.csv got its summary.csv's version and revision" || fail "summary.csv not copied as is"

# 2. hand-written text survives
python3 - "$R" <<'EOF'
import sys
p = sys.argv[1]
s = open(p).read()
s = s.replace("*(the lead's introduction: what was run, on what machine, what is reduced)*\n",
              "Our intro, with | pipes and `code`.\n\nSecond paragraph.\n")
old = s[s.index("<!-- hand: discussion-fig05-friction-map begin -->"):]
old = old[:old.index("<!-- hand: discussion-fig05-friction-map end -->")]
s = s.replace(old, "<!-- hand: discussion-fig05-friction-map begin -->\nWe disagree with Fig. 5 because ...\n")
old = s[s.index("<!-- hand: discussion-extra-sweep begin -->"):]
old = old[:old.index("<!-- hand: discussion-extra-sweep end -->")]
s = s.replace(old, "<!-- hand: discussion-extra-sweep begin -->\nMixing notes.\n")
open(p, "w").write(s)
EOF
python3 "$page" "$camp" --out "$out" --regolith "$regolith" --source "$src" --reference "$tmp/paper_setup.csv" >/dev/null 2>"$tmp/err" || fail "rerun: $(cat "$tmp/err")"
grep -q "^Our intro, with | pipes and \`code\`.$" "$R" && grep -q "^Second paragraph.$" "$R" \
  && grep -q "^We disagree with Fig. 5 because ...$" "$R" && grep -q "^Mixing notes.$" "$R" \
  && [ "$(grep -c "the lead's introduction" "$R")" -eq 0 ] \
  && ok "a rerun keeps the hand-written text between the markers" || fail "hand text lost: $(cat "$R")"
rm -rf "$camp/extra-sweep"
before=$(printf '%s\n' "$before" | grep -v "extra-sweep")
python3 "$page" "$camp" --out "$out" --regolith "$regolith" --source "$src" --reference "$tmp/paper_setup.csv" >/dev/null 2>"$tmp/err" || fail "rerun 2: $(cat "$tmp/err")"
python3 "$page" "$camp" --out "$out" --regolith "$regolith" --source "$src" --reference "$tmp/paper_setup.csv" >/dev/null 2>"$tmp/err" || fail "rerun 3: $(cat "$tmp/err")"
awk '/^## Hand-written text without a place/{s=1} s' "$R" | grep -q "^Mixing notes.$" \
  && [ "$(grep -c "^Mixing notes.$" "$R")" -eq 1 ] && ! grep -q "^## extra-sweep" "$R" \
  && ok "a plan's discussion without its plan is kept under 'without a place' (once)" \
  || fail "orphaned hand text: $(tail -20 "$R")"

# 3. the campaign folder is only read
after=$(cd "$camp" && find . -type f -exec sha1sum {} + | sort)
[ "$before" = "$after" ] && ok "the campaign folder is unchanged" || fail "the campaign folder was written: $(diff <(echo "$before") <(echo "$after") | head)"
python3 "$page" "$camp" --out "$camp/res" --regolith "$regolith" --source "$src" --reference "$tmp/paper_setup.csv" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "inside the campaign folder" "$tmp/err" && [ ! -e "$camp/res" ] \
  && ok "--out inside the campaign -> 2" || fail "--out inside: exit $rc: $(cat "$tmp/err")"

echo "$n_fail failure(s)"
[ $n_fail -eq 0 ]
