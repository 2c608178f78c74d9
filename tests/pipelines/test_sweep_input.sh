#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# What a sweep takes from its inputs (issue 24 items 4, 7, 9, 10, 11), all without running a
# simulation (folders are prepared with --slurm-dry-run, about a second in all):
#  1. plan text that would break a table or a manifest is refused with FILE:LINE, exit 2: a
#     quote in the plan name, a TAB in an axis name, a quote in a value, empty list fields
#     (0.5,,0.7 and seeds = 1,,2), a NUL byte (which swallowed the next line);
#  2. axes: stop.surface_rule on a scene that leaves it at its default expands (was "out of
#     memory"); shaking.amplitude_ratio on the Tancredi scene (amplitude in cm) is refused at
#     the axis' keys line; a value failing the scene's validation and two points giving one
#     scene name the plan's line; more runs than the cap is a plan error naming the count and
#     the cap (the old cap needed ~18 GB: run here under a 1.5 GB address-space limit);
#  3. Slurm scripts of a folder named with a quote, $( ), %, a backslash and a blank pass
#     `bash -n`, have no line but the exec that is not a comment, give the folder back whole as
#     one argument, and escape % as %% in --output; a newline in the folder, --partition, --time
#     or --sbatch-arg is refused, exit 2;
#  4. the manifest: a run id that is a path (../../x) and a point index of 2^64-1 are refused
#     naming the line; `sweep task D 2^62 --chunk 4` is out of range (it wrapped to runs 0-3);
#     status prints a .failed file's control bytes escaped; `sweep plot` with nothing measured
#     exits 1; critical-speed --set refuses a repeated and an unknown key;
#  5. (item 8) a bed whose scene string says 4 GB (tests/fuzz/regressions/bed/
#     string-length-4gib.h5, the seed bed with one size field changed) is refused naming the
#     limit, under a 1 GB address-space limit (it was allocated and filled: 4.2 GB of RSS).
# usage: test_sweep_input.sh REGOLITH SOURCE_ROOT
set -u
regolith=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
# expect RC WANT-IN-STDERR WHAT -- CMD...: exit RC and a line matching WANT on stderr
expect() {
  local rc=$1 want=$2 what=$3
  shift 4
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ $got -ne "$rc" ]; then fail "$what: exit $got, want $rc: $(head -c 600 "$tmp/err")"
  elif ! grep -q -- "$want" "$tmp/err"; then fail "$what: no '$want' in: $(head -c 600 "$tmp/err")"
  else ok "$what"; fi
}
# limited KB CMD...: CMD under an address-space limit (not under ASan, which reserves terabytes
# of shadow memory; the sanitized build checks the same messages without it)
if grep -q __asan_init "$regolith" 2>/dev/null; then limited() { shift; "$@"; }
else limited() { (ulimit -v "$1"; shift; exec "$@"); }; fi
plan() { # FILE NAME AXIS-NAME VALUES [SEEDS]
  printf '[plan]\nname = %s\nscene = quick\n%s[axis %s]\nkeys = material.eps_n\nvalues = %s\n' \
    "$2" "${5:+seeds = $5
}" "$3" "$4" >"$1"
}

# 1. plan text
plan "$tmp/q.ini" 'a"b' e 0.5
expect 2 'q.ini:2: \[plan\] name: .*quotes' "a quote in the plan name" -- "$regolith" sweep plan "$tmp/q.ini"
plan "$tmp/t.ini" n "$(printf 'e\tx')" 0.5
expect 2 't.ini:4: \[axis ?\]: the axis name: TAB' "a TAB in an axis name" -- "$regolith" sweep plan "$tmp/t.ini"
plan "$tmp/v.ini" n e '0.5, "x'
expect 2 'v.ini:6: \[axis e\] values: value 2: .*quotes' "a quote in a value" -- "$regolith" sweep plan "$tmp/v.ini"
plan "$tmp/e.ini" n e '0.5,,0.7'
expect 2 'e.ini:6: \[axis e\] values: a value must have' "0.5,,0.7" -- "$regolith" sweep plan "$tmp/e.ini"
plan "$tmp/s.ini" n e 0.5 '1,,2'
expect 2 "s.ini:4: \[plan\] seeds: .*got ''" "seeds = 1,,2" -- "$regolith" sweep plan "$tmp/s.ini"
printf '[plan]\nname = n\nscene = quick\n[axis e]\nkeys = material.eps_n\x00\nvalues = 0.5\n' >"$tmp/z.ini"
expect 2 'z.ini:5: \[?\]: a NUL byte' "a NUL byte in a plan" -- "$regolith" sweep plan "$tmp/z.ini"

# 2. axes that could not apply, expansion errors, the cap
printf '[plan]\nname = sr\nscene = quick\n[axis rule]\nkeys = stop.surface_rule\nvalues = median, local\n' >"$tmp/sr.ini"
if "$regolith" sweep plan "$tmp/sr.ini" --test-size --runs >"$tmp/out" 2>"$tmp/err" &&
   [ "$(grep -c '^  run r' "$tmp/out")" = 2 ]; then ok "a stop.surface_rule axis on a scene at its default expands"
else fail "stop.surface_rule axis: $(cat "$tmp/err" "$tmp/out" | head -c 600)"; fi
printf '[plan]\nname = ta\nscene = tancredi\n[axis a]\nkeys = shaking.amplitude_ratio\nvalues = 0.5, 1\n' >"$tmp/ta.ini"
expect 2 "ta.ini:5: \[axis a\] keys: 'shaking.amplitude_ratio' cannot apply: .*amplitude = 30 cm" \
  "shaking.amplitude_ratio on tancredi" -- "$regolith" sweep plan "$tmp/ta.ini"
plan "$tmp/bad.ini" n e '0.5, 7'
expect 2 'bad.ini:6: \[axis e\] values: point 2 (material.eps_n = 7) fails' "a value failing validation names the plan's line" \
  -- "$regolith" sweep plan "$tmp/bad.ini"
printf '[plan]\nname = d\nscene = quick\ncombine = zip\n[axis e]\nkeys = material.eps_n\nvalues = 0.5, 0.50\n' >"$tmp/dup.ini"
expect 2 'dup.ini:7: \[axis e\] values: points 1 and 2 give the same scene' "duplicate ids name the plan's line" \
  -- "$regolith" sweep plan "$tmp/dup.ini" --test-size
printf '[plan]\nname = big\nscene = quick\nseeds = 1..2\n[axis e]\nkeys = material.eps_n\nvalues = 0.000001:1:0.000001\n[axis m]\nkeys = material.mu_s\nvalues = 0.1, 0.2\n' >"$tmp/big.ini"
expect 2 'big.ini:4: \[plan\]: 4000000 runs .*more than the 1000000 a plan may have' "10^6 points x 2 values x 2 seeds" \
  -- limited 1500000 "$regolith" sweep plan "$tmp/big.ini"

# 3. Slurm scripts
plan "$tmp/p.ini" sl e '0.5, 0.7'
hostile="$tmp/a b'\"\$(touch $tmp/pwned)%j\\x#y"
if "$regolith" sweep run "$tmp/p.ini" --test-size -o "$hostile" --slurm-dry-run --partition 'de"bug' \
     --time 1:00:00 --sbatch-arg=--mem=1G >"$tmp/dry" 2>"$tmp/err"; then
  before=$n_fail
  bash -n "$tmp/dry" || fail "the dry-run scripts do not pass bash -n"
  n_cmd=$(grep -v '^#' "$tmp/dry" | grep -c -v '^$')
  [ "$n_cmd" = 2 ] || fail "the scripts have $n_cmd non-comment lines, want 2 (the execs): $(grep -v '^#' "$tmp/dry")"
  grep -q '^#SBATCH --output=".*%%j\\\\x#y/logs/slurm-%A_%a.out"$' "$tmp/dry" || fail "--output not quoted with %%: $(grep output "$tmp/dry")"
  grep -q '^#SBATCH --partition="de\\"bug"$' "$tmp/dry" || fail "--partition not quoted: $(grep partition "$tmp/dry")"
  line=$(grep -m1 '^exec ' "$tmp/dry" | sed "s|^exec '[^']*'|printf '%s\\\\n'|")
  got=$(SLURM_ARRAY_TASK_ID=0 bash -c "$line" | sed -n 3p)
  [ "$got" = "$hostile" ] || fail "the exec line gives the folder as '$got'"
  [ -e "$tmp/pwned" ] && fail "a script ran the folder name's \$( )"
  [ $n_fail = "$before" ] && ok "Slurm scripts of a hostile folder name: bash -n, one command each, quoted, %% escaped"
else
  fail "--slurm-dry-run with a hostile folder: $(cat "$tmp/err")"
fi
nl=$'x\ntouch pwned'
expect 2 "the output folder has a newline" "a newline in the folder" -- "$regolith" sweep run "$tmp/p.ini" --test-size -o "$tmp/$nl" --slurm-dry-run
expect 2 "\-\-partition has a newline" "a newline in --partition" -- "$regolith" sweep run "$tmp/p.ini" --test-size -o "$tmp/d2" --slurm-dry-run --partition "$nl"
expect 2 "\-\-time has a newline" "a newline in --time" -- "$regolith" sweep run "$tmp/p.ini" --test-size -o "$tmp/d2" --slurm-dry-run --time "$nl"
expect 2 "\-\-sbatch-arg has a newline" "a newline in --sbatch-arg" -- "$regolith" sweep run "$tmp/p.ini" --test-size -o "$tmp/d2" --slurm-dry-run --sbatch-arg "$nl"

# 4. the manifest, task, status, plot, critical-speed --set
d=$tmp/d
"$regolith" sweep run "$tmp/p.ini" --test-size -o "$d" --slurm-dry-run >/dev/null 2>&1 || fail "preparing $d"
cp "$d/sweep.tsv" "$tmp/tsv"
awk -F'\t' 'BEGIN{OFS="\t"} $1=="run" && $2=="1" {$3="../../x"} {print}' "$tmp/tsv" >"$d/sweep.tsv"
expect 2 'sweep.tsv:6: malformed manifest line: the run id' "a run id that is a path" -- "$regolith" sweep task "$d" 0
awk -F'\t' 'BEGIN{OFS="\t"} $1=="run" && $2=="1" {$4="18446744073709551615"} {print}' "$tmp/tsv" >"$d/sweep.tsv"
expect 2 'sweep.tsv:6: malformed manifest line: the point index' "a point index of 2^64-1" -- "$regolith" sweep status "$d"
cp "$tmp/tsv" "$d/sweep.tsv"
expect 2 'INDEX 4611686018427387904 is past the 2 runs' "task 2^62 --chunk 4" -- "$regolith" sweep task "$d" 4611686018427387904 --chunk 4
id=$(awk -F'\t' '$1=="run" {print $3; exit}' "$d/sweep.tsv")
printf 'boom\033[2J\033]0;owned\007 \xff\n\033[31mlog\n' >"$d/state/$id.failed"
"$regolith" sweep status "$d" >"$tmp/out" 2>&1
if grep -q $'\033' "$tmp/out"; then fail "status prints a .failed file's raw escape bytes"
elif grep -q 'boom\\x1b\[2J\\x1b\]0;owned\\x07 \\xff' "$tmp/out"; then ok "status escapes a .failed file's bytes"
else fail "status: $(grep failed "$tmp/out")"; fi
rm "$d/state/$id.failed"
"$regolith" sweep collect "$d" >/dev/null 2>&1
expect 1 'no run of .* measured anything' "sweep plot with nothing measured" -- "$regolith" sweep plot "$d" -o "$tmp/f.png"
[ -e "$tmp/f.png" ] && fail "sweep plot left a figure of nothing"
expect 2 'given twice' "critical-speed --set twice" -- "$regolith" scaling critical-speed --from "$d" \
  --set shaking.omega_ratio=3 --set shaking.omega_ratio=4 -o "$tmp/c.png"
expect 2 'not a key the fit reads' "critical-speed --set unknown" -- "$regolith" scaling critical-speed --from "$d" \
  --set shaking.omga_ratio=3 -o "$tmp/c.png"

# 5. sizes read from a file
expect 2 'scene: a string of 4294967040 bytes: more than the limit for a string (16777216 bytes)' \
  "a bed's 4 GB string length" -- limited 1000000 "$regolith" run quick \
  --bed "$src/tests/fuzz/regressions/bed/string-length-4gib.h5" -o "$tmp/run.h5"

[ $n_fail -eq 0 ] || { echo "$n_fail failure(s)" >&2; exit 1; }
