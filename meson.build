# SPDX-License-Identifier: MIT
# regolith: soft-sphere DEM for the Brazil-nut effect in low gravity.
# This file lists options, dependencies and the module folders in dependency order;
# each folder's own meson.build builds one static library (see ../shared/DESIGN.md).
project('regolith', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>=1.0',
  default_options : [
    'c_std=c17',
    'warning_level=2',
    'werror=true',
    'buildtype=release',
    'b_ndebug=false',
  ])

cc = meson.get_compiler('c')
fs = import('fs')

# Results must not depend on the compiler fusing a*b+c into one rounding:
# -ffp-contract=off is required (tests/core/test_build.c proves it).
project_cflags = cc.get_supported_arguments([
  '-ffp-contract=off',
  '-fno-math-errno',
  '-fno-trapping-math',
  '-Wshadow',
  '-Wstrict-prototypes',
  '-Wmissing-prototypes',
  '-Wno-unused-parameter',
])
if not cc.has_argument('-ffp-contract=off')
  error('the compiler must accept -ffp-contract=off')
endif
if get_option('native')
  project_cflags += cc.get_supported_arguments(['-march=native'])
endif
add_project_arguments(project_cflags, language : 'c')
add_project_arguments('-D_DEFAULT_SOURCE', language : 'c')  # POSIX 2008 + M_PI from glibc
add_project_arguments('-DREGOLITH_VERSION="' + meson.project_version() + '"', language : 'c')

m_dep = cc.find_library('m', required : true)
gsl_dep = dependency('gsl')
hdf5_dep = dependency('hdf5', language : 'c')
inih_dep = dependency('inih')
png_dep = dependency('libpng')
osmesa_dep = dependency('osmesa')
freetype_dep = dependency('freetype2')
plplot_dep = dependency('plplot', required : false)
cjson_dep = dependency('libcjson')
openmp_dep = dependency('openmp', required : get_option('openmp'))

# Module folders in dependency order. A folder joins the build once it has code.
foreach d : ['core', 'scaling', 'seismic', 'render', 'pipelines', 'tests']
  if fs.is_file(d / 'meson.build')
    subdir(d)
  endif
endforeach
