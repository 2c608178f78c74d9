#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The M14 campaign: every plan of data/plans/m14/ (or its reduced/ forms, or the science-grade
# campaign/ of issue 22) run with
# `regolith sweep run`, then `regolith sweep collect`, one sweep folder per plan under OUT.
# JOBS workers (default: the CPUs this process may use) each take the next plan not yet
# taken and run it on one core, so a plan of one or two runs never leaves a core idle.
# Resumable: run it again with the same arguments and every finished run and bed is kept
# (sweep run resumes), an interrupted run continues from its checkpoint. The campaign form
# also continues on a fresh machine from the rows committed under data/results/m14/campaign/
# (`sweep run --rows`; pipelines/scripts/m14-rows.sh OUT copies them there as runs finish).
# usage: pipelines/scripts/m14-campaign.sh [full|reduced|campaign] [OUT] [JOBS] [PLAN-NAME...]
#   PLAN-NAME (e.g. fig03-restitution-grid) limits the campaign to those plans, in that order.
set -uo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
form=${1:-reduced}; out=${2:-results/m14-$form}; jobs=${3:-$(nproc)}
shift $(( $# < 3 ? $# : 3 ))
regolith=${REGOLITH:-$here/build/pipelines/regolith}
[ -x "$regolith" ] || { echo "build first: meson setup build && meson compile -C build" >&2; exit 2; }
case $form in
full) dir=$here/data/plans/m14 ;;
reduced) dir=$here/data/plans/m14/reduced ;;
campaign) dir=$here/data/plans/m14/campaign ;;
*) echo "m14-campaign: the form is full, reduced or campaign, not '$form'" >&2; exit 2 ;;
esac
if [ $# -gt 0 ]; then plans=("$@"); else
    plans=(); for f in "$dir"/*.ini; do plans+=("$(basename "$f" .ini)"); done
fi
for p in "${plans[@]}"; do [ -f "$dir/$p.ini" ] || { echo "m14-campaign: no plan $dir/$p.ini" >&2; exit 2; }; done
mkdir -p "$out/.claims.$$" || exit 1
trap 'rm -rf "$out/.claims.$$"' EXIT
echo "m14 campaign ($form): ${#plans[@]} plans, $jobs workers, into $out (started $(date -u +%FT%TZ))"
worker() {
    for p in "${plans[@]}"; do
        mkdir "$out/.claims.$$/$p" 2>/dev/null || continue
        local t0=$SECONDS
        echo "[$(date -u +%T)] worker $1: $p"
        local rows=()  # the campaign continues from its committed rows (sweep run --rows)
        [ "$form" = campaign ] && [ -f "$here/data/results/m14/campaign/$p/summary.csv" ] &&
            rows=(--rows "$here/data/results/m14/campaign/$p/summary.csv")
        if "$regolith" sweep run "$dir/$p.ini" -o "$out/$p" -j 1 "${rows[@]}" > "$out/$p.log" 2>&1 &&
            "$regolith" sweep collect "$out/$p" >> "$out/$p.log" 2>&1; then
            echo "[$(date -u +%T)] worker $1: $p done in $((SECONDS - t0)) s"
        else
            echo "[$(date -u +%T)] worker $1: $p FAILED after $((SECONDS - t0)) s (see $out/$p.log)"
            echo "$p" >> "$out/.failed"
        fi
    done
}
rm -f "$out/.failed"
for w in $(seq 1 "$jobs"); do worker "$w" & done
wait
echo "m14 campaign ($form): finished $(date -u +%FT%TZ)"
[ ! -s "$out/.failed" ] || { echo "failed plans: $(tr '\n' ' ' < "$out/.failed")" >&2; exit 1; }
