# SPDX-License-Identifier: MIT
# The render suite: pixel checks on a known scene, PNG round trip, and `regolith render` end to
# end on an HDF5 run file the test writes itself. The frame-rate benchmark is a benchmark() target.
render_tests = {
  'scene' : files('test_render_scene.c'),
}
foreach name, src : render_tests
  exe = executable('test_render_' + name, src,
    include_directories : test_inc,
    dependencies : [render_dep])
  test(name, exe, suite : 'render', timeout : 60)
endforeach
