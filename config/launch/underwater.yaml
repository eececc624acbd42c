# The main job: the underwater simulation (simulator + one process per sensor) and an EKF
# and a UKF estimator side by side on the same sensor stream. The launcher adds the logger.
#   scripts/launch config/launch/underwater.yaml --speed 10 --duration 20
# The simulator runs scenario.duration simulated seconds (or what `--args simulator="--duration S"`
# says) and then ends the run.
# host: a multi-host run starts the same file on each machine with --host (docs/launch.md);
# without --host everything runs here.
defaults: {speed: 1.0, duration: 0}
processes:
  - name: ekf
    host: estimation
    command: [kfloc-estimator, --config, "${config_dir}/underwater.yaml", --filter, ekf, --name, ekf]
    restart: on-failure
    # No status (2 Hz of data time) for 10 wall s: hung, killed, restarted (--speed >= 0.1).
    heartbeat: {channel: STATUS_EKF, timeout: 10.0}
  - name: ukf
    host: estimation
    command: [kfloc-estimator, --config, "${config_dir}/underwater.yaml", --filter, ukf, --name, ukf]
    restart: on-failure
    # No status (2 Hz of data time) for 10 wall s: hung, killed, restarted (--speed >= 0.1).
    heartbeat: {channel: STATUS_UKF, timeout: 10.0}
  - name: simulator
    host: simulation
    # --start-delay: wall seconds before t = 0, so that drivers and estimators are subscribed.
    command: [kfloc-simulator, --config, "${config_dir}/underwater.yaml", --speed, "${speed}",
              --start-delay, "1.5"]
    required: true
    restart: never
    ends_run: true
  - name: dvl
    host: simulation
    command: [kfloc-driver, --sensor, dvl, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: ahrs
    host: simulation
    command: [kfloc-driver, --sensor, ahrs, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: depth
    host: simulation
    command: [kfloc-driver, --sensor, depth, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: range1
    host: simulation
    command: [kfloc-driver, --sensor, range1, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: range2
    host: simulation
    command: [kfloc-driver, --sensor, range2, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: range3
    host: simulation
    command: [kfloc-driver, --sensor, range3, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: range4
    host: simulation
    command: [kfloc-driver, --sensor, range4, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
  - name: usbl
    host: simulation
    command: [kfloc-driver, --sensor, usbl, --config, "${config_dir}/underwater.yaml"]
    restart: on-failure
