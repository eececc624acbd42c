# Sensor preset: the data sheets the thesis models (Table 3.7 and its sensor figure).
# Periods stay those of Table 2.4 so that results compare with seed-table-3.6.
# Units: SI, angles in rad. docs/sensors.md derives every number below.
name: datasheet
description: thesis Table 3.7 data-sheet values (MicroStrain 3DM-GX3-25 AHRS, phased-array DVL, MF USBL, quartz depth)
sensors:
  dvl:
    period: 0.2
    jitter_sigma: 0.002
    latency: 0.02
    # +-1.0 cm/s at 1 m/s, +-1.8 at 3 m/s, +-2.6 at 5 m/s:
    # sigma(V)^2 = 0.0085^2 + (0.0053 V)^2 fits all three within 0.2 cm/s.
    noise: {sigma: 0.0085, relative_sigma: 0.0053}
    # Long-term accuracy +-0.3 % +-0.2 cm/s: the spread over a fleet of units, not one unit's
    # error. Read as one standard deviation (as the estimator's prior reads it,
    # config/underwater.yaml estimator_datasheet.sensor_errors.dvl), so every run draws its
    # own unit, once: scale factor ~ N(0, 0.003^2), constant bias ~ N(0, 0.002^2) per axis
    # (docs/sensors.md, "Unit draws").
    scale_factor: 0.0
    scale_factor_sigma: 0.003    # +-0.3 %
    bias:
      constant: [0.0, 0.0, 0.0]
      constant_sigma: [0.002, 0.002, 0.002]   # +-0.2 cm/s on each axis
    resolution: 0.001
    correlated: {sigma: 0.0, t_gap: 1.0}
    outliers: {probability: 0.005, distribution: uniform, low: -0.5, high: 0.5}
    dropout_probability: 0.01    # lost bottom lock
  ahrs:
    period: 0.01
    jitter_sigma: 0.0001
    latency: 0.005
    noise:
      # attitude +-0.5 deg static (roll, pitch), 1 deg heading; gyro 0.03 deg/s/sqrt(Hz)
      # over 50 Hz bandwidth = 0.21 deg/s
      sigma: [0.0087266, 0.0087266, 0.0174533, 0.0037, 0.0037, 0.0037]
    bias:
      # +-2 deg dynamic accuracy as a slowly varying attitude error (1 sigma 1 deg);
      # gyro in-run bias stability 18 deg/h
      gauss_markov_sigma: [0.0174533, 0.0174533, 0.0174533, 8.7e-05, 8.7e-05, 8.7e-05]
      gauss_markov_tau: 60.0
    resolution: [0.0017453, 0.0017453, 0.0017453, 0.0, 0.0, 0.0]   # 0.1 deg
    correlated: {sigma: 0.0, t_gap: 1.0}
    outliers: {probability: 0.001, distribution: laplace, scale: 0.02}
  depth:
    period: 0.02
    jitter_sigma: 0.0002
    latency: 0.0
    # quartz sensor, 300 m full scale: accuracy 0.01 % FS = 0.03 m (slow drift),
    # resolution 1e-6 FS = 0.3 mm
    noise: {sigma: 0.01}
    bias: {gauss_markov_sigma: 0.03, gauss_markov_tau: 600.0}
    resolution: 0.0003
    correlated: {sigma: 0.005, t_gap: 5.0, shared: false}
    outliers: {probability: 0.001, distribution: gaussian, scale: 0.5}
  range:
    period: 0.1
    jitter_sigma: 0.001
    latency: 0.0
    time_of_flight: true
    # precision better than 15 mm, plus 0.1 % of the slant range
    noise: {sigma: 0.015, relative_sigma: 0.001}
    resolution: 0.001
    correlated: {sigma: 0.01, t_gap: 2.0, shared: true, group: range}
    outliers: {probability: 0.01, distribution: multipath, low: 0.2, scale: 1.0}
    dropout_probability: 0.02
  usbl:                          # only in a scenario with a `usbl:` transceiver
    # MF USBL: range precision better than 15 mm, positioning about 0.1 % of slant range,
    # i.e. 1 mrad (0.057 deg) across the line of sight in azimuth and elevation.
    # Channels: slant range (m), azimuth, elevation (rad).
    period: 1.0
    jitter_sigma: 0.01
    latency: 0.25                # the ship's processing and the telemetry link
    time_of_flight: true
    noise: {sigma: [0.015, 0.001, 0.001]}
    resolution: [0.001, 0.0, 0.0]
    # A wrong detection: 1.1 deg (1.2 m at 60 m) across the line of sight
    outliers: {probability: 0.01, distribution: gaussian, scale: 0.02}
    dropout_probability: 0.05    # fixes lost to the telemetry link
