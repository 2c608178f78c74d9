# SPDX-License-Identifier: MIT
# pipelines suite: the `regolith report` command end to end (files, JSON numbers, exit codes for
# malformed input) and its HTML opened in headless Chromium.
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
  suite : 'pipelines', timeout : 300, is_parallel : false)
test('scaling', find_program('test_scaling.sh'),
  args : [regolith_exe, png_check],
  env : report_env, suite : 'pipelines', timeout : 420, is_parallel : false)
test('inputs', find_program('test_inputs.sh'),
  args : [regolith_exe, meson.project_source_root()],
  suite : 'pipelines', timeout : 180)
