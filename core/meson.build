# SPDX-License-Identifier: MIT
# regolith_core: the DEM engine (public header core/include/dem.h).
# The contact kernels are compiled three times (contact_portable.c, contact_avx2.c,
# contact_avx512.c: the instruction set is chosen inside each file by a target pragma) and
# picked at run time, so the default build runs on any x86-64.
core_inc = include_directories('include')
core_sources = files(
  'bed_rescale.c',
  'contact.c',
  'contact_portable.c',
  'contact_avx2.c',
  'contact_avx512.c',
  'gravity.c',
  'h5io.c',
  'material.c',
  'neighbor.c',
  'pour.c',
  'run.c',
  'run_checkpoint.c',
  'runfile.c',
  'runfile_read.c',
  'scene.c',
  'status.c',
  'team.c',
  'wall.c',
  'world.c',
  'world_state.c',
)
# the git revision recorded in every run file's /provenance and sweep table (dem_git_revision)
git_revision_h = vcs_tag(input : 'git_revision.h.in', output : 'git_revision.h',
  command : ['git', '-C', meson.project_source_root(), 'describe', '--always', '--dirty',
             '--abbrev=12'],
  fallback : 'unknown')
core_lib = static_library('regolith_core', core_sources, git_revision_h,
  include_directories : core_inc,
  dependencies : [m_dep, gsl_dep, inih_dep, hdf5_dep, openmp_dep])
core_dep = declare_dependency(link_with : core_lib,
  include_directories : core_inc,
  dependencies : [m_dep, gsl_dep, inih_dep, hdf5_dep, openmp_dep])
