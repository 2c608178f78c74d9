# SPDX-License-Identifier: MIT
# Fuzz harnesses (issue 11). Each harness is built twice:
#  - always, with the compiler of the build (gcc), linked to a plain-main driver and registered
#    in the normal suite "fuzz": it replays tests/fuzz/regressions/HARNESS/ (every input that
#    ever crashed) and the seed corpus;
#  - with -Dfuzz=true and CC=clang, as a libFuzzer binary fuzz-HARNESS with ASan + UBSan
#    (see .ci/fuzz, which fuzzes each for a bounded time).
fuzz_inc = include_directories('../../core/engine', '../../core/sim')
fuzz_harnesses = {
  'scene' : [core_dep],
  'body' : [seismic_dep],
  'csv' : [seismic_dep],
  'bed' : [core_dep],
  'sweep' : [core_dep, seismic_dep, scaling_dep, hdf5_dep, cjson_dep, m_dep],
}
# the sweep harness compiles the plan and manifest readers of pipelines/ (an executable there)
sweep_src = meson.project_source_root() / 'pipelines'
fuzz_sources = {
  'sweep' : [sweep_src / 'sweep_plan.c', sweep_src / 'sweep_dir.c', sweep_src / 'sweep_text.c',
             sweep_src / 'pipeline_util.c', sweep_src / 'scaling_pool.c',
             sweep_src / 'convection_run.c', sweep_src / 'cli.c'],
}
fuzz_pipelines_inc = include_directories('../../pipelines')
foreach name, deps : fuzz_harnesses
  exe = executable('fuzz_replay_' + name, 'fuzz_' + name + '.c', 'driver.c',
    fuzz_sources.get(name, []),
    include_directories : [test_inc, fuzz_inc, fuzz_pipelines_inc],
    c_args : pipeline_args,
    dependencies : deps)
  # also in suite core, so that .ci/run replays them under ASan + UBSan too
  test('replay_' + name, exe, suite : ['fuzz', 'core'], timeout : 120,
    env : {'LSAN_OPTIONS' : 'suppressions=' + (meson.current_source_dir() / 'lsan.supp'),
           'ASAN_OPTIONS' : 'detect_leaks=1:suppressions=' + (meson.current_source_dir() / 'asan.supp')},
    args : [meson.current_source_dir() / 'regressions' / name,
            meson.current_source_dir() / 'corpus' / name]
           + (name == 'scene' ? [meson.project_source_root() / 'data' / 'scenes'] : [])
           + (name == 'csv' ? [meson.project_source_root() / 'data'] : [])
           + (name == 'sweep' ? [meson.project_source_root() / 'data' / 'plans'] : []))
  if get_option('fuzz')
    executable('fuzz-' + name, 'fuzz_' + name + '.c', fuzz_sources.get(name, []),
      include_directories : [test_inc, fuzz_inc, fuzz_pipelines_inc],
      dependencies : deps,
      c_args : pipeline_args + ['-fsanitize=fuzzer,address,undefined',
                                '-fno-sanitize-recover=undefined'],
      link_args : ['-fsanitize=fuzzer,address,undefined'])
  endif
endforeach
