project('shakelab', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.0',
  default_options: ['c_std=c11', 'warning_level=2', 'werror=true', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE', language: 'c')

m_dep = cc.find_library('m')
thread_dep = dependency('threads')
sqlite_dep = dependency('sqlite3')
sndfile_dep = dependency('sndfile')
comedi_dep = dependency('comedilib', required: get_option('comedi'))

inc = include_directories('src', 'drivers')

# model/ — pure numerics; includes nothing outside itself
model_lib = static_library('sl_model',
  'src/model/solver.c',
  'src/model/spectrum.c',
  'src/model/nehrp.c',
  'src/model/simqke.c',
  'src/model/campaign.c',
  include_directories: inc,
  dependencies: [m_dep, thread_dep])
model_dep = declare_dependency(link_with: model_lib, include_directories: inc,
  dependencies: [m_dep, thread_dep])

subdir('tests')

summary({
  'sqlite3': sqlite_dep.version(),
  'sndfile': sndfile_dep.version(),
  'comedi driver': comedi_dep.found(),
}, section: 'shakelab')
