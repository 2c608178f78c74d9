# SPDX-License-Identifier: MIT
# Core engine tests (suite "core"): analytic two-body physics, conservation, neighbour search,
# convergence order, the stiffness rule and the build itself.
core_tests = {
  'build' : 30,
  'error' : 30,
  'normal_impact' : 120,
  'friction' : 60,
  'gas' : 120,
  'neighbor' : 60,
  'leapfrog' : 60,
  'gravity' : 30,
  'threads' : 60,
  'scene' : 30,
  'walls' : 60,
  'golden' : 30,
  'disk_full' : 60,
  'bed_inputs' : 30,
  'scene_inputs' : 30,
  'runfile' : 120,
  'bowl' : 120,
  'surface' : 60,
  'wall_candidates' : 60,
  'rise' : 30,
}
foreach name, timeout : core_tests
  exe = executable('test_core_' + name, 'test_' + name + '.c',
    include_directories : test_inc,
    c_args : ['-DREGOLITH_SCENES="' + (meson.project_source_root() / 'data' / 'scenes') + '"'],
    dependencies : [core_dep])
  test(name, exe, suite : 'core', timeout : timeout)
endforeach
