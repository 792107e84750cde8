# The fuzz targets, each linked with the module it attacks and libFuzzer
fuzz_targets = {
  'record': [formats_dep],
  'chanmap': [formats_dep],
  'runmeta': [formats_dep],
  'reducer': [lab_dep],
}
fuzz_run = find_program('run.sh')
foreach name, deps : fuzz_targets
  exe = executable('fuzz_' + name, 'fuzz_' + name + '.c', dependencies: deps,
    c_args: ['-D_GNU_SOURCE'], link_args: ['-fsanitize=fuzzer'])
  test('fuzz-' + name, fuzz_run,
    args: [exe, meson.current_source_dir() / 'corpus' / name],
    suite: 'fuzz', timeout: 600)
endforeach
