# The benchmarks print figures and are not tested; their generated meshes and plots are.
rayterm_add_test(bench SOURCES bench_meshes_test.cpp plot_test.cpp LIBS rayterm_bench)
