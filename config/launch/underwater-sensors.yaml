# The underwater simulation as separate processes: the truth simulator (the clock of the
# system, paced by ${speed}) and one process per sensor. The launcher adds the logger.
#   scripts/launch config/launch/underwater-sensors.yaml --speed 10 --duration 60
# runs ten simulated minutes in one wall minute. --duration is wall time; the simulator
# runs the scenario's own duration (scenario.duration) and ends the run when it is done.
defaults: {speed: 1.0, duration: 0}
processes:
  - name: simulator
    # --start-delay: wall seconds before t = 0, so that the drivers are subscribed.
    command: [kfloc-simulator, --config, "${config_dir}/underwater.yaml", --speed, "${speed}",
              --start-delay, "1.0"]
    required: true
    restart: never
    ends_run: true
  - name: dvl
    command: [kfloc-driver, --sensor, dvl, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: ahrs
    command: [kfloc-driver, --sensor, ahrs, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: depth
    command: [kfloc-driver, --sensor, depth, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: range1
    command: [kfloc-driver, --sensor, range1, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: range2
    command: [kfloc-driver, --sensor, range2, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: range3
    command: [kfloc-driver, --sensor, range3, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: range4
    command: [kfloc-driver, --sensor, range4, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: usbl
    command: [kfloc-driver, --sensor, usbl, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
