kfloc_add_test(estimator kfloc_estimator_test
  SOURCES fusion_engine_test.cpp underwater_fuser_test.cpp estimator_node_test.cpp
          estimator_node_faults_test.cpp data_clock_test.cpp message_decoder_test.cpp
          input_counters_test.cpp status_reporter_test.cpp output_publisher_test.cpp
          input_replay_test.cpp section_choice_test.cpp
  LIBS kfloc_estimator)
kfloc_add_test(estimator kfloc_estimator_indoor_test
  SOURCES indoor_fuser_test.cpp indoor_relocalisation_test.cpp
  LIBS kfloc_estimator)
# Its own binary: it replaces operator new and malloc to count allocations.
kfloc_add_test(estimator kfloc_estimator_alloc_test
  SOURCES engine_allocation_test.cpp log_replay_allocation_test.cpp relocalisation_allocation_test.cpp
          ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS kfloc_estimator)
target_include_directories(kfloc_estimator_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
