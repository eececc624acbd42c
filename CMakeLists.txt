cmake_minimum_required(VERSION 3.21)  # install(IMPORTED_RUNTIME_ARTIFACTS)
project(kfloc VERSION 0.1.0 LANGUAGES C CXX)

# One build for everything: libraries, processes, tests, benchmarks.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

option(KFLOC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(KFLOC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(KFLOC_WERROR "Treat warnings as errors" OFF)
# e.g. address,undefined: scripts/test builds and runs every test once that way (build-asan/).
set(KFLOC_SANITIZE "" CACHE STRING "Sanitizers for every target (-fsanitize=...), empty: none")
# scripts/fuzz: libFuzzer harnesses (clang); every library gets libFuzzer's coverage
# instrumentation, so that the fuzzer sees the code it drives, not only the harness.
option(KFLOC_FUZZ "Build the fuzz harnesses for libFuzzer (clang only)" OFF)
if(KFLOC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link
    -fsanitize-coverage-ignorelist=${PROJECT_SOURCE_DIR}/tests/fuzz/coverage_ignore.txt)
endif()
if(KFLOC_SANITIZE)
  add_compile_options(-fsanitize=${KFLOC_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${KFLOC_SANITIZE})
endif()

include(GNUInstallDirs)
# Installed executables find liblcm (installed beside them from the lcm Python wheel,
# apps/CMakeLists.txt) through $ORIGIN: the install can move to another prefix or machine.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.71 REQUIRED)  # header-only Boost.Math: chi-square quantiles for gating
find_package(Threads REQUIRED)
# LCM 1.5.x from its Python wheel; scripts/test passes lcm_DIR. See README.
find_package(lcm 1.5 REQUIRED)
include(${LCM_USE_FILE})
# A cross build links the target's liblcm (lcm_DIR) but runs lcm-gen on the build machine:
# KFLOC_HOST_LCM_GEN replaces the lcm package's lcm-gen (scripts/cross-build, docs/cross-build.md).
set(KFLOC_HOST_LCM_GEN "" CACHE FILEPATH "lcm-gen to run at build time instead of lcm_DIR's (cross builds)")
if(KFLOC_HOST_LCM_GEN)
  get_target_property(_kfloc_lcm_gen_configs lcm-gen IMPORTED_CONFIGURATIONS)
  foreach(_config IN LISTS _kfloc_lcm_gen_configs)
    set_property(TARGET lcm-gen PROPERTY IMPORTED_LOCATION_${_config} "${KFLOC_HOST_LCM_GEN}")
  endforeach()
  set_property(TARGET lcm-gen PROPERTY IMPORTED_LOCATION "${KFLOC_HOST_LCM_GEN}")
endif()
find_package(Java 11 COMPONENTS Development)

# Warnings on for our own targets only (not for generated or third-party code).
add_library(kfloc_warnings INTERFACE)
target_compile_options(kfloc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  $<$<BOOL:${KFLOC_WERROR}>:-Werror>)

add_subdirectory(lcmtypes)
# Layers from the bottom up (docs/architecture.md); no folder includes from one above it.
add_subdirectory(common)
add_subdirectory(scenario)
add_subdirectory(sensors)
add_subdirectory(estimator)
add_subdirectory(bridges)
add_subdirectory(apps)

if(KFLOC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(KFLOC_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# Exported CMake package: find_package(kfloc [COMPONENTS filter lcmtypes]) gives kfloc::filter
# and kfloc::lcmtypes.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/kflocConfig.cmake.in
  ${PROJECT_BINARY_DIR}/kflocConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kfloc)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/kflocConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
# One export set per component, so that the filter alone needs no LCM.
install(EXPORT kflocFilterTargets NAMESPACE kfloc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kfloc)
install(EXPORT kflocLcmtypesTargets NAMESPACE kfloc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kfloc)
install(FILES ${PROJECT_BINARY_DIR}/kflocConfig.cmake ${PROJECT_BINARY_DIR}/kflocConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kfloc)
