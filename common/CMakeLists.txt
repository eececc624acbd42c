# Runtime code shared by every process and layer: config loading with validation, logging,
# clocks, signals, process options, LCM helpers, lcm-log reading and writing, real-time
# settings, YAML emitting, angles.
add_library(kfloc_common
  src/config.cpp
  src/logging.cpp
  src/shutdown.cpp
  src/clock.cpp
  src/process.cpp
  src/lcm_io.cpp
  src/log_reader.cpp
  src/log_writer.cpp
  src/lcm_recorder.cpp
  src/realtime.cpp
  src/yaml_emit.cpp
  src/angles.cpp)
add_library(kfloc::common ALIAS kfloc_common)
target_include_directories(kfloc_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kfloc_common
  PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog CLI11::CLI11 lcm kfloc_lcmtypes
  PRIVATE kfloc_warnings)
# The recorder subscribes with LCM's C++ callbacks, which UBSan rejects (the open finding in
# sensors/CMakeLists.txt): built without UBSan, ASan still covers it.
if(KFLOC_SANITIZE MATCHES "undefined")
  set_source_files_properties(src/lcm_recorder.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=undefined)
endif()
# Every process answers --version with the project's version.
set_source_files_properties(src/process.cpp PROPERTIES
  COMPILE_DEFINITIONS "KFLOC_VERSION=\"${PROJECT_VERSION}\"")
