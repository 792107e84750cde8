test_env = environment()
test_env.set('SHAKELAB_SHARED', meson.project_source_root() / '..' / 'shared')
test_env.set('SHAKELAB_SOURCE', meson.project_source_root())
# no test reads the settings of whoever runs it: an XDG folder that is not
# there, and none of shakelab's variables (test_config.sh sets its own)
test_env.set('XDG_CONFIG_HOME', meson.project_build_root() / 'tests-no-xdg-config')
test_env.set('SHAKELAB_SURFACE', '')
test_env.set('SHAKELAB_OUT_DIR', '')

# the C tests, one per module, each linked with the module it tests
c_tests = {
  'solver': [model_dep],
  'spectrum': [model_dep],
  'simqke': [model_dep],
  'paper': [model_dep],
  'fragility': [model_dep],
  'record': [formats_dep],
  'chanmap': [formats_dep],
  'signal': [reduce_dep],
  'reducer': [reduce_dep],
  'store': [store_dep, sqlite_dep],
  'drivers': [acq_dep],
  'lab': [lab_dep],
}
foreach name, deps : c_tests
  exe = executable('test_' + name, 'test_' + name + '.c', dependencies: deps)
  test(name, exe, env: test_env, suite: 'unit', timeout: 300)
endforeach

# the command line end to end, with sox, sqlite3 and Chromium as clients
test('cli', find_program('test_cli.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
test('compare', find_program('test_compare.sh'), args: [shakelab], env: test_env,
  suite: 'cli', timeout: 300)
test('daq', find_program('test_daq.sh'), args: [shakelab], env: test_env, suite: 'daq',
  timeout: 300)
test('reduce', find_program('test_reduce.sh'), args: [shakelab], env: test_env, suite: 'daq',
  timeout: 300)
# mu_d as a distribution: a spread of 0 is the fixed campaign, the draws, the bands
test('mudist', find_program('test_mudist.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
# the model at each run's achieved input: sox and slide as the oracle
test('runmodel', find_program('test_runmodel.sh'), args: [shakelab], env: test_env, suite: 'daq',
  timeout: 300)
# a run's quick look: beside the file, against the store, the SVG check, Chromium
test('quicklook', find_program('test_quicklook.sh'), args: [shakelab], env: test_env, suite: 'daq',
  timeout: 300)
# export as CSV and JSON, DesignSafe's layout and HDF5, read back by csv, json, soundfile, h5dump, h5py
test('export', find_program('test_export.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
# triggered recording: the same data, the trigger frame, the lengths, a stop
# before the trigger
test('trigger', find_program('test_trigger.sh'), args: [shakelab], env: test_env, suite: 'daq',
  timeout: 300)
# run plans: made, imported, exported, and bad ones refused by line
test('plan', find_program('test_plan.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
# drive files: made, read by python and sox, checked against a table, played
test('drive', find_program('test_drive.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
# help, the man page and bash completion against what --help lists
test('help', find_program('test_help.sh'),
  args: [shakelab, meson.project_source_root(), meson.project_build_root()], env: test_env,
  suite: 'cli', timeout: 300)
# the settings: command line > environment > ./shakelab.ini > XDG > default
test('config', find_program('test_config.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
# the lab's commands at their edges: units, scaling, CSV, against python3
test('labcli', find_program('test_lab.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
# the command line a lab lives in: which runs count, runs corrected, campaigns
test('runs', find_program('test_runs.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
# a hostile user: crafted, damaged, foreign and read-only stores
test('attack', find_program('test_attack.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)
# the store shared: a run while a large campaign is written, a killed writer
test('concurrent', find_program('test_concurrent.sh'), args: [shakelab], env: test_env,
  suite: 'cli', timeout: 300)
# the threaded commands on 1 and 4 threads (under ThreadSanitizer in build-tsan)
test('threads', find_program('test_threads.sh'), args: [shakelab], env: test_env,
  suite: 'threads', timeout: 600)
# the real comedi stack: Debian's kernel under qemu
test('comedi-vm', find_program('comedi_vm.sh'),
  args: [shakelab, meson.project_build_root() / 'vm-cache'], suite: 'vm', timeout: 900)
# every header compiles on its own
test('headers', find_program('headers.sh'),
  args: [cc.cmd_array()[0], meson.project_source_root(), meson.project_build_root()],
  suite: 'build')

# meson test --setup valgrind --suite unit: the C tests under memcheck
valgrind = find_program('valgrind', required: false)
if valgrind.found()
  add_test_setup('valgrind',
    exe_wrapper: [valgrind, '--quiet', '--error-exitcode=1', '--leak-check=full',
                  '--errors-for-leak-kinds=definite', '--show-leak-kinds=definite'],
    timeout_multiplier: 20)
endif

# libFuzzer targets (-Dfuzz=true): each run for a bounded time from its seed
# corpus (SHAKELAB_FUZZ_SECONDS, default 25); a crash fails the test
if get_option('fuzz')
  subdir('fuzz')
endif
