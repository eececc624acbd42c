# Underwater scenario: read by kfloc-simulator, every kfloc-driver, kfloc-batch-generate
# and the estimator. Every key is described in docs/sensors.md.
scenario:
  name: underwater-survey
  seed: 1
  duration: 600.0          # s (ten minutes)

sound_speed: 1500.0        # m/s, acoustic time of flight of the ranges

# World frame NED: x north, y east, z down (= depth), metres.
mission:
  type: lawnmower          # lawnmower | waypoints
  start: {position: [-10.0, 0.0, 2.0], yaw_deg: 0.0}
  repeat: true             # after the last leg fly back and survey again
  vehicle:
    speed: 1.0             # m/s through the water
    max_turn_rate_deg: 6.0
    max_yaw_accel_deg: 3.0
    max_pitch_deg: 15.0
    max_pitch_rate_deg: 3.0
    current: [0.05, 0.1, 0.0]   # m/s, north/east/down: the vehicle crabs, DVL v != 0
  lawnmower:               # survey of 100 m x 80 m: legs north-south, 20 m apart
    origin: [0.0, 0.0]
    heading_deg: 0.0
    leg_length: 100.0
    leg_spacing: 20.0
    legs: 5
    depths: [5.0, 10.0, 15.0, 10.0]   # per leg: depth changes in the turns

# Four seafloor transponders 25 m outside the corners of the survey area at different
# depths: every point of the area sees them from four quadrants (good horizontal
# geometry) and the depth spread keeps the vertical geometry from being degenerate.
beacons:
  - {id: 1, position: [-25.0, -25.0, 40.0]}
  - {id: 2, position: [125.0, -25.0, 45.0]}
  - {id: 3, position: [125.0, 105.0, 35.0]}
  - {id: 4, position: [-25.0, 105.0, 50.0]}

# A support ship on station 40 m west of the survey area with a USBL transceiver on a pole
# 3 m below the surface: its sensor `usbl` gives position fixes of the vehicle at 40-130 m
# slant range, never from straight above (docs/sensors.md, "USBL").
usbl:
  transceiver: [50.0, -40.0, 3.0]   # NED, m

sensors:
  preset: seed-table-3.6   # or: datasheet (config/presets/<name>.yaml)
  outliers: true           # false: the clean case (every outlier probability 0)
  correlated: true         # false: no correlated (t_gap) noise
  # Per-sensor overrides of the preset, any key of docs/sensors.md, e.g.:
  # range: {outliers: {probability: 0.05}}   # every range
  # range3: {dropout_probability: 0.1}       # one beacon

# The estimator's own section (read by kfloc-estimator and kfloc-replay; the simulation
# ignores it). State [n, e, d, u, v, w]: docs/models.md. How the values were chosen:
# docs/results.md, "Tuning".
estimator:
  model: underwater
  tuned_for: seed-table-3.6  # the sensor preset its noise models match (--section: docs/results.md)
  lag: 0.5                 # s: late measurements inside this horizon are fused in order
                           # (the USBL's fixes arrive 0.28-0.34 s after their instant)
  gate_probability: 0.999  # chi-square gate per update
  max_consecutive_range_rejections: 40   # then the filter re-initialises
  process:
    # sqrt of the body-frame acceleration spectral density, m/s^(3/2) per axis
    # (or a full 3x3 spectral density matrix in m^2/s^3): a floor only. The simulated
    # vehicle's body velocity changes only while it turns (the current seen from a turning
    # body, d(v_b)/dt = -w x R'c), which `turn_noise` k (per body axis) models:
    # Sa + K (|w|^2 I - w w') K, K = diag(k), w the AHRS's body rate low-passed with
    # `turn_rate_smoothing` (s), so that the rate's noise does not count as turning
    # (docs/models.md, "Process model"). All from a sweep on seeds 1..20 (docs/results.md,
    # "The seed-table section retuned"); before: q 0.0002 and k 0.105 on the raw rate, and
    # before that 0.008 white.
    acceleration_noise: [0.0009, 0.0001, 0.00005]
    turn_noise: [0.15, 0.175, 0.14]   # m/s^(1/2)
    turn_rate_smoothing: 0.5          # s
    max_step: 0.05         # s: longer predictions are split
  ukf: {alpha: 0.5, beta: 2.0, kappa: 0.0}
  # EKF covariance correction: joseph (robust under rounding, the default) or standard
  # (cheaper; the same filter to rounding on this model, docs/models.md).
  ekf: {covariance_update: joseph}
  initialisation: {window: 1.0, velocity_sigma: 0.5, position_sigma_floor: 0.2}
  output: {publish_rate: 10.0, publish_after_update: true, status_rate: 2.0}
  # The drivers' correlated (t_gap) errors as Gauss-Markov states (docs/models.md): the
  # 14-state model [n, e, d, u, v, w, dvl_error_u/v/w, depth_error, range_error,
  # roll_error, pitch_error, yaw_error]. sigma is
  # the stationary standard deviation of each error (docs/sensors.md: the preset's
  # `correlated.sigma`); tau its correlation time. A term redrawn every t_gap seconds has
  # the triangular autocorrelation sigma^2 (1 - |s| / t_gap), whose integral a Gauss-Markov
  # process with tau = t_gap / 2 matches. The range error is one state shared by every
  # beacon, as the drivers' term is (`shared: true`). Without this section the filter runs
  # the 6-state model, which treats these errors as white.
  sensor_errors:
    dvl: {sigma: [0.02, 0.02, 0.02], tau: 0.5}   # m/s per body axis
    depth: {sigma: 0.05, tau: 0.5}               # m
    range: {sigma: 0.02, tau: 0.5}               # m, common to every beacon
    # The AHRS's correlated 0.2 degrees (t_gap 2 s) on roll, pitch and yaw: the vehicle
    # moves with its true attitude, so a yaw error is a cross-track drift (0.0035 rad at
    # 1 m/s: 3.5 mm/s); without these states the position was over-confident (n, e, d).
    ahrs: {sigma: [0.0035, 0.0035, 0.0035], tau: 1.0}   # rad
  # Measurement noise: the white part of Table 3.6 (the correlated part is a state above).
  # `period`: the sensor's nominal period; it is reported stale 3 periods + 50 ms after
  # its last message (docs/estimator-inputs.md).
  sensors:                 # names match the drivers' (gating is evaluated per name)
    ahrs: {channel: SENSOR_AHRS, type: attitude, period: 0.01}
    dvl:
      channel: SENSOR_DVL
      type: velocity
      period: 0.2
      noise: {covariance: [0.1, 0.1, 0.1]}         # m/s
    depth:
      channel: SENSOR_DEPTH
      type: depth
      period: 0.02
      noise: {covariance: [0.2]}                   # m
    # Ranges, m: sigma(d) = sigma0 + k d (form linear; slope k = 0 is the fixed case)
    range1: {channel: SENSOR_RANGE1, type: range, beacon: 1, period: 0.1,
             noise: {covariance: [0.1], form: linear, slope: [0.0]}}
    range2: {channel: SENSOR_RANGE2, type: range, beacon: 2, period: 0.1,
             noise: {covariance: [0.1], form: linear, slope: [0.0]}}
    range3: {channel: SENSOR_RANGE3, type: range, beacon: 3, period: 0.1,
             noise: {covariance: [0.1], form: linear, slope: [0.0]}}
    range4: {channel: SENSOR_RANGE4, type: range, beacon: 4, period: 0.1,
             noise: {covariance: [0.1], form: linear, slope: [0.0]}}
    # USBL fix: sigma of (slant range m, azimuth rad, elevation rad), the preset's; R on
    # the position is J diag(sigma^2) J' at the predicted geometry (docs/models.md, "USBL").
    usbl: {channel: SENSOR_USBL, type: usbl, period: 1.0,
           noise: {covariance: [0.1, 0.0087266, 0.0087266]}}

# The estimator matched to the datasheet preset (config/presets/datasheet.yaml): chosen
# instead of `estimator` when sensors.preset is datasheet (`tuned_for`), e.g.
# `scripts/montecarlo config/underwater.yaml --set sensors.preset=datasheet`. What differs
# and why: docs/models.md, "The datasheet preset"; results: docs/results.md.
estimator_datasheet:
  model: underwater
  tuned_for: datasheet
  lag: 0.5
  gate_probability: 0.999
  max_consecutive_range_rejections: 40
  process:
    # Tuned on seeds 1..20 (docs/results.md): heave 0.0015, where 0.005 left w under-confident
    # (per-axis NEES 0.66 on seeds 1..8; the vehicle's vertical velocity barely changes).
    acceleration_noise: [0.005, 0.005, 0.0015]
    max_step: 0.05
  ukf: {alpha: 0.5, beta: 2.0, kappa: 0.0}
  ekf: {covariance_update: joseph}
  initialisation: {window: 1.0, velocity_sigma: 0.5, position_sigma_floor: 0.2}
  output: {publish_rate: 10.0, publish_after_update: true, status_rate: 2.0}
  # The 15-state model: the 14 states of `estimator` (the attitude error with this preset's
  # 1-degree sigma) and the depth sensor's second error.
  sensor_errors:
    # The DVL's constant bias and scale factor, a random constant to the filter (a
    # Gauss-Markov error with a correlation time longer than a run) whose prior is the
    # preset's distribution of units: bias sd 0.002 m/s per axis, scale sd 0.003 of the
    # velocity. Per axis sigma^2 = 0.002^2 + (0.003 V_axis)^2: forward V_u = 1.0 m/s (the
    # vehicle's speed through the water, +-0.05 over ground from the current on the legs):
    # 0.0036; lateral |v| <= 0.1 and heave |w| <= 0.03 m/s: 0.002 (0.00202). The scale part
    # correlates u and v by 0.1 at most, left out.
    dvl: {sigma: [0.0036, 0.002, 0.002], tau: 600.0}
    depth: {sigma: 0.03, tau: 600.0}          # the quartz sensor's slow drift (0.01 % FS)
    # Its 5 mm term redrawn every 5 s (t_gap): 250 samples of one error, which a white R
    # cannot carry (docs/models.md, "The datasheet preset"); tau = t_gap / 2.
    depth_2: {sigma: 0.005, tau: 2.5}
    range: {sigma: 0.01, tau: 1.0}            # the common term: t_gap 2 s -> tau = t_gap / 2
    # The AHRS's 1-degree attitude error (tau 60 s): the vehicle moves with the true
    # attitude, so a heading error of 1 degree is a 1.7 cm/s drift at 1 m/s.
    ahrs: {sigma: [0.0174533, 0.0174533, 0.0174533], tau: 60.0}
  sensors:
    ahrs: {channel: SENSOR_AHRS, type: attitude, period: 0.01}
    dvl:
      channel: SENSOR_DVL
      type: velocity
      period: 0.2
      # sigma(V)^2 = 0.0085^2 + (0.0053 V)^2 per axis, V the speed (m/s)
      noise: {covariance: [0.0085, 0.0085, 0.0085], form: quadratic, slope: [0.0053, 0.0053, 0.0053]}
    depth:
      channel: SENSOR_DEPTH
      type: depth
      period: 0.02
      noise: {covariance: [0.010]}                 # m (the 5 mm t_gap term: depth_2)
    # Ranges: sigma(d)^2 = 0.015^2 + (0.001 d)^2, d the slant range (m)
    range1: {channel: SENSOR_RANGE1, type: range, beacon: 1, period: 0.1,
             noise: {covariance: [0.015], form: quadratic, slope: [0.001]}}
    range2: {channel: SENSOR_RANGE2, type: range, beacon: 2, period: 0.1,
             noise: {covariance: [0.015], form: quadratic, slope: [0.001]}}
    range3: {channel: SENSOR_RANGE3, type: range, beacon: 3, period: 0.1,
             noise: {covariance: [0.015], form: quadratic, slope: [0.001]}}
    range4: {channel: SENSOR_RANGE4, type: range, beacon: 4, period: 0.1,
             noise: {covariance: [0.015], form: quadratic, slope: [0.001]}}
    usbl: {channel: SENSOR_USBL, type: usbl, period: 1.0,
           noise: {covariance: [0.015, 0.001, 0.001]}}
