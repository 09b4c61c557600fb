# Google Benchmark targets: `make bench` runs grasp_bench. Figures are medians of repetitions.
find_package(benchmark REQUIRED)
add_executable(grasp_bench
  bench_main.cpp
  memory_pass_bench.cpp
)
target_link_libraries(grasp_bench PRIVATE grasp_core benchmark::benchmark)
grasp_target_warnings(grasp_bench)
