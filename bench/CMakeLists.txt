# Micro benchmarks (Google Benchmark): filter step times. Added by the top-level CMakeLists only
# when the benchmark package is found.
add_executable(kfloc_filter_bench filter_bench.cpp)
target_link_libraries(kfloc_filter_bench PRIVATE kfloc_filter benchmark::benchmark kfloc_warnings)
set_target_properties(kfloc_filter_bench PROPERTIES OUTPUT_NAME kfloc-filter-bench)

# kfloc's step against the bare Eigen step of the same models, in the build's flags (-O2) and
# in -O3 -march=native (the flags a user may build a vehicle's estimator with).
add_executable(kfloc_step_vs_bare_bench step_vs_bare_bench.cpp)
target_link_libraries(kfloc_step_vs_bare_bench PRIVATE kfloc_filter benchmark::benchmark kfloc_warnings)
set_target_properties(kfloc_step_vs_bare_bench PROPERTIES OUTPUT_NAME kfloc-step-vs-bare)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native KFLOC_HAS_MARCH_NATIVE)
if(KFLOC_HAS_MARCH_NATIVE)
  add_executable(kfloc_step_vs_bare_native_bench step_vs_bare_bench.cpp)
  target_link_libraries(kfloc_step_vs_bare_native_bench PRIVATE kfloc_filter benchmark::benchmark
                        kfloc_warnings)
  # GCC 12 reports false maybe-uninitialized warnings inside its AVX-512 headers under Eigen.
  target_compile_options(kfloc_step_vs_bare_native_bench PRIVATE -O3 -march=native
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  set_target_properties(kfloc_step_vs_bare_native_bench PROPERTIES OUTPUT_NAME kfloc-step-vs-bare-native)
endif()
