# SPDX-License-Identifier: MIT
# The `regolith` executable. Each sub-command adds its source file and the module dependency it
# needs (core_dep, seismic_dep, ...) here, plus one X(...) line in commands.h.
pipeline_sources = files('regolith.c', 'cli.c', 'pipeline_util.c', 'progress.c', 'cmd_run.c',
  'cmd_pour.c', 'cmd_info.c', 'cmd_scene.c', 'cmd_render.c', 'frames.c', 'cmd_export.c')
pipeline_deps = [m_dep, core_dep, seismic_dep, render_dep, hdf5_dep]
if not plplot_dep.found()
  error('regolith report needs PLplot: Debian libplplot-dev plplot-driver-cairo (.ci/install-deps)')
endif
pipeline_sources += files('cmd_report.c', 'report_figures.c', 'report_html.c', 'report_json.c')
pipeline_deps += [plplot_dep, cjson_dep]
pipeline_sources += files('cmd_scaling.c', 'scaling_pool.c', 'scaling_collect.c', 'pipeline_h5.c',
  'scaling_page.c', 'cmd_sweep.c', 'sweep_plan.c', 'sweep_dir.c', 'sweep_collect.c', 'sweep_table.c',
  'sweep_status.c', 'sweep_slurm.c', 'sweep_plot.c', 'sweep_text.c', 'convection_run.c', 'scaling_critical.c')
pipeline_deps += [scaling_dep]

# Where the program looks for data/ (pipeline_util.c): the build root tells the build tree's
# binary from an installed one; bin/../share/regolith finds a moved or DESTDIR prefix.
pipeline_args = [
  '-DREGOLITH_BUILD_ROOT="' + meson.project_build_root() + '"',
  '-DREGOLITH_EXE_TO_DATADIR="../' + get_option('datadir') + '/regolith"',
]
regolith_exe = executable('regolith', pipeline_sources,
  dependencies : pipeline_deps,
  c_args : pipeline_args,
  install : true)

# The Python package `regolith` (pipelines/python/regolith: numpy + h5py), installed into the
# site-packages of the python3 meson finds, under the install prefix.
py_inst = import('python').find_installation('python3', required : false)
if py_inst.found()
  py_inst.install_sources(files('python/regolith/__init__.py'), subdir : 'regolith',
    pure : true)
endif
# The run file's layout as JSON (`regolith info --layout`, from core/sim/runfile_layout.h),
# generated at build time and installed beside the package, which reads every group and
# dataset name from it rather than spelling them itself.
layout_json = custom_target('layout.json', output : 'layout.json',
  command : [regolith_exe, 'info', '--layout'], capture : true, build_by_default : true,
  install : py_inst.found(),
  install_dir : py_inst.found() ? py_inst.get_install_dir(pure : true) / 'regolith' : '')

# Installed data: the scenes (and plans, where there are any) beside the tables that
# seismic/meson.build installs, so `regolith run quick` works without the source tree; the
# program looks in $REGOLITH_DATA, the source tree, then here (pipeline_util.c).
install_subdir('../data/scenes', install_dir : get_option('datadir') / 'regolith')
if fs.is_dir('../data/plans')
  install_subdir('../data/plans', install_dir : get_option('datadir') / 'regolith')
endif

# The man page and the bash completion, generated from the option tables (cli.c) and each
# command's --help text by the program itself.
custom_target('regolith.1',
  output : 'regolith.1',
  command : [regolith_exe, 'help', '--man'],
  capture : true,
  install : true,
  install_dir : get_option('mandir') / 'man1')
subdir('completion') # the script must be named regolith: its own folder in the build tree
