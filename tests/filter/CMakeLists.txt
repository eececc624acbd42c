# Filter core and models: exactness against the linear KF, unscented weights, gating, guards,
# Jacobians, trilateration, consistency (NEES), and a separate binary that counts heap
# allocations per step (it replaces the global operator new, so it must stay on its own).
kfloc_add_test(kfloc_filter_test
  SOURCES test_unscented.cpp test_filters.cpp test_models.cpp test_consistency.cpp
  LIBS kfloc_filter)
kfloc_add_test(kfloc_filter_alloc_test
  SOURCES test_no_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS kfloc_filter)
target_include_directories(kfloc_filter_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# Indoor models: motion and LRF Jacobians, motion covariance, association.
kfloc_add_test(kfloc_filter_indoor_test
  SOURCES test_indoor_models.cpp
  LIBS kfloc_filter)
