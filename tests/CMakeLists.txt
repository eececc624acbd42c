# GoogleTest suites, one folder per layer (common, scenario, sensors, filter, estimator); each
# folder owns its CMakeLists.txt. Files are <unit>_test.cpp, binaries kfloc_<area>[_<part>]_test,
# and every ctest name starts with its area ("sensors.Outliers.RateMatchesTheProbability").
include(GoogleTest)

# kfloc_add_test(AREA NAME SOURCES... LIBS ...): one gtest executable registered with ctest.
function(kfloc_add_test area name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main kfloc_warnings)
  target_compile_definitions(${name} PRIVATE KFLOC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  # The label is the binary's name: `ctest -L kfloc_filter_test` runs one binary's tests
  # (scripts/mutate runs only the binaries it rebuilt).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${area}."
    PROPERTIES ENVIRONMENT "KFLOC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS ${name})
endfunction()

file(GLOB KFLOC_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${KFLOC_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
