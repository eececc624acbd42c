"""Python tools of kfloc: launch, log evaluation, sensor verification, Monte Carlo."""
