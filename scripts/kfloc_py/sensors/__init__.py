"""Sensors in a log: the table of sensor kinds, the designed parameters (SIM_SCENARIO), the
published samples joined with what the drivers injected, and the generator verification
(scripts/verify-sensors) built on them."""
