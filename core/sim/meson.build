# SPDX-License-Identifier: MIT
# regolith_sim: the Brazil-nut experiment on the engine: scenes (inih), pour, runs, bed files
# and the run file (HDF5).
sim_inc = include_directories('include', '.')
sim_sources = files(
  'bed_rescale.c',
  'h5io.c',
  'pour.c',
  'run.c',
  'run_checkpoint.c',
  'runfile.c',
  'runfile_layout.c',
  'runfile_read.c',
  'runfile_summary.c',
  'revision.c',
  'rise.c',
  'rise_runfile.c',
  'scene.c',
  'world_state_h5.c',
)
# the git revision recorded in every run file's /provenance and sweep table (dem_git_revision)
git_revision_h = vcs_tag(input : 'git_revision.h.in', output : 'git_revision.h',
  command : ['git', '-C', meson.project_source_root(), 'describe', '--always', '--dirty',
             '--abbrev=12'],
  fallback : 'unknown')
sim_lib = static_library('regolith_sim', sim_sources, git_revision_h,
  include_directories : sim_inc,
  dependencies : [engine_dep, inih_dep, hdf5_dep])
core_dep = declare_dependency(link_with : [sim_lib, engine_lib],
  include_directories : [include_directories('include'), include_directories('../engine/include')],
  dependencies : [error_dep, m_dep, gsl_dep, inih_dep, hdf5_dep, openmp_dep])
