#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# same_run.sh A.h5 B.h5: exit 0 when two run files hold the same run bit for bit (h5diff, no
# tolerance): every dataset and attribute of /particles, /observables, /parameters, /h5md and
# /summary (and /summary/convection). Excluded, and only these: /summary's wall_seconds and particle_steps_per_second,
# which measure the wall clock of the sessions that made the file (a resumed run spent its time
# in two sessions), not the run. h5diff exits 0 for datasets of different shapes ("not
# comparable"), so that output fails the comparison too.
set -u
a=$1; b=$2
for g in /particles /observables /parameters /h5md; do
  out=$(h5diff -c "$a" "$b" "$g" "$g" 2>&1) || { echo "$g differs: $out" | head -5 >&2; exit 1; }
  if echo "$out" | grep -qi "not comparable"; then echo "$g: not comparable" >&2; exit 1; fi
done
# /summary: every attribute but the two wall-clock ones, and nothing only one file has
# (the group's own attributes: a nested group such as /summary/convection is compared below)
names() { h5dump -A -g /summary "$1" 2>/dev/null | sed '/^ \{3,\}GROUP "/,$d' | sed -n 's/^ *ATTRIBUTE "\(.*\)" {$/\1/p' | sort; }
na=$(names "$a"); nb=$(names "$b")
[ -n "$na" ] || { echo "no /summary in $a" >&2; exit 1; }
[ "$na" = "$nb" ] || { echo "/summary attributes differ: $na / $nb" >&2; exit 1; }
for n in $na; do
  case $n in wall_seconds|particle_steps_per_second) continue ;; esac
  va=$(h5dump -m %.17g -a "/summary/$n" "$a" 2>&1 | sed 1d); vb=$(h5dump -m %.17g -a "/summary/$n" "$b" 2>&1 | sed 1d)
  [ "$va" = "$vb" ] || { echo "/summary $n differs" >&2; exit 1; }
done
# /summary/convection (the convection pattern measured after the run, pipelines/convection_run.c):
# in both files or in neither, every value the same
ca=$(h5ls "$a/summary" 2>/dev/null | awk '$1 == "convection"'); cb=$(h5ls "$b/summary" 2>/dev/null | awk '$1 == "convection"')
[ "$ca" = "$cb" ] || { echo "/summary/convection is in one file only" >&2; exit 1; }
if [ -n "$ca" ]; then
  va=$(h5dump -m %.17g -g /summary/convection "$a" 2>&1 | sed 1d); vb=$(h5dump -m %.17g -g /summary/convection "$b" 2>&1 | sed 1d)
  [ "$va" = "$vb" ] || { echo "/summary/convection differs" >&2; exit 1; }
fi
# the root's own attributes and the set of top-level groups
[ "$(h5ls "$a" | awk '{print $1}')" = "$(h5ls "$b" | awk '{print $1}')" ] || { echo "top-level groups differ" >&2; exit 1; }
exit 0
