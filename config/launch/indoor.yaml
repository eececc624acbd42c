# The indoor experiment (issue 6): the simulation (simulator, wheel odometry, LRF) and four
# estimators side by side on the same sensor stream, each configured by its own section
# of config/indoor.yaml:
#   ekf_fixed     EKF, fixed measurement uncertainty          (estimator_ekf_fixed)
#   ekf_adaptive  EKF, distance-adaptive uncertainty          (estimator_ekf_adaptive)
#   ukf_adaptive  UKF, distance-adaptive uncertainty          (estimator_ukf_adaptive)
#   ekf_diag      EKF, adaptive, diagonal-only covariances    (estimator_ekf_adaptive_diagonal)
# The launcher adds the logger.
#   scripts/launch config/launch/indoor.yaml --speed 10 --duration 50
# The kidnapped robot (teleported at t = 100 s, the estimators relocalise):
#   scripts/launch config/launch/indoor.yaml --speed 5 --duration 32 --args "simulator=--kidnap 100"
# host: a multi-host run starts the same file on each machine with --host (docs/launch.md);
# without --host everything runs here.
defaults: {speed: 1.0, duration: 0}
processes:
  - name: ekf_fixed
    host: estimation
    command: [kfloc-estimator, --config, "${config_dir}/indoor.yaml", --filter, ekf,
              --section, estimator_ekf_fixed, --name, ekf_fixed]
    restart: on-failure
    # No status (2 Hz of data time) for 10 wall s: hung, killed, restarted (--speed >= 0.1).
    heartbeat: {channel: STATUS_EKF_FIXED, timeout: 10.0}
  - name: ekf_adaptive
    host: estimation
    command: [kfloc-estimator, --config, "${config_dir}/indoor.yaml", --filter, ekf,
              --section, estimator_ekf_adaptive, --name, ekf_adaptive]
    restart: on-failure
    # No status (2 Hz of data time) for 10 wall s: hung, killed, restarted (--speed >= 0.1).
    heartbeat: {channel: STATUS_EKF_ADAPTIVE, timeout: 10.0}
  - name: ukf_adaptive
    host: estimation
    command: [kfloc-estimator, --config, "${config_dir}/indoor.yaml", --filter, ukf,
              --section, estimator_ukf_adaptive, --name, ukf_adaptive]
    restart: on-failure
    # No status (2 Hz of data time) for 10 wall s: hung, killed, restarted (--speed >= 0.1).
    heartbeat: {channel: STATUS_UKF_ADAPTIVE, timeout: 10.0}
  - name: ekf_diag
    host: estimation
    command: [kfloc-estimator, --config, "${config_dir}/indoor.yaml", --filter, ekf,
              --section, estimator_ekf_adaptive_diagonal, --name, ekf_diag]
    restart: on-failure
    # No status (2 Hz of data time) for 10 wall s: hung, killed, restarted (--speed >= 0.1).
    heartbeat: {channel: STATUS_EKF_DIAG, timeout: 10.0}
  - name: simulator
    host: simulation
    # --start-delay: wall seconds before t = 0, so that drivers and estimators are subscribed.
    command: [kfloc-simulator, --config, "${config_dir}/indoor.yaml", --speed, "${speed}",
              --start-delay, "1.5"]
    required: true
    restart: never
    ends_run: true
  - name: odometry
    host: simulation
    command: [kfloc-driver, --sensor, odometry, --config, "${config_dir}/indoor.yaml"]
    restart: on-failure
  - name: lrf
    host: simulation
    command: [kfloc-driver, --sensor, lrf, --config, "${config_dir}/indoor.yaml"]
    restart: on-failure
