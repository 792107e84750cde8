bench_model = executable('bench_model', 'bench_model.c', dependencies: [model_dep])
