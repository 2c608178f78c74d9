# SPDX-License-Identifier: MIT
# regolith_engine: the DEM engine.
# The contact kernels are compiled three times (contact_portable.c, contact_avx2.c,
# contact_avx512.c: the instruction set is chosen inside each file by a target pragma) and
# picked at run time, so the default build runs on any x86-64.
# include/dem_engine.h is the public header; the folder itself holds the private ones
# (dem_internal.h: the world's layout, which core/sim reads too).
engine_inc = include_directories('include', '.')
engine_sources = files(
  'contact.c',
  'contact_portable.c',
  'contact_avx2.c',
  'contact_avx512.c',
  'domain.c',
  'gravity.c',
  'material.c',
  'neighbor.c',
  'status.c',
  'step.c',
  'team.c',
  'wall.c',
  'world.c',
  'world_state.c',
)
engine_lib = static_library('regolith_engine', engine_sources,
  include_directories : engine_inc,
  dependencies : [error_dep, m_dep, gsl_dep, openmp_dep])
engine_dep = declare_dependency(link_with : engine_lib,
  include_directories : engine_inc,
  dependencies : [error_dep, m_dep, gsl_dep, openmp_dep])
