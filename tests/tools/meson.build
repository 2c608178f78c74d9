# SPDX-License-Identifier: MIT
# Source checks (suite "tools"): the include diagram and the one-way dependencies between a
# library's files (check_includes.py), and the check's own self-test on bad trees.
python3 = find_program('python3')
check_includes = files('check_includes.py')
test('includes', python3,
  args : [check_includes, meson.project_source_root(), '--build', meson.project_build_root()],
  suite : 'tools', timeout : 60)
test('includes_self_test', python3, args : [check_includes, '--self-test'],
  suite : 'tools', timeout : 60)
# One error convention: no header takes a caller's char *err, size_t len (check_errors.py).
check_errors = files('check_errors.py')
test('errors', python3, args : [check_errors, meson.project_source_root()],
  suite : 'tools', timeout : 30)
test('errors_self_test', python3, args : [check_errors, '--self-test'],
  suite : 'tools', timeout : 30)
