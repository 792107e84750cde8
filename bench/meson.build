bench_model = executable('bench_model', 'bench_model.c', dependencies: [model_dep])
bench_drive = executable('bench_drive', 'bench_drive.c', dependencies: [lab_dep])
bench_runmodel = executable('bench_runmodel', 'bench_runmodel.c', dependencies: [model_dep])
