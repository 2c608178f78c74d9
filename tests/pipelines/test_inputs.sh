#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Hostile input at the command line (issue 11, the scene/bed half): every case exits 2 at once
# with a message naming the file (and line and key), under a time limit, where the old code
# hung, ran the default scene or silently changed a key:
#  - a directory, /dev/null, an empty file and a run/bed file given as the scene;
#  - NUL bytes, a value that would read back as an inline comment, a line longer than inih's
#    buffer (a long comment is skipped whole: its tail 'seed = 7' is not applied);
#  - derived numbers and sizes out of range (diameter 1e-300, dt 1e-300, k_n 1e300, skin 1e12,
#    radius 1e12) and non-finite gravity schedules, all refused by `scene --check`;
#  - beds with an infinite coordinate (used to hang the neighbour grid), a duplicate id, a
#    layer tag out of range or a NaN clock;
#  - a seed of 2^53 + 1 reaches the bed file exactly.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
bedscene=$src/tests/fuzz/bed.ini
beds=$src/tests/fuzz/regressions/bed
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }
# refused CASE WANT CMD...: exit 2 within 20 s, stderr holding WANT
refused() {
  local what=$1 want=$2; shift 2
  timeout -k 5 20 "$@" > out.txt 2> err.txt; local rc=$?
  if [ $rc = 2 ] && grep -qF -- "$want" err.txt; then echo "ok: $what"; else
    echo "FAIL: $what (exit $rc, want 2 and '$want'):"; head -c 600 err.txt; fails=$((fails+1)); fi
}

refused "a directory as the scene" "is a directory" "$regolith" run "$src/data/scenes" -o x.h5 --quiet
refused "/dev/null as the scene" "/dev/null: the file is empty" "$regolith" run /dev/null -o x.h5 --quiet
: > empty.ini
refused "an empty scene file" "empty.ini: the file is empty" "$regolith" pour empty.ini -o x.h5 --quiet
printf '# nothing\n\n' > comments.ini
refused "a scene of comments only" "no section or key" "$regolith" scene --check comments.ini
refused "a bed file as the scene" "use --bed BED or --resume RUN" "$regolith" run "$beds/issue11-inf.h5" -o x.h5 --quiet
refused "a bed file to scene --check" "this is an HDF5 file" "$regolith" scene --check "$beds/issue11-id.h5"
printf '[scene]\nna\0me = x\n' > nul.ini
refused "a NUL byte" "nul.ini:2: a NUL byte" "$regolith" scene --check nul.ini
printf '[scene]\nname =;x\n' > semi.ini
refused "name =;x" "semi.ini:2: [scene] name" "$regolith" scene --check semi.ini
printf '[gravity]\nkind = schedule\nschedule =;0 0 0 0 -980\n' > sched.ini
refused "schedule =;..." "sched.ini:3: [gravity] schedule" "$regolith" run sched.ini -o x.h5 --quiet
{ cat "$bedscene"; printf '[stop]\ncycles = 1 %0300d\n' 0; } > longline.ini
refused "a 300-byte key line" "longline.ini:11: the line is 311 characters long" "$regolith" scene --check longline.ini

for kv in "particles diameter 1e-300" "numerics dt 1e-300" "numerics k_n 1e300" \
          "numerics skin 1e12" "container radius 1e12"; do
  set -- $kv
  printf '[%s]\n%s = %s\n' "$1" "$2" "$3" > d.ini
  refused "scene --check refuses $1.$2 = $3" "d.ini:2: [$1] $2" "$regolith" scene --check d.ini
done
for sc in "0 0 0 0 nan" "0 inf 0 0 -980" "0 0 0 0 -980; 1 0 0 0 -inf"; do
  printf '[gravity]\nkind = schedule\nschedule = %s\n' "$sc" > g.ini
  refused "schedule '$sc'" "g.ini:3: [gravity] schedule" "$regolith" scene --check g.ini
done

# beds that must be refused (made from a bed of tests/fuzz/bed.ini, checksums intact)
refused "a bed with an infinite coordinate (used to hang)" "non-finite or absurd position" \
  "$regolith" run "$bedscene" --bed "$beds/issue11-inf.h5" --cycles 1 -o r.h5 --quiet
refused "a bed with a 1e300 coordinate" "non-finite or absurd position" \
  "$regolith" run "$bedscene" --bed "$beds/issue11-huge.h5" --cycles 1 -o r.h5 --quiet
refused "a bed with a duplicate id" "used twice" \
  "$regolith" run "$bedscene" --bed "$beds/issue11-id.h5" --cycles 1 -o r.h5 --quiet
refused "a bed with a layer tag out of range" "layer tag 99" \
  "$regolith" run "$bedscene" --bed "$beds/issue11-layer.h5" --cycles 1 -o r.h5 --quiet
refused "a bed with a NaN clock" "the clock reads nan" \
  "$regolith" run "$bedscene" --bed "$beds/issue11-time.h5" --cycles 1 -o r.h5 --quiet

# the tail of a long comment is not a key; a seed of 2^53 + 1 is kept exactly
{ cat "$bedscene"; printf '# %0300d seed = 7\n' 0; } > longcomment.ini
timeout 60 "$regolith" pour longcomment.ini -o lc.h5 --quiet > /dev/null 2>&1
check "a long comment's tail 'seed = 7' is not applied" \
  "h5dump -a /seed lc.h5 2>/dev/null | grep -q '(0): 1\$'"
{ sed '/^\[scene\]/a seed = 9007199254740993' "$bedscene"; } > bigseed.ini
timeout 60 "$regolith" pour bigseed.ini -o bs.h5 --quiet > /dev/null 2>&1
check "seed 2^53 + 1 reaches the bed exactly" \
  "h5dump -a /seed bs.h5 2>/dev/null | grep -q '(0): 9007199254740993\$'"

echo "$fails failed"
[ $fails = 0 ]
