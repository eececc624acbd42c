# Estimator, beside the sensors (it reads only their messages): the filter core and models
# (filter/, Eigen only), the fusion engine (header templates + the model registry) and the
# message node (decoding, counting, publishing, status).
add_subdirectory(filter)

# One file per sensor kind (its row of the table of kinds: decoder, limits, keys); a new
# file in src/kinds/ is built without being listed here.
file(GLOB estimator_kinds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/kinds/*.cpp)
add_library(kfloc_estimator
  src/message_decoder.cpp
  src/input_counters.cpp
  src/input_order.cpp
  src/input_replay.cpp
  src/log_replay.cpp
  src/output_publisher.cpp
  src/status_reporter.cpp
  src/estimator_node.cpp
  src/make_estimator.cpp
  src/section_choice.cpp
  src/underwater_estimator.cpp
  src/indoor_estimator.cpp
  src/sensor_kind.cpp
  ${estimator_kinds})
add_library(kfloc::estimator ALIAS kfloc_estimator)
target_include_directories(kfloc_estimator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kfloc_estimator
  PUBLIC kfloc_filter kfloc_common kfloc_lcmtypes
  PRIVATE kfloc_warnings)
