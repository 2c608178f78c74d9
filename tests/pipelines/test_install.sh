#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# An installed regolith works without the source tree (issue 13): `meson install --destdir` into
# a temporary folder, then the installed binary, run from another folder with no REGOLITH_DATA,
#  - finds its installed scenes and tables (<bin>/../share/regolith, as a moved prefix would):
#    `scene --list` lists them with their first comment line, `scene --check quick` and a short
#    `run quick` work by name;
#  - has its man page (regolith.1, with every command's options and exit codes) and its bash
#    completion, which offers --cycles for `regolith run --cy<TAB>`.
# (Before: nothing but the binary and the three tables was installed; scenes had to be named by
# their path in the source tree.)
set -u
build=$(readlink -f "$1")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }
meson install -C "$build" --destdir "$tmp/dest" --no-rebuild --quiet > "$tmp/install.log" 2>&1 \
  || { echo "FAIL: meson install"; cat "$tmp/install.log"; exit 1; }
bin=$(find "$tmp/dest" -path '*/bin/regolith' -type f | head -1)
share=$(dirname "$(dirname "$bin")")/share
check "the binary is installed" "[ -x \"$bin\" ]"
check "data/scenes are installed" "[ -f \"$share/regolith/scenes/quick.ini\" ] && [ -f \"$share/regolith/bodies.csv\" ]"
mkdir "$tmp/elsewhere"; cd "$tmp/elsewhere"
unset REGOLITH_DATA
"$bin" scene --list > list.out 2>&1; rc=$?
check "scene --list lists the installed scenes" "[ $rc = 0 ] && grep -q \"$share/regolith/scenes\" list.out && grep -Eq '^  quick +quick: a small embedded default' list.out"
check "scene --list lists every installed scene" "[ \$(grep -c '^  ' list.out) = \$(ls \"$share/regolith/scenes\"/*.ini | wc -l) ]"
"$bin" scene --check quick > check.out 2>&1; rc=$?
check "scene --check quick finds the installed quick.ini" "[ $rc = 0 ] && grep -q 'scenes/quick.ini: ok' check.out"
"$bin" run quick --steps 300 -o q.h5 --quiet > run.out 2>&1; rc=$?
check "run quick works from another folder (and finds bodies.csv)" "[ $rc = 0 ] && [ -s q.h5 ]"
man=$(find "$tmp/dest" -name regolith.1 | head -1)
check "the man page is installed" "[ -s \"$man\" ]"
check "the man page has every command's options and the exit codes" "grep -q 'checkpoint\\\\-minutes' \"$man\" && grep -q 'regolith render' \"$man\" && grep -q 'EXIT STATUS' \"$man\""
if command -v man > /dev/null 2>&1; then
  check "man renders it" "MANWIDTH=80 man -l \"$man\" 2>/dev/null | grep -q 'soft-sphere DEM'"
fi
pkg=$(find "$tmp/dest" -path '*/regolith/__init__.py' | head -1)
if [ -n "$pkg" ]; then
  lay="$(dirname "$pkg")/layout.json"
  check "the Python package is installed with the run file's layout beside it" "[ -s \"$lay\" ] && \"$bin\" info --layout | cmp -s - \"$lay\""
fi
comp=$(find "$tmp/dest" -path '*bash-completion/completions/regolith' | head -1)
check "the bash completion is installed" "[ -s \"$comp\" ]"
got=$(bash -c 'source "$1"; COMP_WORDS=(regolith run --cy); COMP_CWORD=2; _regolith; echo "${COMPREPLY[*]}"' bash "$comp")
check "completion offers --cycles for 'regolith run --cy' (got '$got')" "[ \"$got\" = --cycles ]"
got=$(bash -c 'source "$1"; COMP_WORDS=(regolith render x.h5 --color ""); COMP_CWORD=4; _regolith; echo "${COMPREPLY[*]}"' bash "$comp")
check "completion offers the --color modes (got '$got')" "[ \"$got\" = 'kind layer speed' ]"
# sweep and scaling complete their sub-commands and each sub-command's own options (issue 13:
# before, the completion offered no option for them)
comp_of() { bash -c 'source "$1"; shift; COMP_WORDS=(regolith "$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _regolith; echo "${COMPREPLY[*]}"' bash "$comp" "$@"; }
got=$(comp_of sweep "")
check "completion offers sweep's sub-commands (got '$got')" "[ \"$got\" = 'plan run task status collect plot --help --keys' ]"
got=$(comp_of sweep run p.ini --sl)
check "completion offers --slurm, --slurm-dry-run for 'sweep run --sl' (got '$got')" "[ \"$got\" = '--slurm --slurm-dry-run' ]"
got=$(comp_of sweep plan --es)
check "completion offers --estimate for 'sweep plan --es' (got '$got')" "[ \"$got\" = --estimate ]"
got=$(comp_of sweep task --ch)
check "completion offers --chunk for 'sweep task --ch' (got '$got')" "[ \"$got\" = --chunk ]"
got=$(comp_of scaling "")
check "completion offers scaling's sub-commands (got '$got')" "[ \"$got\" = 'gravity critical-speed convection --help' ]"
got=$(comp_of scaling critical-speed --am)
check "completion offers --amplitudes for 'scaling critical-speed --am' (got '$got')" "[ \"$got\" = --amplitudes ]"
got=$(comp_of scaling gravity --am)
check "no --amplitudes for 'scaling gravity' (got '$got')" "[ -z \"$got\" ]"
got=$(comp_of scaling critical-speed --bed "")
check "completion offers the --bed names (got '$got')" "[ \"$got\" = 'default shallow deep wide' ]"
got=$(comp_of scaling gravity --fix)
check "completion offers --fixed-k (got '$got')" "[ \"$got\" = --fixed-k ]"
check "the man page has sweep's and scaling's options" "grep -q 'regolith sweep run' \"$man\" && grep -q 'slurm\\\\-dry\\\\-run' \"$man\" && grep -q 'regolith scaling critical\\\\-speed' \"$man\" && grep -q 'amplitudes' \"$man\" && grep -q 'estimate' \"$man\""
got=$(bash -c 'source "$1"; complete -p regolith' bash "$comp")
check "complete -p regolith names _regolith" "[ \"$got\" = 'complete -F _regolith regolith' ]"
echo "$fails failed"
[ "$fails" = 0 ]
