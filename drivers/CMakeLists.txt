# Sensor simulation library and one process per simulated sensor.
