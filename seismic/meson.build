# SPDX-License-Identifier: MIT
# seismic/: impact seismic speeds, disruption thresholds, escape speeds, rise-time estimates and
# the numbers of an asteroid report. Depends only on libm (nothing in core).
seismic_inc = include_directories('include')
seismic_lib = static_library('regolith_seismic',
  files('body.c', 'csv.c', 'error.c', 'format.c', 'impact.c', 'report.c', 'rise.c',
        'threshold.c'),
  include_directories : seismic_inc,
  dependencies : [m_dep])
seismic_dep = declare_dependency(link_with : seismic_lib,
  include_directories : seismic_inc,
  dependencies : [m_dep])
