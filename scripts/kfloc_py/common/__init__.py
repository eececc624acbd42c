"""Helpers every other subpackage may use: statistics (intervals, effective sample size,
acceptance intervals), table and number formatting, JSON writing. Imports nothing else of
kfloc_py."""
