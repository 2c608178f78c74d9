# SPDX-License-Identifier: MIT
# Tests, one folder per module, each registering its own suite (core, scaling, seismic, render,
# pipelines). The `slow` suite is only registered with -Dslow_tests=true.
test_inc = include_directories('.')
foreach d : ['core', 'scaling', 'seismic', 'render', 'pipelines', 'bench', 'tools', 'fuzz']
  if fs.is_file(d / 'meson.build')
    subdir(d)
  endif
endforeach
