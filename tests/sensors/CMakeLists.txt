# Sensor simulation: noise elements, sample clock, truth buffer and guard, the indoor sensors,
# the sampler, the driver node and the batch generator. Tolerances: stats.hpp.
kfloc_add_test(sensors kfloc_sensors_test
  SOURCES noise_elements_test.cpp sample_clock_test.cpp truth_buffer_test.cpp
          truth_time_guard_test.cpp indoor_sensors_test.cpp sampler_test.cpp
  LIBS kfloc_sensors_lcm)
# See sensors/CMakeLists.txt: LCM's subscription callbacks are built without UBSan.
if(KFLOC_SANITIZE MATCHES "undefined")
  set_source_files_properties(sampler_test.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=undefined)
endif()
