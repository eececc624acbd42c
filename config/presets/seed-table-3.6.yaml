# Sensor preset: the thesis' simulated sensors.
#   Gaussian noise: Table 3.6 (velocity u, v, w 0.1 m/s each, zero cross terms;
#   ranges 0.1 m each; depth 0.2 m). Periods: Table 2.4 (DVL 0.2 s, AHRS 0.01 s,
#   ranges 0.1 s, depth 0.02 s). Jitter, AHRS noise, correlated noise and outliers are
#   not legible in the thesis: the values below are our choice (docs/sensors.md says why).
# Units: SI, angles in rad. `sigma: x` (or a list) is a diagonal covariance; see
# docs/sensors.md for every key. A scenario overrides any key per sensor.
name: seed-table-3.6
description: thesis Table 3.6 Gaussian noise, Table 2.4 periods, small outliers and correlated noise
sensors:
  dvl:
    period: 0.2
    jitter_sigma: 0.004          # 2 % of the period
    latency: 0.0
    noise:
      covariance: [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]
    correlated: {sigma: 0.02, t_gap: 1.0, shared: false}
    outliers: {probability: 0.01, distribution: gaussian, scale: 0.5}
  ahrs:
    period: 0.01
    jitter_sigma: 0.0002
    latency: 0.0
    noise:
      # roll, pitch 0.5 deg; yaw 1.0 deg; body rates 0.005 rad/s (0.29 deg/s)
      sigma: [0.0087266, 0.0087266, 0.0174533, 0.005, 0.005, 0.005]
    correlated: {sigma: [0.0034907, 0.0034907, 0.0034907, 0.0, 0.0, 0.0], t_gap: 2.0, shared: false}
    outliers: {probability: 0.005, distribution: laplace, scale: 0.05}
  depth:
    period: 0.02
    jitter_sigma: 0.0004
    latency: 0.0
    noise: {sigma: 0.2}
    correlated: {sigma: 0.05, t_gap: 1.0, shared: false}
    outliers: {probability: 0.01, distribution: gaussian, scale: 1.0}
  range:                         # every beacon range1..rangeN
    period: 0.1
    jitter_sigma: 0.002
    latency: 0.0
    time_of_flight: true         # + slant range / sound_speed
    noise: {sigma: 0.1}
    # One term shared by all ranges (sound-speed error, common clock): cross-covariance
    # 0.0004 m^2, the size of the off-diagonal terms of the thesis' equation (22).
    correlated: {sigma: 0.02, t_gap: 1.0, shared: true, group: range}
    outliers: {probability: 0.02, distribution: multipath, low: 0.5, scale: 2.0}
  usbl:                          # only in a scenario with a `usbl:` transceiver
    # Not in Table 3.6: a USBL of the same class as its ranges (0.1 m) with 0.5 deg angles,
    # white, as the thesis' other sensors. Channels: slant range (m), azimuth, elevation (rad).
    period: 1.0
    jitter_sigma: 0.01
    latency: 0.25                # the ship's processing and the telemetry link
    time_of_flight: true         # + slant range / sound_speed
    noise: {sigma: [0.1, 0.0087266, 0.0087266]}
    # A wrong detection: 5.7 deg (6 m at 60 m) across the line of sight, 0.1 m along it
    outliers: {probability: 0.02, distribution: gaussian, scale: 0.1}
