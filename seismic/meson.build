# SPDX-License-Identifier: MIT
# seismic/: impact seismic speeds, disruption thresholds, escape speeds, rise-time estimates and
# the numbers of an asteroid report. Depends only on libm (nothing in core).
seismic_inc = include_directories('include')
seismic_lib = static_library('regolith_seismic',
  files('body.c', 'csv.c', 'error.c', 'format.c', 'impact.c', 'report.c', 'rise.c',
        'threshold.c'),
  include_directories : seismic_inc,
  dependencies : [error_dep, m_dep])
# Where `regolith report` finds its tables when --data and $REGOLITH_DATA are not given: the
# source tree's data/ (for a build tree), then the installed copy.
seismic_tables = files('../data/bodies.csv', '../data/disruption_thresholds.csv',
                       '../data/rise_estimates.csv')
install_data(seismic_tables, install_dir : get_option('datadir') / 'regolith')
seismic_dep = declare_dependency(link_with : seismic_lib,
  include_directories : seismic_inc,
  dependencies : [error_dep, m_dep],
  compile_args : [
    '-DSEISMIC_DATA_DIR="' + (meson.project_source_root() / 'data') + '"',
    '-DSEISMIC_INSTALL_DATA_DIR="' + (get_option('prefix') / get_option('datadir') / 'regolith') + '"',
  ])
