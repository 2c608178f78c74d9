# SPDX-License-Identifier: MIT
# regolith_sim: the Brazil-nut experiment on the engine: scenes (inih), pour, runs, bed files
# and the run file (HDF5).
sim_inc = include_directories('include', '.')
sim_sources = files(
  'bed_rescale.c',
  'h5io.c',
  'output.c',
  'pour.c',
  'run.c',
  'scene.c',
  '../engine/world_state.c', # for now: its HDF5 half moves here
)
sim_lib = static_library('regolith_sim', sim_sources,
  include_directories : sim_inc,
  dependencies : [engine_dep, inih_dep, hdf5_dep])
core_dep = declare_dependency(link_with : [sim_lib, engine_lib],
  include_directories : include_directories('include'),
  dependencies : [m_dep, gsl_dep, inih_dep, hdf5_dep, openmp_dep])
