#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The bash completion (pipelines/completion, generated from pipelines/cli.c's tables) sourced
# as bash-completion would, _regolith called with COMP_WORDS/COMP_CWORD set, COMPREPLY checked:
#  1. `scaling critical-speed` offers the --from mode's options (--from --where --set --points
#     --fits; before, none of them: its own parser, scaling_critical.c, has no table)
#     beside its campaign options, files after --from/-o/--points/--fits, the bed names after
#     --bed, nothing after --where/--set (a value to type);
#  2. `scaling` offers convection, whose -o and run file complete as files (before: no
#     convection, and no option for it);
#  3. no drift: every option an --help text lists as its own (in its usage lines, or an
#     indented "--opt" or "-x, --opt" line) is offered for that command: each command's --help against the union
#     of its sub-commands' options, and the --from mode's and convection's own --help against
#     theirs.
# usage: test_completion.sh REGOLITH COMPLETION_SCRIPT
set -u
regolith=$(readlink -f "$1") comp=$(readlink -f "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
[ -s "$comp" ] || { echo "FAIL: no completion script at $comp" >&2; exit 1; }
# COMPREPLY for `regolith WORD...`, the last word the one being completed (run in $tmp, where
# the files are known)
comp_of() {
    (cd "$tmp" && bash -c 'source "$1"; shift; COMP_WORDS=(regolith "$@");
        COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _regolith; echo "${COMPREPLY[*]}"' bash "$comp" "$@")
}
want() { # description, expected COMPREPLY, words...
    local what=$1 exp=$2
    shift 2
    local got
    got=$(comp_of "$@")
    [ "$got" = "$exp" ] && ok "$what: '$got'" || fail "$what: got '$got', want '$exp'"
}
mkdir "$tmp/fig08" "$tmp/other"
touch "$tmp/run.h5"
# 1. scaling critical-speed and its --from mode
want "critical-speed --fr" "--from" scaling critical-speed --fr
want "critical-speed --from DIR --w" "--where" scaling critical-speed --from fig08 --w
want "critical-speed --from DIR --s" "--slurm --slurm-dry-run --sbatch-arg --seeds --seed --scene --set" \
    scaling critical-speed --from fig08 --s
want "critical-speed --po" "--points" scaling critical-speed --from fig08 --po
want "critical-speed --fi" "--fits" scaling critical-speed --from fig08 --fi
want "critical-speed --from <TAB> (folders)" "fig08" scaling critical-speed --from fig
want "critical-speed --from DIR --bed <TAB>" "default shallow deep wide" \
    scaling critical-speed --from fig08 --bed ""
want "critical-speed --where <TAB> (a value to type)" "" scaling critical-speed --from fig08 --where ""
want "critical-speed --set <TAB> (a value to type)" "" scaling critical-speed --from fig08 --set sh
want "critical-speed -o <TAB> (files)" "run.h5" scaling critical-speed --from fig08 -o ru
want "critical-speed --fits <TAB> (files)" "run.h5" scaling critical-speed --from fig08 --fits r
want "critical-speed --am (the campaign's options stay)" "--amplitudes" scaling critical-speed --am
want "gravity has no --from mode" "" scaling gravity --fro
# 2. scaling convection
want "scaling <TAB>" "gravity critical-speed convection --help" scaling ""
want "scaling convection --o" "--output" scaling convection --o
want "scaling convection <TAB> (the run file)" "run.h5" scaling convection ru
# 3. every option an --help text lists is offered
opts_of() { # the union of opts="..." of the arms whose key starts with $1, and the words
    # offered after the command when it has sub-commands (sweep --keys)
    awk -v k="$1" 'index($0, "    \"" k) == 1 && /")$/ { getline; gsub(/.*opts="|"$/, ""); print }
        $0 == "    " k ")" { getline; getline; gsub(/.*-W "|" --.*/, ""); print }' \
        "$comp" | tr ' ' '\n' | grep . | sort -u
}
help_opts() { # the options an --help text lists: in its usage block (up to the first blank
    # line) and in its option lines
    awk 'NR == 1, /^$/ { print; next } /^ +(-[a-zA-Z], )?--[a-z]/ { print $1, $2 }' |
        grep -oE -- '(^|[][ |,(])--[a-z][a-z0-9-]*' | grep -oE -- '--[a-z0-9-]+' | sort -u
}
check_help() { # description, completion key, command words (--help is added)...
    local what=$1 key=$2
    shift 2
    local h
    h=$("$regolith" "$@" 2>&1 | help_opts)
    [ -n "$h" ] || { fail "$what: no option lines in its --help"; return; }
    local miss
    miss=$(comm -23 <(echo "$h") <(opts_of "$key") | tr '\n' ' ')
    [ -z "$miss" ] && ok "$what: the $(echo "$h" | wc -l) options of its --help are offered" ||
        fail "$what: --help lists, the completion does not offer: $miss"
}
for c in run pour info scene render report sweep scaling; do
    check_help "$c" "$c" "$c" --help
done
check_help "sweep plot" "sweep plot" sweep plot --help
check_help "scaling critical-speed --from" "scaling critical-speed" scaling critical-speed --help --from x
check_help "scaling convection" "scaling convection" scaling convection --help
[ $n_fail = 0 ] && echo "all passed" || echo "$n_fail failed"
exit $((n_fail > 0))
