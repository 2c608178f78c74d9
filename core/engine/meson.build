# SPDX-License-Identifier: MIT
# regolith_engine: the DEM engine.
# The contact kernels are compiled three times (contact_portable.c, contact_avx2.c,
# contact_avx512.c: the instruction set is chosen inside each file by a target pragma) and
# picked at run time, so the default build runs on any x86-64.
engine_inc = include_directories('.', '../sim/include')
engine_sources = files(
  'contact.c',
  'contact_portable.c',
  'contact_avx2.c',
  'contact_avx512.c',
  'gravity.c',
  'material.c',
  'neighbor.c',
  'status.c',
  'team.c',
  'wall.c',
  'world.c',
)
# the git revision recorded in every run file's /provenance and sweep table (dem_git_revision)
git_revision_h = vcs_tag(input : 'git_revision.h.in', output : 'git_revision.h',
  command : ['git', '-C', meson.project_source_root(), 'describe', '--always', '--dirty',
             '--abbrev=12'],
  fallback : 'unknown')
engine_lib = static_library('regolith_engine', engine_sources, git_revision_h,
  include_directories : engine_inc,
  dependencies : [m_dep, gsl_dep, openmp_dep])
engine_dep = declare_dependency(link_with : engine_lib,
  include_directories : engine_inc,
  dependencies : [m_dep, gsl_dep, openmp_dep])
