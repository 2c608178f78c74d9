# SPDX-License-Identifier: MIT
# The scaling suite: fit routines against tables of problems with known answers (GSL's test
# style), statistics over seeds, dimensionless groups, and
# (with PLplot) the PNG plots.
foreach t : ['test_fit', 'test_ensemble', 'test_groups', 'test_chain', 'test_compare',
    'test_horizon', 'test_point', 'test_convection']
  test(t, executable(t, t + '.c',
      include_directories : test_inc,
      dependencies : [scaling_dep, m_dep]),
    args : [meson.current_build_dir()],
  env : ['LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp'],
  suite : 'scaling', timeout : 60)
endforeach
test('test_plot', executable('test_plot', 'test_plot.c',
    include_directories : test_inc,
    dependencies : [scaling_dep, png_dep, m_dep]),
  args : [meson.current_build_dir()],
  env : ['LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp'],
  suite : 'scaling', timeout : 60)
# 500 synthetic censored fits and 10^4 bootstrap refits: ~3 s of CPU, more under ASan
test('test_censored', executable('test_censored', 'test_censored.c',
    include_directories : test_inc,
    dependencies : [scaling_dep, m_dep]),
  suite : 'scaling', timeout : 300)
