# estimator
