# SPDX-License-Identifier: MIT
# scaling/: rise detection, statistics over seeds, fits and dimensionless groups (GSL), and the
# PNG plots the `regolith scaling` pipeline draws (PLplot, when found). Builds regolith_scaling
# and declares scaling_dep (public header scaling/include/scaling.h).
scaling_sources = files('status.c', 'series.c', 'compare.c', 'rise.c', 'ensemble.c', 'point.c',
  'fit.c', 'groups.c', 'convection.c', 'censored.c')
scaling_deps = [error_dep, gsl_dep, m_dep]
if plplot_dep.found()
  scaling_sources += files('plot.c', 'convection_plot.c', 'critical_plot.c')
  scaling_deps += plplot_dep
else
  scaling_sources += files('plot_none.c')
endif
scaling_inc = include_directories('include')

scaling_lib = static_library('regolith_scaling', scaling_sources,
  include_directories : [scaling_inc, include_directories('.')],
  dependencies : scaling_deps)

scaling_dep = declare_dependency(link_with : scaling_lib,
  include_directories : scaling_inc,
  dependencies : scaling_deps)
