#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Print the renderer's frame rate on the 1801-sphere bed at 1024 x 1024 and how each frame's time
# splits between reading (HDF5), drawing (OSMesa/llvmpipe + caption) and PNG encoding.
# Usage: render/bench.sh [BUILD_DIR] [FRAMES]     (defaults: build, 40)
# The same program is the meson benchmark `render-fps` (meson test -C build --benchmark -v).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
frames=${2:-40}
[ -d "$build" ] || meson setup "$build" >/dev/null
meson compile -C "$build" regolith bench_render >/dev/null
echo "machine: $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg), LP_NUM_THREADS=${LP_NUM_THREADS:-default}"
"$build/tests/render/bench_render" "$build/pipelines/regolith" "$build/tests/render" "$frames"
