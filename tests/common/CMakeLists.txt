kfloc_add_test(common kfloc_common_test
  SOURCES config_test.cpp clock_test.cpp lcm_decode_test.cpp log_io_test.cpp
          lcm_recorder_test.cpp
  LIBS kfloc_common kfloc_lcmtypes)
# See sensors/CMakeLists.txt: LCM's subscription callbacks are built without UBSan.
if(KFLOC_SANITIZE MATCHES "undefined")
  set_source_files_properties(lcm_recorder_test.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=undefined)
endif()

# Encodes one message of every kind in C++ for the cross-language round-trip test.
add_executable(kfloc_encode_samples encode_samples.cpp)
target_link_libraries(kfloc_encode_samples PRIVATE kfloc_lcmtypes kfloc_warnings)
set_target_properties(kfloc_encode_samples PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
