kfloc_add_test(sensorsim_noise_test SOURCES test_noise_elements.cpp LIBS kfloc_sensorsim)
kfloc_add_test(sensorsim_timing_test SOURCES test_timing.cpp LIBS kfloc_sensorsim)
kfloc_add_test(sensorsim_truth_test SOURCES test_truth.cpp test_truth_time_guard.cpp
  LIBS kfloc_sensorsim)
kfloc_add_test(sensorsim_scenario_test SOURCES test_scenario.cpp LIBS kfloc_sensorsim)
target_compile_definitions(sensorsim_scenario_test PRIVATE
  KFLOC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
kfloc_add_test(sensorsim_sampler_test SOURCES test_sampler.cpp LIBS kfloc_simio)
target_compile_definitions(sensorsim_sampler_test PRIVATE
  KFLOC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
kfloc_add_test(sensorsim_indoor_world_test SOURCES test_indoor_world.cpp LIBS kfloc_sensorsim)
target_compile_definitions(sensorsim_indoor_world_test PRIVATE
  KFLOC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
kfloc_add_test(sensorsim_indoor_sensors_test SOURCES test_indoor_sensors.cpp LIBS kfloc_simio)
target_compile_definitions(sensorsim_indoor_sensors_test PRIVATE
  KFLOC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# See drivers/CMakeLists.txt: LCM's subscription callbacks are built without UBSan.
if(KFLOC_SANITIZE MATCHES "undefined")
  set_source_files_properties(test_sampler.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=undefined)
endif()
