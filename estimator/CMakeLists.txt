# Estimator: the filter core and models (filter/, Eigen only), the fusion engine (header
# templates + the model registry), the message node and the processes.
add_subdirectory(filter)

add_library(kfloc_estimator
  src/estimator_node.cpp
  src/make_estimator.cpp
  src/underwater_estimator.cpp
  src/indoor_estimator.cpp
  src/realtime.cpp
  src/sensor_kind.cpp)
add_library(kfloc::estimator ALIAS kfloc_estimator)
target_include_directories(kfloc_estimator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kfloc_estimator
  PUBLIC kfloc_filter kfloc_common kfloc_lcmtypes
  PRIVATE kfloc_warnings)

add_executable(kfloc-estimator src/estimator_main.cpp)
target_link_libraries(kfloc-estimator PRIVATE kfloc_estimator kfloc_warnings)
add_executable(kfloc-replay src/replay_main.cpp)
target_link_libraries(kfloc-replay PRIVATE kfloc_estimator kfloc_warnings)
install(TARGETS kfloc-estimator kfloc-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
