# SPDX-License-Identifier: MIT
# The `regolith` executable. Each sub-command adds its source file and the module dependency it
# needs (core_dep, seismic_dep, ...) here, plus one X(...) line in commands.h.
pipeline_sources = files('regolith.c', 'cmd_render.c')
pipeline_deps = [m_dep, render_dep, hdf5_dep]

regolith_exe = executable('regolith', pipeline_sources,
  dependencies : pipeline_deps,
  install : true)
