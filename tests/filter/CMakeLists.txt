# Filter core and models: exactness against the linear KF, unscented weights, gating, guards,
# Jacobians, trilateration, consistency (NEES), and a separate binary that counts heap
# allocations per step (it replaces the global operator new, so it must stay on its own).
kfloc_add_test(filter kfloc_filter_test
  SOURCES unscented_test.cpp filters_test.cpp models_test.cpp consistency_test.cpp
  LIBS kfloc_filter)
kfloc_add_test(filter kfloc_filter_alloc_test
  SOURCES no_allocation_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS kfloc_filter)
target_include_directories(kfloc_filter_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# Indoor models: motion and LRF Jacobians, motion covariance, association, loss detection
# and relocalisation.
# The caches of a rewind's second pass (rotation, exp(-dt/tau), the saved belief): bit for bit.
kfloc_add_test(filter kfloc_filter_step_caches_test
  SOURCES step_caches_test.cpp
  LIBS kfloc_filter)
kfloc_add_test(filter kfloc_filter_indoor_test
  SOURCES indoor_models_test.cpp relocalisation_test.cpp
  LIBS kfloc_filter)
