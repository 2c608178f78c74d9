#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A mistyped scene or plan name (issue 25 item 5): `run quik` said only "quik: cannot read: No
# such file or directory". Now one line, exit 2, naming every place looked in and the nearest
# name (edit distance, as unknown scene keys and options get): run, pour and scene --check by
# scene name (the source tree's and $REGOLITH_DATA's scenes/), sweep plan by path (data/plans).
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }
scenes=$(readlink -f "$src/data/scenes"); plans=$(readlink -f "$src/data/plans")
said() { # NAME REGEX... ; after the command's output went to msg.out with its exit code in rc
  local name=$1; shift
  local ok=1
  for re in "$@"; do grep -Fq -e "$re" msg.out || ok=0; done
  check "$name: exit 2, one line ($(head -1 msg.out))" "[ $rc = 2 ] && [ \$(wc -l < msg.out) = 1 ] && [ $ok = 1 ]"
}
"$regolith" run quik > msg.out 2>&1; rc=$?
said "run quik" "scene 'quik' not found" "./quik" "$scenes/quik.ini" "did you mean quick?"
"$regolith" pour defualt -o bed.h5 > msg.out 2>&1; rc=$?
said "pour defualt" "$scenes/defualt.ini" "did you mean default?"
"$regolith" scene --check bowel.ini > msg.out 2>&1; rc=$?
said "scene --check bowel.ini" "$scenes/bowel.ini" "did you mean bowl?"
"$regolith" run zzzzzzzz > msg.out 2>&1; rc=$?
check "nothing near: no suggestion" "[ $rc = 2 ] && ! grep -q 'did you mean' msg.out && grep -q 'scene --list' msg.out"
mkdir -p mine/scenes; cp "$src/tests/pipelines/tiny.ini" mine/scenes/tiny.ini
REGOLITH_DATA=$tmp/mine "$regolith" run tiyn > msg.out 2>&1; rc=$?
said "\$REGOLITH_DATA's scenes are searched and suggested" "$tmp/mine/scenes/tiyn.ini" "did you mean tiny?"
"$regolith" sweep plan restituton.ini > msg.out 2>&1; rc=$?
said "sweep plan restituton.ini" "plan 'restituton.ini' not found" "./restituton.ini" "did you mean $plans/restitution.ini?"
"$regolith" sweep plan --estimate nowhere/gravty.ini > msg.out 2>&1; rc=$?
check "sweep plan --estimate of a missing plan names it ($(head -1 msg.out))" "[ $rc = 2 ] && grep -Fq 'nowhere/gravty.ini' msg.out && grep -Fq \"did you mean $plans/gravity.ini?\" msg.out"
echo "$fails failed"
[ $fails = 0 ]
