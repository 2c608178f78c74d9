# SPDX-License-Identifier: MIT
# Benchmarks (issue 7): `meson test -C build --benchmark` or tests/bench/run.sh. Not tests.
bench_exe = executable('regolith-bench', 'bench.c', 'bench_bed.c', 'bench_error.c',
  include_directories : [test_inc, include_directories('../../core/engine')], # dem_internal.h: the team profile
  c_args : plplot_dep.found() ? ['-DHAVE_PLPLOT'] : [],
  dependencies : [core_dep, plplot_dep])
bench_bed = meson.current_build_dir() / 'bed1800.txt'
benchmark('shake_1thread', bench_exe, args : ['shake', bench_bed, '20000', '1'], timeout : 600)
benchmark('threads', bench_exe, args : ['threads', bench_bed, '20000'], timeout : 600)
benchmark('skip', bench_exe, args : ['skip', bench_bed, '20000'], timeout : 600)
