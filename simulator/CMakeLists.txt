# Truth worlds: the underwater vehicle following a mission and the indoor
# differential-drive robot following a route through its floor plan (no LCM in the library), and
# the kfloc-simulator process that publishes it as the clock of the whole system.
add_library(kfloc_truthworld
  src/rotation.cpp
  src/truth_state.cpp
  src/mission.cpp
  src/underwater_vehicle.cpp
  src/geometry2d.cpp
  src/floor_plan.cpp
  src/route.cpp
  src/diff_drive_robot.cpp
  src/yaml_emit.cpp)
add_library(kfloc::truthworld ALIAS kfloc_truthworld)
target_include_directories(kfloc_truthworld PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kfloc_truthworld PUBLIC kfloc_common Eigen3::Eigen yaml-cpp
  PRIVATE kfloc_warnings)

add_executable(kfloc-simulator src/main_simulator.cpp)
target_link_libraries(kfloc-simulator PRIVATE kfloc_simio kfloc_warnings)
