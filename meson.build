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
inih_dep = dependency('inih')
nettle_dep = dependency('nettle')
plplot_dep = dependency('plplot')
soxr_dep = dependency('soxr')
hdf5_dep = dependency('hdf5', language: 'c')

inc = include_directories('.', 'src')

# -Dfuzz=true (clang, with -Db_sanitize=address,undefined): every library is
# built for libFuzzer's coverage, and tests/fuzz/ adds the fuzz targets
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang (CC=clang meson setup ...)')
  endif
  add_project_arguments('-fsanitize=fuzzer-no-link', language: 'c')
endif

version_h = configuration_data()
version_h.set_quoted('SL_VERSION', meson.project_version())
configure_file(output: 'sl_version.h', configuration: version_h)
add_project_arguments('-include', meson.current_build_dir() / 'sl_version.h', language: 'c')

# model/ — pure numerics; includes nothing outside itself
model_lib = static_library('sl_model',
  'src/model/solver.c',
  'src/model/spectrum.c',
  'src/model/nehrp.c',
  'src/model/simqke.c',
  'src/model/campaign.c',
  'src/model/fragility.c',
  'src/model/friction.c',
  'src/model/paper.c',
  'src/model/baseline.c',
  include_directories: inc,
  # GCC's -O2 'very cheap' model leaves the synthesis and oscillator lanes
  # scalar; these loops are element-wise, so vectorising changes no value
  c_args: cc.get_supported_arguments('-fvect-cost-model=dynamic'),
  dependencies: [m_dep, thread_dep])
model_dep = declare_dependency(link_with: model_lib, include_directories: inc,
  dependencies: [m_dep, thread_dep])

subdir('schema')

# formats/ — every file format (records; later channel maps and files)
formats_lib = static_library('sl_formats',
  'src/formats/record.c', 'src/formats/chanmap.c', 'src/formats/chanfile.c',
  'src/formats/hash.c', 'src/formats/runmeta.c', 'src/formats/ini.c', 'src/formats/escape.c',
  'src/formats/config.c', 'src/formats/csv.c', 'src/formats/table.c', 'src/formats/drivefile.c',
  'src/formats/json.c', 'src/formats/hdf5.c', 'src/formats/path.c',
  include_directories: inc, dependencies: [model_dep, inih_dep, sndfile_dep, nettle_dep, hdf5_dep])
formats_dep = declare_dependency(link_with: formats_lib,
  dependencies: [model_dep, inih_dep, sndfile_dep, nettle_dep, hdf5_dep])

# drivers/ — one file per driver and the static table; comedi when found
driver_src = ['drivers/drivers.c', 'drivers/sim.c', 'drivers/replay.c']
driver_args = []
if comedi_dep.found()
  driver_src += 'drivers/comedi.c'
  driver_args += '-DSL_HAVE_COMEDI'
endif
drivers_lib = static_library('sl_drivers', driver_src, include_directories: inc,
  c_args: driver_args, dependencies: [formats_dep, comedi_dep])
drivers_dep = declare_dependency(link_with: drivers_lib, compile_args: driver_args,
  dependencies: [formats_dep, comedi_dep])

# acq/ — the acquisition loop
acq_lib = static_library('sl_acq', 'src/acq/acq.c', 'src/acq/trigger.c', include_directories: inc,
  dependencies: [drivers_dep])
acq_dep = declare_dependency(link_with: acq_lib, dependencies: [drivers_dep])

# reduce/ — signal processing and per-run reduction (pure)
reduce_lib = static_library('sl_reduce', 'src/reduce/signal.c', 'src/reduce/reduce.c',
  include_directories: inc, dependencies: [formats_dep, soxr_dep])
reduce_dep = declare_dependency(link_with: reduce_lib, dependencies: [formats_dep, soxr_dep])

# report/ — what shakelab shows: the terminal and CSV tables, the HTML report
# and its figures (PLplot), rendered from plain data; no store inside
report_lib = static_library('sl_report', 'src/report/plot.c', 'src/report/tables.c',
  'src/report/text.c',
  'src/report/html.c', 'src/report/page.c', 'src/report/quicklook.c', include_directories: inc,
  dependencies: [model_dep, plplot_dep])
report_dep = declare_dependency(link_with: report_lib, dependencies: [model_dep, plplot_dep])

# store/ — SQLite access, one file per entity, and the embedded migrations;
# it keeps reductions (reduce/reduction.h, a type) without the reducer
store_lib = static_library('sl_store', 'src/store/store.c', 'src/store/motions.c',
  'src/store/campaigns.c', 'src/store/runs.c', 'src/store/friction.c', 'src/store/turns.c',
  'src/store/plans.c',
  migrations_c,
  include_directories: inc, dependencies: [formats_dep, sqlite_dep])
store_dep = declare_dependency(link_with: store_lib, dependencies: [formats_dep, sqlite_dep])

# lab/ — what a lab does with the parts: a run from driver to store, runs
# reduced again and recovered, motion sets, campaigns, the demo
lab_lib = static_library('sl_lab', 'src/lab/runfile.c', 'src/lab/record.c', 'src/lab/runs.c',
  'src/lab/motions.c', 'src/lab/campaign.c', 'src/lab/compare.c', 'src/lab/report.c', 'src/lab/quicklook.c', 'src/lab/export.c',
  'src/lab/demo.c', 'src/lab/slide.c', 'src/lab/runmodel.c', 'src/lab/replay.c', 'src/lab/spectrum.c',
  'src/lab/drive.c', 'src/lab/plan.c', 'src/lab/drivefiles.c', 'src/lab/play.c',
  include_directories: inc, dependencies: [acq_dep, reduce_dep, store_dep, report_dep])
lab_dep = declare_dependency(link_with: lab_lib,
  dependencies: [acq_dep, reduce_dep, store_dep, report_dep])

shakelab = executable('shakelab',
  'src/cli/main.c', 'src/cli/args.c', 'src/cli/cmd_motion.c', 'src/cli/cmd_slide.c',
  'src/cli/cmd_predict.c', 'src/cli/cmd_demo.c', 'src/cli/cmd_record.c', 'src/cli/cmd_runs.c',
  'src/cli/cmd_reduce.c', 'src/cli/cmd_friction.c', 'src/cli/cmd_compare.c',
  'src/cli/cmd_report.c', 'src/cli/cmd_export.c', 'src/cli/cmd_config.c', 'src/cli/targets.c',
  'src/cli/cmd_campaigns.c', 'src/cli/cmd_plan.c', 'src/cli/cmd_spectrum.c',
  'src/cli/cmd_drive.c',
  include_directories: inc,
  dependencies: [lab_dep],
  install: true)

# the manual page, and bash completion where bash-completion looks (its
# pkg-config variable, under this prefix; else the usual place)
install_man('src/cli/shakelab.1')
bash_completion_dep = dependency('bash-completion', required: false)
if bash_completion_dep.found()
  bash_completions_dir = bash_completion_dep.get_variable(pkgconfig: 'completionsdir',
    pkgconfig_define: ['datadir', get_option('prefix') / get_option('datadir')])
else
  bash_completions_dir = get_option('datadir') / 'bash-completion' / 'completions'
endif
install_data('src/cli/shakelab.bash', install_dir: bash_completions_dir, rename: 'shakelab')

subdir('tests')
subdir('bench')

summary({
  'sqlite3': sqlite_dep.version(),
  'sndfile': sndfile_dep.version(),
  'hdf5': hdf5_dep.version(),
  'comedi driver': comedi_dep.found(),
  'bash completions': bash_completions_dir,
}, section: 'shakelab')
