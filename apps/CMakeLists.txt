# Every process: one <name>_main.cpp per executable kfloc-<name>, on top of the layers.
add_executable(kfloc-simulator simulator_main.cpp)
target_link_libraries(kfloc-simulator PRIVATE kfloc_scenario kfloc_warnings)
add_executable(kfloc-driver driver_main.cpp)
target_link_libraries(kfloc-driver PRIVATE kfloc_sensors_lcm kfloc_warnings)
add_executable(kfloc-batch-generate batch_generate_main.cpp)
target_link_libraries(kfloc-batch-generate PRIVATE kfloc_sensors_lcm kfloc_warnings)
add_executable(kfloc-estimator estimator_main.cpp)
target_link_libraries(kfloc-estimator PRIVATE kfloc_estimator kfloc_warnings)
add_executable(kfloc-replay replay_main.cpp)
target_link_libraries(kfloc-replay PRIVATE kfloc_estimator kfloc_warnings)
add_executable(kfloc-bridge bridge_main.cpp)
target_link_libraries(kfloc-bridge PRIVATE kfloc_bridges kfloc_warnings)
add_executable(kfloc-logger logger_main.cpp)
target_link_libraries(kfloc-logger PRIVATE kfloc_common kfloc_warnings)
install(TARGETS kfloc-simulator kfloc-driver kfloc-batch-generate kfloc-estimator kfloc-replay
        kfloc-bridge kfloc-logger RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# LCM comes from its Python wheel (README): its library is installed beside ours, so that the
# installed processes start with nothing else set (their RPATH is $ORIGIN/../lib).
install(IMPORTED_RUNTIME_ARTIFACTS lcm LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# And the wheel's lcm-logger (LCM linked in statically), which records a run on the vehicle
# (scripts/units' logger unit).
find_program(KFLOC_LCM_LOGGER lcm-logger HINTS "${lcm_DIR}/../../../bin" NO_DEFAULT_PATH)
if(KFLOC_LCM_LOGGER)
  install(PROGRAMS ${KFLOC_LCM_LOGGER} DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# The scenarios, presets and launch files: launch files find their scenario beside them
# (${config_dir}) and the processes on PATH.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kfloc/config)
