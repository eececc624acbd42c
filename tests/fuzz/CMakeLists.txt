# Fuzz harnesses (LLVMFuzzerTestOneInput). Here each is built with a small main that runs
# it over the committed corpus and the inputs that once crashed: a regression test in every
# build. scripts/fuzz builds them with clang and -fsanitize=fuzzer and fuzzes (KFLOC_FUZZ).

function(kfloc_add_fuzz name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(KFLOC_FUZZ)
    add_executable(fuzz_${name} ${ARG_SOURCES})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
    target_compile_definitions(fuzz_${name} PRIVATE KFLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  else()
    add_executable(fuzz_${name}_corpus ${ARG_SOURCES} corpus_main.cpp)
    target_link_libraries(fuzz_${name}_corpus PRIVATE ${ARG_LIBS} kfloc_warnings)
    target_include_directories(fuzz_${name}_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
    target_compile_definitions(fuzz_${name}_corpus PRIVATE KFLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_target_properties(fuzz_${name}_corpus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
    add_test(NAME fuzz.${name}.corpus
             COMMAND fuzz_${name}_corpus ${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${name})
    # A corpus that ran nothing would pass silently.
    set_tests_properties(fuzz.${name}.corpus PROPERTIES
                         FAIL_REGULAR_EXPRESSION "^0 inputs")
  endif()
endfunction()

kfloc_add_fuzz(estimator_node SOURCES estimator_node_fuzz.cpp LIBS kfloc_estimator)
kfloc_add_fuzz(config SOURCES config_fuzz.cpp LIBS kfloc_estimator)
kfloc_add_fuzz(log_reader SOURCES log_reader_fuzz.cpp LIBS kfloc_common)
