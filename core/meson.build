# SPDX-License-Identifier: MIT
# regolith_core: the DEM engine (public header core/include/dem.h).
core_inc = include_directories('include')
core_sources = files(
  'bed_rescale.c',
  'contact.c',
  'gravity.c',
  'h5io.c',
  'material.c',
  'neighbor.c',
  'output.c',
  'pour.c',
  'run.c',
  'scene.c',
  'status.c',
  'wall.c',
  'world.c',
  'world_state.c',
)
core_lib = static_library('regolith_core', core_sources,
  include_directories : core_inc,
  dependencies : [m_dep, gsl_dep, inih_dep, hdf5_dep])
core_dep = declare_dependency(link_with : core_lib,
  include_directories : core_inc,
  dependencies : [m_dep, gsl_dep, inih_dep, hdf5_dep])
