# Indoor scenario (thesis Part A): a differential-drive robot with wheel odometry and a
# laser range finder (LRF) that sees reflectors, in a 100 m x 40 m floor. Read by
# kfloc-simulator, kfloc-driver (--sensor odometry | lrf), kfloc-batch-generate and the
# estimator. Every key is described in docs/sensors.md ("Indoor scenario").
#
# Frame: planar world x in [0, 100], y in [0, 40] (m), z up; heading theta counter-
# clockwise from +x, in (-pi, pi]. Bearings: counter-clockwise from the robot's forward axis.
scenario:
  name: indoor-floor
  seed: 1
  duration: 420.0          # s: one pass of the route (back at the start after 413 s)

# Floor plan: the outer walls, an east-west corridor (y 18..22) along the whole floor,
# rooms south and north of it with 2 m doorways, and a hall (x 60..100, y 22..40) with
# two doors and three free-standing pillars.
world:
  size: [100.0, 40.0]
  walls:                   # segments [[x1, y1], [x2, y2]], m
    # outer walls
    - [[0.0, 0.0], [100.0, 0.0]]
    - [[100.0, 0.0], [100.0, 40.0]]
    - [[100.0, 40.0], [0.0, 40.0]]
    - [[0.0, 40.0], [0.0, 0.0]]
    # corridor, south side (y = 18): doorways x 11-13, 36-38, 61-63, 86-88
    - [[0.0, 18.0], [11.0, 18.0]]
    - [[13.0, 18.0], [36.0, 18.0]]
    - [[38.0, 18.0], [61.0, 18.0]]
    - [[63.0, 18.0], [86.0, 18.0]]
    - [[88.0, 18.0], [100.0, 18.0]]
    # corridor, north side (y = 22): doorways x 14-16, 44-46, 70-72 and 92-94 (hall)
    - [[0.0, 22.0], [14.0, 22.0]]
    - [[16.0, 22.0], [44.0, 22.0]]
    - [[46.0, 22.0], [70.0, 22.0]]
    - [[72.0, 22.0], [92.0, 22.0]]
    - [[94.0, 22.0], [100.0, 22.0]]
    # south rooms S1..S4 (x 0-25, 25-50, 50-75, 75-100)
    - [[25.0, 0.0], [25.0, 18.0]]
    - [[50.0, 0.0], [50.0, 18.0]]
    - [[75.0, 0.0], [75.0, 18.0]]
    # north rooms N1 (x 0-30), N2 (x 30-60) and the hall (x 60-100)
    - [[30.0, 22.0], [30.0, 40.0]]
    - [[60.0, 22.0], [60.0, 40.0]]
  # Reflector positions are the reflectors' centres. Wall reflectors sit 5 cm in front of
  # the wall face they are mounted on (so a wall hides them from its other side), corner
  # reflectors 10 cm into the room on the corner's diagonal; pillars stand free.
  landmarks:
    # corridor, south face (y = 18.05)
    - {id: 1, position: [5.0, 18.05], kind: reflector}
    - {id: 2, position: [20.0, 18.05], kind: reflector}
    - {id: 3, position: [30.0, 18.05], kind: reflector}
    - {id: 4, position: [45.0, 18.05], kind: reflector}
    - {id: 5, position: [55.0, 18.05], kind: reflector}
    - {id: 6, position: [68.0, 18.05], kind: reflector}
    - {id: 7, position: [80.0, 18.05], kind: reflector}
    - {id: 8, position: [97.0, 18.05], kind: reflector}
    # corridor, north face (y = 21.95)
    - {id: 9, position: [10.0, 21.95], kind: reflector}
    - {id: 10, position: [25.0, 21.95], kind: reflector}
    - {id: 11, position: [40.0, 21.95], kind: reflector}
    - {id: 12, position: [52.0, 21.95], kind: reflector}
    - {id: 13, position: [65.0, 21.95], kind: reflector}
    - {id: 14, position: [78.0, 21.95], kind: reflector}
    - {id: 15, position: [88.0, 21.95], kind: reflector}
    # corridor ends
    - {id: 16, position: [0.05, 20.0], kind: reflector}
    - {id: 17, position: [99.95, 20.0], kind: reflector}
    # room S2 (x 25-50, y 0-18): corners and walls
    - {id: 18, position: [25.1, 0.1], kind: corner}
    - {id: 19, position: [49.9, 0.1], kind: corner}
    - {id: 20, position: [49.9, 17.9], kind: corner}
    - {id: 21, position: [25.1, 17.9], kind: corner}
    - {id: 22, position: [37.5, 0.05], kind: reflector}
    - {id: 23, position: [25.05, 9.0], kind: reflector}
    - {id: 24, position: [49.95, 9.0], kind: reflector}
    # hall (x 60-100, y 22-40): pillars, corners and walls
    - {id: 25, position: [70.0, 31.0], kind: pillar}
    - {id: 26, position: [80.0, 31.0], kind: pillar}
    - {id: 27, position: [90.0, 31.0], kind: pillar}
    - {id: 28, position: [60.1, 39.9], kind: corner}
    - {id: 29, position: [99.9, 39.9], kind: corner}
    - {id: 30, position: [99.9, 22.1], kind: corner}
    - {id: 31, position: [60.1, 22.1], kind: corner}
    - {id: 32, position: [80.0, 39.95], kind: reflector}
    - {id: 33, position: [99.95, 31.0], kind: reflector}
    - {id: 34, position: [60.05, 31.0], kind: reflector}
    - {id: 35, position: [82.0, 22.05], kind: reflector}

# The robot's route: east along the corridor, through room S2 (a stop in it), on to the
# hall, twice round the pillars (the loop), out of the hall's second door and back west
# along the corridor to a stop at the start.
route:
  start: {position: [8.0, 20.0], heading_deg: 0.0}
  repeat: true             # after the last waypoint start over at the first
  waypoints:               # [x, y] or {at: [x, y], stop: seconds}
    - [37.0, 20.0]         # 0  corridor, at door S2
    - [37.0, 15.0]         # 1  through the door
    - [44.0, 9.0]          # 2
    - {at: [31.0, 5.0], stop: 5.0}   # 3  stop in room S2
    - [31.0, 13.0]         # 4
    - [37.0, 15.5]         # 5
    - [37.0, 20.0]         # 6  back in the corridor
    - [71.0, 20.0]         # 7  at hall door 1
    - [71.0, 25.0]         # 8  in the hall
    - [75.0, 26.0]         # 9  loop round the pillars (9..12, twice)
    - [75.0, 36.0]         # 10
    - [95.0, 36.0]         # 11
    - [95.0, 26.0]         # 12
    - [93.0, 24.5]         # 13 hall door 2
    - [93.0, 20.0]         # 14 corridor
    - {at: [8.0, 20.0], stop: 5.0}   # 15 back at the start
  loops:
    - {from: 9, to: 12, times: 2}

# Differential drive: nominal geometry (what the odometry assumes) and the kinematic
# limits of the truth simulation (a unicycle following the route).
robot:
  wheel_radius: 0.10       # m, nominal
  track: 0.50              # m, nominal distance between the wheels
  speed: 0.8               # m/s cruise
  max_accel: 0.5           # m/s^2, |dv/dt|
  max_turn_rate_deg: 45.0  # |omega|
  max_turn_accel_deg: 90.0 # |d omega / dt|, deg/s^2
  heading_gain: 1.5        # omega command per rad of heading error, 1/s
  acceptance_radius: 0.4   # m: a waypoint counts as reached inside this distance

# The kidnapped robot (docs/sensors.md): at `time` (simulated s) the robot is picked
# up and put down `offset` metres (world frame) away, turned by `rotation_deg`; the wheels do
# not notice. scripts/indoor-experiments --kidnap T switches it on at T.
kidnap:
  enabled: false
  time: 100.0
  offset: [10.0, 0.0]
  rotation_deg: 90.0

sensors:
  preset: none             # the indoor sensors are configured here in full
  outliers: true           # false: no slip events, no false detections
  odometry:
    period: 0.02           # s (50 Hz)
    jitter_sigma: 0.0005   # s
    latency: 0.002         # s
    ticks_per_revolution: 4096
    wheel_radius_error: [0.004, -0.003]   # true radius = nominal * (1 + e), left, right
    track_error: 0.01      # true track = nominal * (1 + e)
    # Wheel-travel noise per interval: Var n_w = k_w^2 |d_w|, corr(n_l, n_r) = correlation
    noise: {k: [0.01, 0.01], correlation: 0.3}
    # Slip events: probability per interval p = probability + turn_probability * |omega|
    # (omega in rad/s); a slipping wheel rolls (1 + f) times its ground travel, f ~ Exp(mean)
    slip: {probability: 0.002, turn_probability: 0.02, mean_fraction: 0.05}
  lrf:
    period: 0.2            # s (5 Hz)
    jitter_sigma: 0.002    # s
    latency: 0.02          # s
    fov_deg: 270.0
    min_range: 0.2         # m
    max_range: 30.0        # m
    known_ids: true        # false: every observation has landmark_id -1 (associate!)
    # sigma_r = range_sigma + range_slope * d; full 2x2 covariance with `correlation`
    noise: {range_sigma: 0.02, range_slope: 0.01, bearing_sigma_deg: 0.5, correlation: 0.3}
    miss_probability: 0.05           # per visible landmark and scan
    false_detections: {rate: 0.3}    # Poisson mean per scan; uniform in the field of view
    range_resolution: 0.001          # m
    bearing_resolution_deg: 0.0

# ---- estimator sections (owned by the estimator) ----
# The indoor model (docs/models.md, "Indoor robot"): state [x, y, theta]; wheel odometry is
# the motion input with a full motion covariance; LRF range and bearing to world.landmarks.
# The noise values are the drivers' designed parameters above. The odometry's systematic
# errors (wheel radii, track) and slip are not modelled; per_metre could stand in for them,
# and with the published estimate following the queued odometry none is needed (docs/models.md,
# "Choosing A"). `estimator` is the recommended configuration (UKF or
# EKF with adaptive R and full covariances); the other sections are the experiments of
# config/launch/indoor.yaml and scripts/indoor-experiments, each one change away from it.
estimator:
  # recommended: distance-adaptive R, full motion and measurement covariances
  model: indoor
  lag: 0.1                 # s: odometry 50 Hz, LRF 5 Hz, latencies 2 and 20 ms
  gate_probability: 0.999  # chi-square gate (2 dof) of association and update
  association: nearest     # by id where the LRF gives one, nearest neighbour for id -1
  process:
    track: 0.50            # m, nominal (robot.track)
    wheel_sigma: 0.01      # m/sqrt(m): Var = k^2 |d| per wheel (sensors.odometry.noise.k)
    wheel_correlation: 0.3  # (sensors.odometry.noise.correlation)
    per_metre: [0.0, 0.0]    # sd of (ds [m], dth [rad]) per sqrt(m) beyond the wheel model: none needed
    # While no odometry covers the motion (a stalled or late driver; docs/models.md) the
    # robot is taken to keep its last speed and turn rate for odometry_timeout s, then to
    # stop; sd of the accelerations meanwhile, m/s^2 and rad/s^2 (a tenth of
    # robot.max_accel, max_turn_accel_deg), and after the timeout the speeds it may still
    # have, m/s and rad/s (robot.speed, max_turn_rate_deg)
    odometry_timeout: 2.0
    extrapolation: {acceleration: 0.05, angular_acceleration: 0.15, max_speed: 0.8,
                    max_turn_rate: 0.79}
    diagonal: false          # full motion covariance
  initial:                 # route.start, with a prior uncertainty (sds: m, m, rad)
    position: [8.0, 20.0]
    heading: 0.0
    covariance: [0.1, 0.1, 0.02]
  # Loss of track and relocalisation from the LRF scans (docs/models.md, "Loss of track and
  # relocalisation"); `initial: unknown` instead of a prior localises globally.
  relocalisation:
    enabled: true
    loss: {min_observations: 3, min_fused_fraction: 0.5, scans: 5}   # 5 bad scans in a row: lost
    confirm_scans: 3          # good scans after a relocalisation: tracking again
    keep_distance: 0.5        # m and deg: a relocalised pose this close to the filter's keeps
    keep_angle_deg: 5.0       #   the track (the loss was a false alarm; also a chi-square test)
    max_hypotheses: 2000      # pose hypotheses scored per scan (bounds the cost)
    min_inliers: 4            # observations the accepted pose must explain...
    min_inlier_fraction: 0.5  # ...and this fraction of the scan's
    margin: 1                 # inliers over every distinct other pose
    min_baseline: 1.0         # m between the two observations of a hypothesis
    pair_tolerance: 0.3       # m (+ inlier_slope x both ranges): pair separations agree
    inlier_distance: 0.3      # m (+ inlier_slope x range): an observation is explained
    inlier_slope: 0.05
    distinct_distance: 1.0    # m and deg: poses further apart are different answers
    distinct_angle_deg: 17.0
    covariance_inflation: 4.0 # P = 4 x the Gauss-Newton covariance of the fitted pose
    min_position_sigma: 0.05  #   + diag(0.05^2, 0.05^2, (1 deg)^2): a floor for filters whose
    min_heading_sigma_deg: 1.0 #  R is over-confident (their fit is too)
  ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
  output: {publish_rate: 10.0, publish_after_update: true, status_rate: 2.0}
  sensors:
    odometry: {channel: SENSOR_ODOMETRY, type: odometry, period: 0.02}
    lrf:
      channel: SENSOR_LRF
      period: 0.2
      type: landmark
      # sigma_r(d) = 0.02 + 0.01 d m, sigma_b = 0.5 deg, range-bearing correlation 0.3
      # (the LRF's design, sensors.lrf.noise)
      noise: {covariance: [[0.0004, 5.23599e-05], [5.23599e-05, 7.61544e-05]], form: linear, slope: [0.01, 0.0]}

estimator_ekf_fixed:
  # experiment: fixed R at the nominal sigma (run with --filter ekf)
  model: indoor
  lag: 0.1                 # s: odometry 50 Hz, LRF 5 Hz, latencies 2 and 20 ms
  gate_probability: 0.999  # chi-square gate (2 dof) of association and update
  association: nearest     # by id where the LRF gives one, nearest neighbour for id -1
  process:
    track: 0.50            # m, nominal (robot.track)
    wheel_sigma: 0.01      # m/sqrt(m): Var = k^2 |d| per wheel (sensors.odometry.noise.k)
    wheel_correlation: 0.3  # (sensors.odometry.noise.correlation)
    per_metre: [0.0, 0.0]    # sd of (ds [m], dth [rad]) per sqrt(m) beyond the wheel model: none needed
    # While no odometry covers the motion (a stalled or late driver; docs/models.md) the
    # robot is taken to keep its last speed and turn rate for odometry_timeout s, then to
    # stop; sd of the accelerations meanwhile, m/s^2 and rad/s^2 (a tenth of
    # robot.max_accel, max_turn_accel_deg), and after the timeout the speeds it may still
    # have, m/s and rad/s (robot.speed, max_turn_rate_deg)
    odometry_timeout: 2.0
    extrapolation: {acceleration: 0.05, angular_acceleration: 0.15, max_speed: 0.8,
                    max_turn_rate: 0.79}
    diagonal: false          # full motion covariance
  initial:                 # route.start, with a prior uncertainty (sds: m, m, rad)
    position: [8.0, 20.0]
    heading: 0.0
    covariance: [0.1, 0.1, 0.02]
  # Loss of track and relocalisation from the LRF scans (docs/models.md, "Loss of track and
  # relocalisation"); `initial: unknown` instead of a prior localises globally.
  relocalisation:
    enabled: true
    loss: {min_observations: 3, min_fused_fraction: 0.5, scans: 5}   # 5 bad scans in a row: lost
    confirm_scans: 3          # good scans after a relocalisation: tracking again
    keep_distance: 0.5        # m and deg: a relocalised pose this close to the filter's keeps
    keep_angle_deg: 5.0       #   the track (the loss was a false alarm; also a chi-square test)
    max_hypotheses: 2000      # pose hypotheses scored per scan (bounds the cost)
    min_inliers: 4            # observations the accepted pose must explain...
    min_inlier_fraction: 0.5  # ...and this fraction of the scan's
    margin: 1                 # inliers over every distinct other pose
    min_baseline: 1.0         # m between the two observations of a hypothesis
    pair_tolerance: 0.3       # m (+ inlier_slope x both ranges): pair separations agree
    inlier_distance: 0.3      # m (+ inlier_slope x range): an observation is explained
    inlier_slope: 0.05
    distinct_distance: 1.0    # m and deg: poses further apart are different answers
    distinct_angle_deg: 17.0
    covariance_inflation: 4.0 # P = 4 x the Gauss-Newton covariance of the fitted pose
    min_position_sigma: 0.05  #   + diag(0.05^2, 0.05^2, (1 deg)^2): a floor for filters whose
    min_heading_sigma_deg: 1.0 #  R is over-confident (their fit is too)
    # This filter's R (0.02 m at every range) is its experiment, not the LRF: the relocaliser
    # scores and fits with the LRF's design (as the adaptive sections), so that it does not
    # accept a wrong pose because the far landmarks fail a gate 15x too tight
    noise: {covariance: [[0.0004, 5.23599e-05], [5.23599e-05, 7.61544e-05]], form: linear, slope: [0.01, 0.0]}
  ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
  output: {publish_rate: 10.0, publish_after_update: true, status_rate: 2.0}
  sensors:
    odometry: {channel: SENSOR_ODOMETRY, type: odometry, period: 0.02}
    lrf:
      channel: SENSOR_LRF
      period: 0.2
      type: landmark
      # one range sigma for every distance: the LRF's nominal 0.02 m (its sigma at short
      # range, what a data sheet gives); bearing sigma and correlation as in the adaptive ones
      noise: {covariance: [[0.0004, 5.23599e-05], [5.23599e-05, 7.61544e-05]], form: fixed}

estimator_ekf_fixed_rms:
  # experiment: fixed R at the RMS sigma (run with --filter ekf)
  model: indoor
  lag: 0.1                 # s: odometry 50 Hz, LRF 5 Hz, latencies 2 and 20 ms
  gate_probability: 0.999  # chi-square gate (2 dof) of association and update
  association: nearest     # by id where the LRF gives one, nearest neighbour for id -1
  process:
    track: 0.50            # m, nominal (robot.track)
    wheel_sigma: 0.01      # m/sqrt(m): Var = k^2 |d| per wheel (sensors.odometry.noise.k)
    wheel_correlation: 0.3  # (sensors.odometry.noise.correlation)
    per_metre: [0.0, 0.0]    # sd of (ds [m], dth [rad]) per sqrt(m) beyond the wheel model: none needed
    # While no odometry covers the motion (a stalled or late driver; docs/models.md) the
    # robot is taken to keep its last speed and turn rate for odometry_timeout s, then to
    # stop; sd of the accelerations meanwhile, m/s^2 and rad/s^2 (a tenth of
    # robot.max_accel, max_turn_accel_deg), and after the timeout the speeds it may still
    # have, m/s and rad/s (robot.speed, max_turn_rate_deg)
    odometry_timeout: 2.0
    extrapolation: {acceleration: 0.05, angular_acceleration: 0.15, max_speed: 0.8,
                    max_turn_rate: 0.79}
    diagonal: false          # full motion covariance
  initial:                 # route.start, with a prior uncertainty (sds: m, m, rad)
    position: [8.0, 20.0]
    heading: 0.0
    covariance: [0.1, 0.1, 0.02]
  # Loss of track and relocalisation from the LRF scans (docs/models.md, "Loss of track and
  # relocalisation"); `initial: unknown` instead of a prior localises globally.
  relocalisation:
    enabled: true
    loss: {min_observations: 3, min_fused_fraction: 0.5, scans: 5}   # 5 bad scans in a row: lost
    confirm_scans: 3          # good scans after a relocalisation: tracking again
    keep_distance: 0.5        # m and deg: a relocalised pose this close to the filter's keeps
    keep_angle_deg: 5.0       #   the track (the loss was a false alarm; also a chi-square test)
    max_hypotheses: 2000      # pose hypotheses scored per scan (bounds the cost)
    min_inliers: 4            # observations the accepted pose must explain...
    min_inlier_fraction: 0.5  # ...and this fraction of the scan's
    margin: 1                 # inliers over every distinct other pose
    min_baseline: 1.0         # m between the two observations of a hypothesis
    pair_tolerance: 0.3       # m (+ inlier_slope x both ranges): pair separations agree
    inlier_distance: 0.3      # m (+ inlier_slope x range): an observation is explained
    inlier_slope: 0.05
    distinct_distance: 1.0    # m and deg: poses further apart are different answers
    distinct_angle_deg: 17.0
    covariance_inflation: 4.0 # P = 4 x the Gauss-Newton covariance of the fitted pose
    min_position_sigma: 0.05  #   + diag(0.05^2, 0.05^2, (1 deg)^2): a floor for filters whose
    min_heading_sigma_deg: 1.0 #  R is over-confident (their fit is too)
  ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
  output: {publish_rate: 10.0, publish_after_update: true, status_rate: 2.0}
  sensors:
    odometry: {channel: SENSOR_ODOMETRY, type: odometry, period: 0.02}
    lrf:
      channel: SENSOR_LRF
      period: 0.2
      type: landmark
      # one range sigma for every distance, the best constant: 0.18 m, the RMS of the
      # adaptive 0.02 + 0.01 d over the ranges the LRF reports on this floor
      # (scripts/indoor-experiments --fixed-sigma prints it); bearing as in the adaptive ones
      noise: {covariance: [[0.0324, 0.000471239], [0.000471239, 7.61544e-05]], form: fixed}

estimator_ekf_adaptive:
  # experiment: adaptive R (run with --filter ekf)
  model: indoor
  lag: 0.1                 # s: odometry 50 Hz, LRF 5 Hz, latencies 2 and 20 ms
  gate_probability: 0.999  # chi-square gate (2 dof) of association and update
  association: nearest     # by id where the LRF gives one, nearest neighbour for id -1
  process:
    track: 0.50            # m, nominal (robot.track)
    wheel_sigma: 0.01      # m/sqrt(m): Var = k^2 |d| per wheel (sensors.odometry.noise.k)
    wheel_correlation: 0.3  # (sensors.odometry.noise.correlation)
    per_metre: [0.0, 0.0]    # sd of (ds [m], dth [rad]) per sqrt(m) beyond the wheel model: none needed
    # While no odometry covers the motion (a stalled or late driver; docs/models.md) the
    # robot is taken to keep its last speed and turn rate for odometry_timeout s, then to
    # stop; sd of the accelerations meanwhile, m/s^2 and rad/s^2 (a tenth of
    # robot.max_accel, max_turn_accel_deg), and after the timeout the speeds it may still
    # have, m/s and rad/s (robot.speed, max_turn_rate_deg)
    odometry_timeout: 2.0
    extrapolation: {acceleration: 0.05, angular_acceleration: 0.15, max_speed: 0.8,
                    max_turn_rate: 0.79}
    diagonal: false          # full motion covariance
  initial:                 # route.start, with a prior uncertainty (sds: m, m, rad)
    position: [8.0, 20.0]
    heading: 0.0
    covariance: [0.1, 0.1, 0.02]
  # Loss of track and relocalisation from the LRF scans (docs/models.md, "Loss of track and
  # relocalisation"); `initial: unknown` instead of a prior localises globally.
  relocalisation:
    enabled: true
    loss: {min_observations: 3, min_fused_fraction: 0.5, scans: 5}   # 5 bad scans in a row: lost
    confirm_scans: 3          # good scans after a relocalisation: tracking again
    keep_distance: 0.5        # m and deg: a relocalised pose this close to the filter's keeps
    keep_angle_deg: 5.0       #   the track (the loss was a false alarm; also a chi-square test)
    max_hypotheses: 2000      # pose hypotheses scored per scan (bounds the cost)
    min_inliers: 4            # observations the accepted pose must explain...
    min_inlier_fraction: 0.5  # ...and this fraction of the scan's
    margin: 1                 # inliers over every distinct other pose
    min_baseline: 1.0         # m between the two observations of a hypothesis
    pair_tolerance: 0.3       # m (+ inlier_slope x both ranges): pair separations agree
    inlier_distance: 0.3      # m (+ inlier_slope x range): an observation is explained
    inlier_slope: 0.05
    distinct_distance: 1.0    # m and deg: poses further apart are different answers
    distinct_angle_deg: 17.0
    covariance_inflation: 4.0 # P = 4 x the Gauss-Newton covariance of the fitted pose
    min_position_sigma: 0.05  #   + diag(0.05^2, 0.05^2, (1 deg)^2): a floor for filters whose
    min_heading_sigma_deg: 1.0 #  R is over-confident (their fit is too)
  ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
  output: {publish_rate: 10.0, publish_after_update: true, status_rate: 2.0}
  sensors:
    odometry: {channel: SENSOR_ODOMETRY, type: odometry, period: 0.02}
    lrf:
      channel: SENSOR_LRF
      period: 0.2
      type: landmark
      # sigma_r(d) = 0.02 + 0.01 d m, sigma_b = 0.5 deg, range-bearing correlation 0.3
      # (the LRF's design, sensors.lrf.noise)
      noise: {covariance: [[0.0004, 5.23599e-05], [5.23599e-05, 7.61544e-05]], form: linear, slope: [0.01, 0.0]}

estimator_ukf_adaptive:
  # experiment: adaptive R (run with --filter ukf)
  model: indoor
  lag: 0.1                 # s: odometry 50 Hz, LRF 5 Hz, latencies 2 and 20 ms
  gate_probability: 0.999  # chi-square gate (2 dof) of association and update
  association: nearest     # by id where the LRF gives one, nearest neighbour for id -1
  process:
    track: 0.50            # m, nominal (robot.track)
    wheel_sigma: 0.01      # m/sqrt(m): Var = k^2 |d| per wheel (sensors.odometry.noise.k)
    wheel_correlation: 0.3  # (sensors.odometry.noise.correlation)
    per_metre: [0.0, 0.0]    # sd of (ds [m], dth [rad]) per sqrt(m) beyond the wheel model: none needed
    # While no odometry covers the motion (a stalled or late driver; docs/models.md) the
    # robot is taken to keep its last speed and turn rate for odometry_timeout s, then to
    # stop; sd of the accelerations meanwhile, m/s^2 and rad/s^2 (a tenth of
    # robot.max_accel, max_turn_accel_deg), and after the timeout the speeds it may still
    # have, m/s and rad/s (robot.speed, max_turn_rate_deg)
    odometry_timeout: 2.0
    extrapolation: {acceleration: 0.05, angular_acceleration: 0.15, max_speed: 0.8,
                    max_turn_rate: 0.79}
    diagonal: false          # full motion covariance
  initial:                 # route.start, with a prior uncertainty (sds: m, m, rad)
    position: [8.0, 20.0]
    heading: 0.0
    covariance: [0.1, 0.1, 0.02]
  # Loss of track and relocalisation from the LRF scans (docs/models.md, "Loss of track and
  # relocalisation"); `initial: unknown` instead of a prior localises globally.
  relocalisation:
    enabled: true
    loss: {min_observations: 3, min_fused_fraction: 0.5, scans: 5}   # 5 bad scans in a row: lost
    confirm_scans: 3          # good scans after a relocalisation: tracking again
    keep_distance: 0.5        # m and deg: a relocalised pose this close to the filter's keeps
    keep_angle_deg: 5.0       #   the track (the loss was a false alarm; also a chi-square test)
    max_hypotheses: 2000      # pose hypotheses scored per scan (bounds the cost)
    min_inliers: 4            # observations the accepted pose must explain...
    min_inlier_fraction: 0.5  # ...and this fraction of the scan's
    margin: 1                 # inliers over every distinct other pose
    min_baseline: 1.0         # m between the two observations of a hypothesis
    pair_tolerance: 0.3       # m (+ inlier_slope x both ranges): pair separations agree
    inlier_distance: 0.3      # m (+ inlier_slope x range): an observation is explained
    inlier_slope: 0.05
    distinct_distance: 1.0    # m and deg: poses further apart are different answers
    distinct_angle_deg: 17.0
    covariance_inflation: 4.0 # P = 4 x the Gauss-Newton covariance of the fitted pose
    min_position_sigma: 0.05  #   + diag(0.05^2, 0.05^2, (1 deg)^2): a floor for filters whose
    min_heading_sigma_deg: 1.0 #  R is over-confident (their fit is too)
  ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
  output: {publish_rate: 10.0, publish_after_update: true, status_rate: 2.0}
  sensors:
    odometry: {channel: SENSOR_ODOMETRY, type: odometry, period: 0.02}
    lrf:
      channel: SENSOR_LRF
      period: 0.2
      type: landmark
      # sigma_r(d) = 0.02 + 0.01 d m, sigma_b = 0.5 deg, range-bearing correlation 0.3
      # (the LRF's design, sensors.lrf.noise)
      noise: {covariance: [[0.0004, 5.23599e-05], [5.23599e-05, 7.61544e-05]], form: linear, slope: [0.01, 0.0]}

estimator_ekf_adaptive_diagonal:
  # experiment: adaptive R, diagonal-only motion and measurement covariances (--filter ekf)
  model: indoor
  lag: 0.1                 # s: odometry 50 Hz, LRF 5 Hz, latencies 2 and 20 ms
  gate_probability: 0.999  # chi-square gate (2 dof) of association and update
  association: nearest     # by id where the LRF gives one, nearest neighbour for id -1
  process:
    track: 0.50            # m, nominal (robot.track)
    wheel_sigma: 0.01      # m/sqrt(m): Var = k^2 |d| per wheel (sensors.odometry.noise.k)
    wheel_correlation: 0.0    # diagonal variant: wheels independent too
    per_metre: [0.0, 0.0]    # sd of (ds [m], dth [rad]) per sqrt(m) beyond the wheel model: none needed
    # While no odometry covers the motion (a stalled or late driver; docs/models.md) the
    # robot is taken to keep its last speed and turn rate for odometry_timeout s, then to
    # stop; sd of the accelerations meanwhile, m/s^2 and rad/s^2 (a tenth of
    # robot.max_accel, max_turn_accel_deg), and after the timeout the speeds it may still
    # have, m/s and rad/s (robot.speed, max_turn_rate_deg)
    odometry_timeout: 2.0
    extrapolation: {acceleration: 0.05, angular_acceleration: 0.15, max_speed: 0.8,
                    max_turn_rate: 0.79}
    diagonal: true           # drop the (ds, dth) cross term
  initial:                 # route.start, with a prior uncertainty (sds: m, m, rad)
    position: [8.0, 20.0]
    heading: 0.0
    covariance: [0.1, 0.1, 0.02]
  # Loss of track and relocalisation from the LRF scans (docs/models.md, "Loss of track and
  # relocalisation"); `initial: unknown` instead of a prior localises globally.
  relocalisation:
    enabled: true
    loss: {min_observations: 3, min_fused_fraction: 0.5, scans: 5}   # 5 bad scans in a row: lost
    confirm_scans: 3          # good scans after a relocalisation: tracking again
    keep_distance: 0.5        # m and deg: a relocalised pose this close to the filter's keeps
    keep_angle_deg: 5.0       #   the track (the loss was a false alarm; also a chi-square test)
    max_hypotheses: 2000      # pose hypotheses scored per scan (bounds the cost)
    min_inliers: 4            # observations the accepted pose must explain...
    min_inlier_fraction: 0.5  # ...and this fraction of the scan's
    margin: 1                 # inliers over every distinct other pose
    min_baseline: 1.0         # m between the two observations of a hypothesis
    pair_tolerance: 0.3       # m (+ inlier_slope x both ranges): pair separations agree
    inlier_distance: 0.3      # m (+ inlier_slope x range): an observation is explained
    inlier_slope: 0.05
    distinct_distance: 1.0    # m and deg: poses further apart are different answers
    distinct_angle_deg: 17.0
    covariance_inflation: 4.0 # P = 4 x the Gauss-Newton covariance of the fitted pose
    min_position_sigma: 0.05  #   + diag(0.05^2, 0.05^2, (1 deg)^2): a floor for filters whose
    min_heading_sigma_deg: 1.0 #  R is over-confident (their fit is too)
  ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
  output: {publish_rate: 10.0, publish_after_update: true, status_rate: 2.0}
  sensors:
    odometry: {channel: SENSOR_ODOMETRY, type: odometry, period: 0.02}
    lrf:
      channel: SENSOR_LRF
      period: 0.2
      type: landmark
      # as adaptive, but diagonal R0 (no range-bearing correlation)
      noise: {covariance: [0.02, 0.00872665], form: linear, slope: [0.01, 0.0]}
