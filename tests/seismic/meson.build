# SPDX-License-Identifier: MIT
# seismic suite: the module's physics against analytic and published numbers (M14 §3.5,
# Benz & Asphaug 1999, physics.md §9-10), its data tables, and its errors for malformed input.
seismic_data_dir = meson.project_source_root() / 'data'
foreach t : ['body', 'threshold', 'impact', 'rise', 'csv', 'report']
  exe = executable('test_seismic_' + t, 'test_' + t + '.c',
    include_directories : test_inc,
    dependencies : [seismic_dep],
    c_args : ['-DSEISMIC_TEST_DATA="' + seismic_data_dir + '"'])
  test('seismic_' + t, exe, suite : 'seismic', timeout : 30)
endforeach
