"""lcm-logs: reading one into decoded channels, its ground truth (SIM_TRUTH) as arrays, and
synthetic logs with known parameters for the tests."""
