# The scenario layer: rotations, the underwater vehicle and its mission, the indoor floor plan,
# route and robot, and the scenario file with its presets and errors.
kfloc_add_test(scenario kfloc_scenario_test
  SOURCES truth_world_test.cpp indoor_world_test.cpp scenario_test.cpp
  LIBS kfloc_scenario)
