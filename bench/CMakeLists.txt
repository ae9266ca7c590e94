# Benchmarks print figures; they are never timed tests.
find_package(benchmark REQUIRED)

# The force balance's kernels on the stored paper configurations.
add_executable(resistance_kernels_bench resistance_kernels.cpp)
target_link_libraries(resistance_kernels_bench PRIVATE thicken thicken_warnings benchmark::benchmark)
target_include_directories(resistance_kernels_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(resistance_kernels_bench PRIVATE
  THICKEN_BENCH_CONFIGS="${CMAKE_CURRENT_SOURCE_DIR}/configs")
