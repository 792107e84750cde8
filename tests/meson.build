test_env = environment()
test_env.set('SHAKELAB_SHARED', meson.project_source_root() / '..' / 'shared')
test_env.set('SHAKELAB_SOURCE', meson.project_source_root())

foreach t : ['solver', 'spectrum', 'simqke', 'paper', 'fragility']
  exe = executable('test_' + t, 'test_' + t + '.c', dependencies: [model_dep])
  test(t, exe, env: test_env, suite: 'unit', timeout: 300)
endforeach

test('record', executable('test_record', 'test_record.c', dependencies: [formats_dep]),
  env: test_env, suite: 'unit')

test('cli', find_program('test_cli.sh'), args: [shakelab], env: test_env, suite: 'cli',
  timeout: 300)

test('headers', find_program('headers.sh'),
  args: [cc.cmd_array()[0], meson.project_source_root(), meson.project_build_root()],
  suite: 'unit')

test('chanmap', executable('test_chanmap', 'test_chanmap.c', dependencies: [formats_dep]),
  suite: 'unit')

test('daq', find_program('test_daq.sh'), args: [shakelab], env: test_env, suite: 'daq',
  timeout: 300)

test('comedi-vm', find_program('comedi_vm.sh'),
  args: [shakelab, meson.project_build_root() / 'vm-cache'], suite: 'vm', timeout: 900)

test('reduce', find_program('test_reduce.sh'), args: [shakelab], env: test_env, suite: 'daq',
  timeout: 300)

test('signal', executable('test_signal', 'test_signal.c', dependencies: [reduce_dep]),
  suite: 'unit')

test('compare', find_program('test_compare.sh'), args: [shakelab], env: test_env,
  suite: 'cli', timeout: 300)
