# The indoor simulation as separate processes: the truth simulator (the clock of the
# system, paced by ${speed}), the wheel odometry and the laser range finder. The launcher
# adds the logger.
#   scripts/launch config/launch/indoor-sensors.yaml --speed 10 --duration 45
# runs the whole route (scenario.duration, 420 simulated s) in about 42 wall seconds.
# --duration is wall time; the simulator ends the run when the scenario is done.
defaults: {speed: 1.0, duration: 0}
processes:
  - name: simulator
    # --start-delay: wall seconds before t = 0, so that the drivers are subscribed.
    command: [kfloc-simulator, --config, "${config_dir}/indoor.yaml", --speed, "${speed}",
              --start-delay, "1.0"]
    required: true
    restart: never
    ends_run: true
  - name: odometry
    command: [kfloc-driver, --sensor, odometry, --config, "${config_dir}/indoor.yaml"]
    restart: on-failure
  - name: lrf
    command: [kfloc-driver, --sensor, lrf, --config, "${config_dir}/indoor.yaml"]
    restart: on-failure
