# SPDX-License-Identifier: MIT
# pipelines suite: the `regolith report` command end to end (files, JSON numbers, exit codes for
# malformed input) and its HTML opened in headless Chromium; pour/run/resume (run_resume), the
# strict option parsers (parse), hostile command lines (cli), a full disk (full_disk: a small
# tmpfs as root, else ulimit -f) and SIGKILL at random moments (kill_resume, ~1 min).
# Under AddressSanitizer, third-party font caches are not reported as leaks (lsan.supp).
report_env = {'LSAN_OPTIONS' : 'suppressions=' + (meson.current_source_dir() / 'lsan.supp')}
png_check = executable('png_check', 'png_check.c', dependencies : [png_dep])
test('report_cli', find_program('test_report_cli.sh'),
  args : [regolith_exe, png_check, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 60)
test('report_browser', find_program('test_report_browser.sh'),
  args : [regolith_exe, png_check, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 180, is_parallel : false)
test('run_resume', find_program('test_run.sh'),
  args : [regolith_exe, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 300, is_parallel : false)
test('scaling', find_program('test_scaling.sh'),
  args : [regolith_exe, png_check, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 420, is_parallel : false)
test_parse = executable('test_parse', 'test_parse.c',
  meson.project_source_root() / 'pipelines' / 'pipeline_util.c',
  meson.project_source_root() / 'pipelines' / 'cli.c',
  include_directories : [test_inc, include_directories('../../pipelines')],
  dependencies : [core_dep, seismic_dep, m_dep])
test('parse', test_parse, suite : 'pipelines', timeout : 30)
# issue 24 items 4 and 7: the CSV, #SBATCH and terminal quoting of pipelines/sweep_text.c
test_sweep_text = executable('test_sweep_text', 'test_sweep_text.c',
  meson.project_source_root() / 'pipelines' / 'sweep_text.c',
  include_directories : [test_inc, include_directories('../../pipelines')],
  dependencies : [core_dep, scaling_dep, m_dep])
test('sweep_text', test_sweep_text, suite : 'pipelines', timeout : 30)
# issue 24 items 4, 7, 8, 9, 10, 11: what a sweep takes from its plan, folder name, Slurm
# options and manifest, and a bed's string size (no simulation: a few seconds)
test('sweep_input', find_program('test_sweep_input.sh'),
  args : [regolith_exe, meson.project_source_root()], suite : 'pipelines', timeout : 120)
test('cli', find_program('test_cli.sh'),
  args : [regolith_exe, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 120)
test('full_disk', find_program('test_full_disk.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 120, is_parallel : false)
test('kill_resume', find_program('test_kill_resume.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 300, is_parallel : false)
test('convection', find_program('test_convection.sh'),
  args : [regolith_exe, png_check, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 120)
test('sweep', find_program('test_sweep.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 300, is_parallel : false)
# issue 13: what run, bed and checkpoint files say about themselves (strings, units, author,
# provenance), info --json and --progress-json; the Python package (skips, 77, without numpy,
# h5py and matplotlib).
test('data', find_program('test_data.sh'),
  args : [regolith_exe, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 120)
test('python', find_program('test_python.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 120)
test('inputs', find_program('test_inputs.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 180)
test('install', find_program('test_install.sh'),
  args : [meson.project_build_root()],
  depends : [regolith_exe, regolith_completion],
  suite : 'pipelines', timeout : 120)
# the bash completion, sourced from the build tree: `scaling critical-speed --from`'s options,
# `scaling convection`, and every option each --help lists is offered (a second)
test('completion', find_program('test_completion.sh'),
  args : [regolith_exe, regolith_completion],
  suite : 'pipelines', timeout : 60)
# issue 14: `regolith sweep plot` (PNG size, defaults from the manifest, bad --x/--y/--z names
# exit 2) on two small --test-size sweeps; the M14 campaign's plans all expand, two full plans'
# Slurm scripts (--slurm-dry-run), the plan keys persist and snapshots.
# (about 20 s each on an idle machine; the timeouts leave room for ASan on a loaded one)
test('sweep_plot', find_program('test_sweep_plot.sh'),
  args : [regolith_exe, png_check, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 300)
test('critical_speed', find_program('test_critical_speed.sh'),
  args : [regolith_exe, png_check],
  env : report_env, suite : 'pipelines', timeout : 60)
test('m14_plans', find_program('test_m14_plans.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 120)
test('m14_page', find_program('test_m14_page.sh'),
  args : [regolith_exe, png_check, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 600)
# issue 22: the rise detector online (the run's /summary) = offline (the table from /observables)
test('rise_online', find_program('test_rise_online.sh'),
  args : [regolith_exe, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 300, is_parallel : false)
# issue 24: a sweep folder's inputs never written over (critical-speed's outputs, a plan inside
# -o), the same runs never counted twice, writes never through links (one tiny sweep, seconds)
test('sweep_safe', find_program('test_sweep_safe.sh'),
  args : [regolith_exe, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 180)
# issue 24: fault injection into a sweep folder (two processes, SIGKILL of the parent and of the
# group, a live running mark, links in state/, a full disk at every write as root): ~1-2 min,
# timing-sensitive (a killed parent's workers must be gone within 2 s), so alone
test('sweep_faults', find_program('test_sweep_faults.sh'),
  args : [regolith_exe, meson.project_source_root()],
  env : report_env, suite : 'pipelines', timeout : 600, is_parallel : false)
# issue 25 item 8: `regolith export` (LAMMPS dump and VTK) read back by independent parsers and
# compared with the run file (h5py), its frame selection, output checks and bad input.
test('export', find_program('test_export.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 300)
# issue 25 item 1: the XDMF sidecar of a run file with & < > " ' in its name is well-formed XML.
test('sidecar', find_program('test_sidecar.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 120)
# issue 25 item 5: a mistyped scene or plan name names the places looked in and the nearest name.
test('lookup', find_program('test_lookup.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 60)
# issue 22 item 6: a campaign continues on a fresh machine from its committed rows (sweep run
# --rows): nothing reruns, the tables are the same bytes, bad tables refused (tiny sweeps)
test('sweep_rows', find_program('test_sweep_rows.sh'),
  args : [regolith_exe],
  env : report_env, suite : 'pipelines', timeout : 180)
# issue 22 item 8: M14's statements against fake committed rows with known verdicts
test('m14_verdicts', find_program('test_m14_verdicts.sh'),
  args : [meson.project_source_root()], suite : 'pipelines', timeout : 60)
# issue 25 item 2: sweep plot's point means are points.csv's (one scaling_point_stats)
test('point_stats', find_program('test_point_stats.sh'),
  args : [regolith_exe], env : report_env, suite : 'pipelines', timeout : 120)
