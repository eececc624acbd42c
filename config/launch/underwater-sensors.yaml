# The underwater simulation as separate processes: the truth simulator (the clock of the
# system, paced by ${speed}) and one process per sensor. The launcher adds the logger.
processes:
  - name: simulator
    command: [kfloc-simulator, --config, "${config_dir}/underwater.yaml", --speed, "${speed}",
              --duration, "${duration}"]
    required: true
    restart: never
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
