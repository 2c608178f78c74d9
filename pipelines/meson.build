# SPDX-License-Identifier: MIT
# The `regolith` executable. Each sub-command adds its source file and the module dependency it
# needs (core_dep, seismic_dep, ...) here, plus one X(...) line in commands.h.
pipeline_sources = files('regolith.c', 'pipeline_util.c', 'cmd_run.c', 'cmd_render.c')
pipeline_deps = [m_dep, core_dep, seismic_dep, render_dep, hdf5_dep]
if not plplot_dep.found()
  error('regolith report needs PLplot: Debian libplplot-dev plplot-driver-cairo (.ci/install-deps)')
endif
pipeline_sources += files('cmd_report.c', 'report_figures.c', 'report_html.c', 'report_json.c')
pipeline_deps += [plplot_dep, cjson_dep]
pipeline_sources += files('cmd_scaling.c', 'scaling_pool.c', 'scaling_collect.c',
  'scaling_page.c', 'cmd_sweep.c', 'sweep_plan.c', 'sweep_dir.c', 'sweep_collect.c', 'sweep_slurm.c')
pipeline_deps += [scaling_dep]

regolith_exe = executable('regolith', pipeline_sources,
  dependencies : pipeline_deps,
  install : true)

# The Python package `regolith` (pipelines/python/regolith: numpy + h5py), installed into the
# site-packages of the python3 meson finds, under the install prefix.
py_inst = import('python').find_installation('python3', required : false)
if py_inst.found()
  py_inst.install_sources(files('python/regolith/__init__.py'), subdir : 'regolith',
    pure : true)
endif
