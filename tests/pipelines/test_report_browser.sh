#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The asteroid report in a real browser: `regolith report itokawa eros`, then headless Debian
# Chromium opens each report.html from disk (no network) and we check that the page runs without
# a console error, that every figure is found and decodes (the page's own check writes
# data-figures="loaded N/N" on <body>), that the tables and the verdict are in the DOM, and that a
# screenshot is not blank. A copy with one figure deleted must be caught, so the check can fail.
# Chromium is installed with .ci/install-deps --test when missing; exit 77 (skipped) only if it
# still cannot be found.
# usage: test_report_browser.sh REGOLITH PNG_CHECK SOURCE_ROOT
set -u
regolith=$1 png_check=$2 src=$3
chromium=/usr/bin/chromium
if [ ! -x "$chromium" ]; then
  bash "$src/.ci/install-deps" --test >&2 || true
fi
if [ ! -x "$chromium" ]; then
  echo "chromium is not installed and cannot be installed: skipped"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }

browse() { # browse OUT_PREFIX URL CHROMIUM_ARGS...: run chromium, stderr to OUT_PREFIX.log
  local out=$1 url=$2
  shift 2
  timeout 90 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$(mktemp -d -p "$tmp")" --enable-logging=stderr --v=0 \
    --virtual-time-budget=5000 "$@" "$url" 2>"$out.log"
}

"$regolith" report itokawa eros -o "$tmp/r" >/dev/null || { echo "regolith report failed"; exit 1; }

for b in itokawa eros; do
  url="file://$tmp/r/$b/report.html"
  browse "$tmp/$b.dom" "$url" --dump-dom >"$tmp/$b.dom" || fail "$b: chromium --dump-dom failed"
  if grep -E 'CONSOLE' "$tmp/$b.dom.log" | grep -Eiq 'error|uncaught|failed'; then
    fail "$b: console errors: $(grep CONSOLE "$tmp/$b.dom.log")"
  fi
  if grep -Eq 'net::ERR_' "$tmp/$b.dom.log"; then fail "$b: a resource failed to load"; fi
  figs=$(grep -o 'data-figures="[^"]*"' "$tmp/$b.dom")
  echo "measure: $b: $figs"
  [ "$figs" = 'data-figures="loaded 2/2"' ] || fail "$b: figures not all loaded ($figs)"
  for id in verdict disruption-set body grains impacts rise; do
    grep -q "id=\"$id\"" "$tmp/$b.dom" || fail "$b: no element #$id in the DOM"
  done
done

# A screenshot must show a picture, not a blank page (one body: both pages come from the same
# writer, and each launch costs seconds on a shared machine).
for b in itokawa; do
  browse "$tmp/$b.shot" "file://$tmp/r/$b/report.html" --hide-scrollbars --window-size=1200,1600 \
    --screenshot="$tmp/$b.png" >/dev/null || fail "$b: chromium --screenshot failed"
  "$png_check" --min-ink 0.05 --min-colours 16 --min-size 1200x1600 "$tmp/$b.png" || fail "$b: screenshot blank"
done
if [ -n "${REPORT_SCREENSHOT_DIR:-}" ]; then cp "$tmp"/*.png "$REPORT_SCREENSHOT_DIR"/; fi

# The check must catch a missing figure.
cp -r "$tmp/r/itokawa" "$tmp/broken"
rm "$tmp/broken/rise_time.png"
browse "$tmp/broken.dom" "file://$tmp/broken/report.html" --dump-dom >"$tmp/broken.dom"
figs=$(grep -o 'data-figures="[^"]*"' "$tmp/broken.dom")
echo "measure: copy without rise_time.png: $figs"
[ "$figs" = 'data-figures="loaded 1/2"' ] || fail "a missing figure was not detected ($figs)"
grep -q 'Figure file missing or unreadable: rise_time.png' "$tmp/broken.dom" || fail "no visible notice for the missing figure"

if [ "$n_fail" -ne 0 ]; then
  echo "$n_fail failure(s)"
  exit 1
fi
echo "all report_browser checks passed"
