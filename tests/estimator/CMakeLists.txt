kfloc_add_test(kfloc_estimator_tests
  SOURCES fusion_engine_test.cpp underwater_fuser_test.cpp estimator_node_test.cpp
          estimator_node_faults_test.cpp data_clock_test.cpp
  LIBS kfloc_estimator)
kfloc_add_test(kfloc_estimator_indoor_tests
  SOURCES indoor_fuser_test.cpp
  LIBS kfloc_estimator)
