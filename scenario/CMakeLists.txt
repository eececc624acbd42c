# The bottom layer: what the simulator, the drivers and the evaluation read. The scenario
# description (scenario file, sensor descriptions and presets), the truth worlds (the
# underwater vehicle following a mission, the indoor differential-drive robot following a
# route through its floor plan) and the SIM_TRUTH / SIM_SCENARIO messages.
add_library(kfloc_scenario
  src/rotation.cpp
  src/truth_state.cpp
  src/mission.cpp
  src/underwater_vehicle.cpp
  src/geometry2d.cpp
  src/floor_plan.cpp
  src/route.cpp
  src/kidnap.cpp
  src/diff_drive_robot.cpp
  src/sensor_params.cpp
  src/indoor_sensor_params.cpp
  src/scenario.cpp
  src/scenario_options.cpp
  src/make_truth_world.cpp
  src/truth_messages.cpp)
add_library(kfloc::scenario ALIAS kfloc_scenario)
target_include_directories(kfloc_scenario PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kfloc_scenario PUBLIC kfloc_common kfloc_lcmtypes Eigen3::Eigen yaml-cpp
  PRIVATE kfloc_warnings)
