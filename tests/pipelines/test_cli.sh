#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The command line as a hostile user types it (issue 11, items 2 and 6 and the output checks):
#  - every numeric option of run, pour, render and report is parsed strictly, with a message
#    naming the option and exit 2 (--cycles 1e30 ran 0 steps and exited 0, --steps ' -1' was
#    2^64 - 1, --seed '' was 0, --threads 1025 exited 2 without a word);
#  - -o never destroys an input (run Q --bed BED -o BED, run Q -o Q, pour Q -o Q; a symlink or
#    hard link to an input too), never replaces a file regolith did not write without --force,
#    nor the checkpoint of an interrupted run;
#  - output paths are checked before any work: -o '', -o ., a missing or read-only folder;
#  - render --cycle / --time / --frame past the end of the run say so.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
tmp=$(mktemp -d); trap 'umount "$tmp/ro" 2>/dev/null; chmod -R u+w "$tmp"; rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }
cp "$src/tests/pipelines/tiny.ini" q.ini
"$regolith" pour q.ini -o bed.h5 --quiet > /dev/null 2>&1 || { echo "FAIL: pour"; exit 1; }
cp q.ini q.orig; cp bed.h5 bed.orig
"$regolith" run q.ini --bed bed.h5 -o run.h5 --quiet --steps 2000 > /dev/null 2>&1
[ -f run.h5 ] || { echo "FAIL: a short run"; exit 1; }

# usage: "NAME" EXPECTED-MESSAGE-REGEX ARGS... ; exit 2, the message, no output file left
refused() {
  local name=$1 re=$2; shift 2
  rm -f out.h5
  # bounded: before the fix --steps ' -1' ran 2^64 - 1 steps (the helpers run, rend and rep
  # are exported functions, so the bounded shell can call them)
  timeout 60 bash -c '"$@"' bash "$@" > msg.out 2>&1; local rc=$?
  if [ $rc = 2 ] && grep -Eq -- "$re" msg.out && [ ! -e out.h5 ]; then echo "ok: $name"
  else echo "FAIL: $name (exit $rc: $(head -c 300 msg.out))"; fails=$((fails+1)); fi
}
export regolith
run() { "$regolith" run q.ini --bed bed.h5 -o out.h5 --quiet "$@"; }
export -f run
refused "--cycles 1e30 is out of range" "--cycles: 1e30 is out of range" run --cycles 1e30
refused "--cycles 0" "--cycles: must be > 0" run --cycles 0
refused "--cycles inf" "--cycles: expects a number" run --cycles inf
refused "--cycles 0x10" "--cycles: expects a number" run --cycles 0x10
refused "--cycles '2 '" "--cycles: expects a number" run --cycles '2 '
refused "--steps ' -1'" "--steps: expects a whole number" run --steps ' -1'
refused "--steps -1" "--steps: expects a whole number" run --steps -1
refused "--steps 0" "--steps: 0 is out of range" run --steps 0
refused "--steps 1.5" "--steps: expects a whole number" run --steps 1.5
refused "--steps 1e3" "--steps: expects a whole number" run --steps 1e3
refused "--steps 2^64" "--steps: 18446744073709551616 is too large" run --steps 18446744073709551616
refused "--seed ''" "--seed: expects a whole number .* got ''" run --seed ''
refused "--seed 1x" "--seed: expects a whole number" run --seed 1x
refused "--threads 1025 says why" "--threads: 1025 is out of range \(0 to 1024\)" run --threads 1025
refused "--threads -1" "--threads: expects a whole number" run --threads -1
refused "--checkpoint-minutes -1" "--checkpoint-minutes: -1 is out of range" run --checkpoint-minutes -1
refused "--checkpoint-steps x" "--checkpoint-steps: expects a whole number" run --checkpoint-steps x
sed 's/^cycles = 24/cycles = 1e30/' q.ini > huge.ini
refused "[stop] cycles = 1e30 is refused, not cast to a step count" "\[stop\] cycles.*1e\+30.* steps" "$regolith" run huge.ini --bed bed.h5 -o out.h5 --quiet
refused "pour --seed -3" "--seed: expects a whole number" "$regolith" pour q.ini -o out.h5 --seed -3
refused "--resume with --bed" "--resume continues a run as it was started" "$regolith" run --resume x.ckpt --bed bed.h5
# a seed is an integer: 2^53 + 1 survives (a double would make it 2^53)
"$regolith" pour q.ini -o big.h5 --seed 9007199254740993 --quiet > /dev/null 2>&1
check "--seed 2^53+1 is kept exactly" "h5dump -a /seed big.h5 | grep -q 9007199254740993"

refused "run Q --bed BED -o BED" "-o bed.h5: is the input bed.h5" "$regolith" run q.ini --bed bed.h5 -o bed.h5 --quiet
refused "run Q -o Q" "-o q.ini: is the input q.ini" "$regolith" run q.ini -o q.ini --quiet
refused "pour Q -o Q" "-o q.ini: is the input q.ini" "$regolith" pour q.ini -o q.ini --quiet
refused "run -o Q even with --force" "is the input q.ini" "$regolith" run q.ini -o q.ini --force --quiet
ln -s q.ini link.ini; ln bed.h5 hard.h5
refused "pour -o a symlink to the scene" "-o link.ini: is the input q.ini" "$regolith" pour q.ini -o link.ini --quiet
refused "run -o a hard link to the bed" "-o hard.h5: is the input bed.h5" "$regolith" run q.ini --bed bed.h5 -o hard.h5 --quiet
refused "resume -o the checkpoint" "is the input" "$regolith" run --resume bed.h5 -o bed.h5 --quiet
check "the inputs are intact" "cmp -s q.ini q.orig && cmp -s bed.h5 bed.orig"
echo 'my notes' > notes.h5
refused "an existing file that is not ours is not replaced" "-o notes.h5: exists and is not a file regolith wrote; it is not replaced without --force" "$regolith" run q.ini --bed bed.h5 -o notes.h5 --quiet --steps 100
refused "a bed is not replaced by a run" "-o big.h5: exists and is a regolith bed file" "$regolith" run q.ini --bed bed.h5 -o big.h5 --quiet --steps 100
refused "a run file is not replaced by a bed" "-o run.h5: exists and is a regolith run file" "$regolith" pour q.ini -o run.h5 --quiet
check "those files are intact" "[ \"\$(cat notes.h5)\" = 'my notes' ] && h5dump -a /kind big.h5 | grep -q 'regolith bed'"
"$regolith" run q.ini --bed bed.h5 -o notes.h5 --quiet --steps 100 --force > /dev/null 2>&1; rc=$?
check "--force replaces a file that is not ours" "[ $rc = 0 ] && \"$regolith\" info notes.h5 > /dev/null 2>&1"
"$regolith" run q.ini --bed bed.h5 -o run.h5 --quiet --steps 100 > /dev/null 2>&1; rc=$?
check "a run file of ours is replaced without --force" "[ $rc = 0 ]"
touch k.h5.ckpt
refused "an interrupted run's checkpoint is not overwritten" "k.h5.ckpt exists: an interrupted run" "$regolith" run q.ini --bed bed.h5 -o k.h5 --quiet --steps 100
refused "-o /dev/null" "-o /dev/null: exists and is not a regular file" "$regolith" run q.ini --bed bed.h5 -o /dev/null --quiet --steps 100

# output paths checked before any work (the pour of q.ini takes a second: these answer at once)
refused "-o ''" "-o: the output path is empty" "$regolith" run q.ini -o '' --quiet
refused "-o ." "-o \.: is a folder" "$regolith" run q.ini -o . --quiet
refused "-o dir/" "-o sub/: is a folder" "$regolith" run q.ini -o sub/ --quiet
refused "-o in a missing folder" "-o nodir/x.h5: the folder nodir does not exist" "$regolith" run q.ini -o nodir/x.h5 --quiet
refused "pour -o in a missing folder" "the folder nodir does not exist" "$regolith" pour q.ini -o nodir/x.h5 --quiet
mkdir ro
if [ "$(id -u)" = 0 ]; then mount -t tmpfs -o ro,size=64k tmpfs ro 2>/dev/null && how="a read-only tmpfs" || how=""
else chmod 555 ro; how="a folder without write permission"; fi
if [ -n "$how" ]; then
  refused "-o in a read-only folder ($how)" "-o ro/x.h5: the folder ro cannot be written" "$regolith" run q.ini -o ro/x.h5 --quiet
  refused "pour -o in a read-only folder ($how)" "the folder ro cannot be written" "$regolith" pour q.ini -o ro/x.h5 --quiet
else echo "skip: no read-only folder could be made here"; fi
check "nothing was poured for the refused runs" "[ ! -e results ]"

# render: the selectors past the end of the run
rend() { "$regolith" render run.h5 --width 64 --height 64 -o out.png --quiet "$@"; }
export -f rend
"$regolith" run q.ini --bed bed.h5 -o run.h5 --quiet --cycles 4 > /dev/null 2>&1
refused "render --cycle 999 past the end" "--cycle 999: past the end of the run; its 3 snapshots cover cycles 0 ... 4" rend --cycle 999
refused "render --time 1e9 past the end" "--time 1e\+09: past the end of the run" rend --time 1e9
refused "render --time -1 before the start" "--time -1: before the start of the run" rend --time -1
refused "render --frame 3 past the end" "--frame 3: past the end; the file has snapshots 0 ... 2" rend --frame 3
refused "render --frame 1.5" "--frame: expects a whole number" rend --frame 1.5
refused "render --width 10.5" "--width: expects a whole number from 1 to 16384" rend --width 10.5
refused "render --level 10" "--level: 10 is out of range" rend --level 10
refused "render --fps 2.5" "--fps: expects a whole number" rend --fps 2.5
refused "render --window with inf" "--window wants" rend --window -inf,inf,0,1
rend --cycle 4.4 > /dev/null 2>&1; rc=$?
check "render --cycle within half a snapshot interval of the end renders the last" "[ $rc = 0 ] && [ -s out.png ]"
rm -f out.png

# report
rep() { "$regolith" report itokawa -o rep "$@"; }
export -f rep
refused "report --eta 0x1p-3" "--eta must be a number" rep --eta 0x1p-3
refused "report --eta ' 1e-4'" "--eta must be a number" rep --eta ' 1e-4'
refused "report --grain 1e400m" "--grain must be a positive length" rep --grain 1e400m
refused "report --rise-law 0.1,nan" "--rise-law needs" rep --rise-law 0.1,nan

# one parser for every command (issue 13): --opt=value everywhere, no abbreviations, one line
# for an unknown option with a hint (before: run --cycle 3 ran as --cycles 3, render rejected
# --frame=1, an unknown option printed the whole usage)
refused "run --cycle is not taken for --cycles" "unknown option '--cycle' \(did you mean --cycles\?\); see regolith run --help" run --cycle 3
check "an unknown option is one line" "[ \$(wc -l < msg.out) = 1 ]"
refused "render --cycl is not taken for --cycle" "unknown option '--cycl' \(did you mean --cycle\?\)" rend --cycl 3
refused "report --grains" "unknown option '--grains' \(did you mean --grain\?\)" rep --grains 1cm
refused "pour --sed" "unknown option '--sed' \(did you mean --seed\?\)" "$regolith" pour q.ini -o out.h5 --sed 3
refused "a flag given a value" "option --quiet takes no value" run --quiet=1
refused "a missing value" "option --threads needs a value" run --threads
refused "--cycles=abc is parsed strictly too" "--cycles: expects a number" run --cycles=abc
refused "an unknown scene key suggests the nearest" "\[intruder\] diamter: unknown key; did you mean diameter\?" bash -c "printf '[intruder]\ndiamter = 3\n' > typo.ini; \"$regolith\" scene --check typo.ini"
refused "render --duration without --movie" "--fps and --duration set the movie's pace: add --movie" rend --duration 5
refused "render --fps with --duration" "give --fps or --duration, not both" "$regolith" render run.h5 --movie m.mp4 --fps 5 --duration 3 -o mv --quiet
refused "render --window nonsense" "--window wants auto, first or XLO,XHI,ZLO,ZHI" rend --window middle
rend --window first > /dev/null 2>&1; rc=$?
check "render --window first" "[ $rc = 0 ] && [ -s out.png ]"
rm -f out.png
rend --frame=1 --width=64 > /dev/null 2>&1; rc=$?
check "render --frame=1 --width=64 (--opt=value)" "[ $rc = 0 ] && [ -s out.png ]"
rm -f out.png
# numbers for people (issue 13): info shows each scene value as the shortest text that reads back
# to the stored double (before: mu_s = 0.69999999999999996), and "never" where a phase never
# surfaced (before: nan); the file itself keeps %.17g
"$regolith" info run.h5 > info.out 2>&1
check "info shows mu_s = 0.7" "grep -q '^mu_s = 0.7$' info.out && ! grep -q '0.6999' info.out"
check "info never prints nan" "! grep -qi 'nan' info.out"
check "the file keeps every digit" "h5dump -d /parameters/scene_ini run.h5 | grep -q 0.69999999999999996"
# sweep and scaling on the same parser (issues 12, 13): before, `sweep run --slrum` said only
# "unknown option", `scaling gravity --bodie` named no option, and --opt=value failed in sweep
refused "sweep run --slrum" "regolith sweep run: unknown option '--slrum' \(did you mean --slurm\?\); see regolith sweep run --help" "$regolith" sweep run p.ini -o d --slrum
check "sweep's unknown option is one line" "[ \$(wc -l < msg.out) = 1 ]"
refused "sweep plan --estimat" "unknown option '--estimat' \(did you mean --estimate\?\)" "$regolith" sweep plan --estimat p.ini
refused "sweep task --chunk needs a value" "option --chunk needs a value" "$regolith" sweep task d 0 --chunk
refused "sweep status --quiet" "regolith sweep status: unknown option '--quiet'" "$regolith" sweep status --quiet d
refused "scaling gravity --bodie" "regolith scaling gravity: unknown option '--bodie' \(did you mean --bodies\?\)" "$regolith" scaling gravity --bodie moon
refused "scaling critical-speed --amplitude" "unknown option '--amplitude' \(did you mean --amplitudes\?\)" "$regolith" scaling critical-speed --amplitude 1
refused "scaling gravity --quick=1" "option --quick takes no value" "$regolith" scaling gravity --quick=1
refused "scaling --jobs=0 (--opt=value, read strictly)" "--jobs: 0 is out of range" "$regolith" scaling gravity --jobs=0
"$regolith" sweep plan --estimate="$src/data/plans/test-eps.ini" > msg.out 2>&1; rc=$?
check "a flag given a value in sweep plan" "[ $rc = 2 ] && grep -q 'option --estimate takes no value' msg.out"
"$regolith" sweep plan --test-size "$src/data/plans/test-eps.ini" --runs > msg.out 2>&1; rc=$?
check "sweep plan takes options after the plan (GNU order)" "[ $rc = 0 ] && grep -q '^  run r' msg.out"
for c in "sweep plan" "sweep run" "sweep task" "sweep status" "sweep collect" "scaling gravity" "scaling critical-speed"; do
  check "$c --help states the exit codes" "\"$regolith\" $c --help | grep -q '^exit codes: 0 ok'"
done
for c in run pour info scene render report; do
  check "$c --help states the exit codes" "\"$regolith\" $c --help | grep -q '^exit codes: 0 ok'"
done

echo "$fails failed"
[ "$fails" = 0 ]
