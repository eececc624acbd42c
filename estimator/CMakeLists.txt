# Estimator: the filter core and models (filter/, Eigen only), the fusion engine and
# the estimator process.
add_subdirectory(filter)
