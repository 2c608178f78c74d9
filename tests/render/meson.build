# SPDX-License-Identifier: MIT
# The render suite: pixel checks on a known scene, PNG round trip, and `regolith render` end to
# end on run files the test writes with core's run-file writer (runfile.h). The frame-rate benchmark is a benchmark() target.
# Under AddressSanitizer, ignore the few hundred bytes OSMesa itself never frees (see lsan.supp).
render_test_env = environment()
render_test_env.set('LSAN_OPTIONS', 'suppressions=' + meson.current_source_dir() / 'lsan.supp')

test_render_scene = executable('test_render_scene', files('test_render_scene.c'),
  include_directories : test_inc,
  dependencies : [render_dep])
test('scene', test_render_scene, suite : 'render', env : render_test_env, timeout : 60)

test_render_png = executable('test_render_png', files('test_render_png.c'),
  include_directories : test_inc,
  dependencies : [render_dep, png_dep])
test('png', test_render_png, args : [meson.current_build_dir()], suite : 'render',
  env : render_test_env, timeout : 60)

test_render_cmd = executable('test_render_cmd', files('test_render_cmd.c'),
  include_directories : test_inc,
  dependencies : [render_dep, png_dep, core_dep, hdf5_dep])
test('command', test_render_cmd, args : [regolith_exe, meson.current_build_dir()],
  depends : regolith_exe, suite : 'render', env : render_test_env, timeout : 120)

bench_render = executable('bench_render', files('bench_render.c'),
  include_directories : test_inc,
  dependencies : [core_dep, hdf5_dep, m_dep])
benchmark('render-fps', bench_render, args : [regolith_exe, meson.current_build_dir()],
  depends : regolith_exe, suite : 'render', timeout : 600)
