# Micro benchmarks (Google Benchmark): filter step times. Added by the top-level CMakeLists only
# when the benchmark package is found.
add_executable(kfloc_filter_bench filter_bench.cpp)
target_link_libraries(kfloc_filter_bench PRIVATE kfloc_filter benchmark::benchmark kfloc_warnings)
set_target_properties(kfloc_filter_bench PROPERTIES OUTPUT_NAME kfloc-filter-bench)
