# The maintained mutation list of scripts/mutate (docs/testing.md). Each mutant is a small
# deliberate bug: `find` must occur exactly once in `file` and is replaced by `replace`; the
# suite's targets are rebuilt and its tests must fail. `bug` says what a user would see if it
# shipped. A mutant that survives for a good reason (it is equivalent, or what it breaks is
# outside what tests can observe) carries `accepted: <the reason>`.
#
# Suites: what to build (ninja targets) and which tests run (ctest regex, pytest arguments).
# Only the suite's targets are rebuilt for a mutant, so a suite lists every binary its tests
# run: one it does not list may still hold an earlier mutant (its ctest tests are left out by
# label; a binary that pytest starts must be listed).
suites:
  # The filter's three test binaries are separate suites: a mutated header is rebuilt into
  # the binary whose tests must catch it only (the others keep their unmutated build).
  filter:
    build: [kfloc_filter_test]
    ctest: '^filter\.'
  filter-allocation:
    build: [kfloc_filter_alloc_test]
    ctest: '^filter\.'
  filter-indoor:
    build: [kfloc_filter_indoor_test]
    ctest: '^filter\.'
  filter-caches:
    build: [kfloc_filter_step_caches_test]
    ctest: '^filter\.'
  common:
    build: [kfloc_common_test]
    ctest: '^common\.'
  estimator:
    build: [kfloc_estimator_test]
    ctest: '^estimator\.'
  sensors:
    build: [kfloc_sensors_test, kfloc-driver, kfloc-simulator, kfloc-batch-generate, kfloc-replay]
    ctest: '^sensors\.'
    pytest: [tests/python/test_accuracy.py, tests/python/test_drivers_e2e.py]
  pipeline:
    build: [kfloc-batch-generate, kfloc-replay]
    pytest: [tests/python/test_accuracy.py, tests/python/test_golden_replay.py]
  launch:
    build: [kfloc-estimator, kfloc-simulator]
    pytest: [tests/python/test_launch.py]
  evaluation:
    build: [kfloc-batch-generate, kfloc-replay]
    pytest: [tests/python/test_evaluate_math.py, tests/python/test_montecarlo.py,
             tests/python/test_evaluate_logs.py, tests/python/test_verify_sensors.py]

mutants:
  # Cheapest suites first (a run stopped early has covered the most).
  # --- launcher policies ---------------------------------------------------------------------
  - id: back-off-ignored
    suite: launch
    file: scripts/kfloc_py/launch/process.py
    find: '            self.start_due = now + delay'
    replace: '            self.start_due = now'
    bug: a crashing process is restarted at once, in a tight loop
  - id: max-restarts-off-by-one
    suite: launch
    file: scripts/kfloc_py/launch/process.py
    find: '        if wants_restart and self.restarts < self.max_restarts:'
    replace: '        if wants_restart and self.restarts <= self.max_restarts:'
    bug: one restart more than configured
  - id: config-error-restarted
    suite: launch
    file: scripts/kfloc_py/launch/process.py
    find: '        if code == CONFIG_ERROR_EXIT and ran_for < STARTUP_WINDOW:'
    replace: '        if False:'
    bug: a process with a configuration error is restarted with growing delays (31.7 s lost)
  - id: heartbeat-never-hangs
    suite: launch
    file: scripts/kfloc_py/launch/process.py
    find: '        return now - since > self.heartbeat_timeout'
    replace: '        return False'
    bug: a hung process is never killed and restarted

  # --- evaluation statistics ---------------------------------------------------------------
  - id: rmse-is-the-mean
    suite: evaluation
    file: scripts/kfloc_py/common/stats.py
    find: '        "rmse": float(np.sqrt(np.mean(norm ** 2))),'
    replace: '        "rmse": float(np.mean(norm)),'
    bug: the RMSE column shows the mean error
  - id: chi2-interval-one-tail
    suite: evaluation
    file: scripts/kfloc_py/common/stats.py
    find: '    return [float(sps.chi2.ppf(alpha / 2, total) / n), float(sps.chi2.ppf(1 - alpha / 2, total) / n)]'
    replace: '    return [float(sps.chi2.ppf(alpha, total) / n), float(sps.chi2.ppf(1 - alpha, total) / n)]'
    bug: the consistency intervals are 90 % intervals labelled 95 %
  - id: effective-sample-size-ignores-correlation
    suite: evaluation
    file: scripts/kfloc_py/common/stats.py
    find: '    return float(n / (1.0 + 2.0 * s))'
    replace: '    return float(n)'
    bug: the NEES interval of one run is far too narrow (its epochs are correlated)
  - id: sigma-interval-wrong-dof
    suite: evaluation
    file: scripts/kfloc_py/common/stats.py
    find: '    dof = n if mean_known else n - 1'
    replace: '    dof = 1 if mean_known else 2'
    bug: the generator's sigma checks accept any sigma

  # --- drivers: each noise element, timing, latency ---------------------------------------
  - id: dvl-measures-world-velocity
    suite: sensors
    file: sensors/src/kinds/dvl.cpp
    find: '  return s.velocity_body;'
    replace: '  return s.velocity_world;'
    bug: the simulated DVL reports world-frame velocity, which no real DVL does
  - id: exact-sample-periods
    suite: sensors
    file: sensors/src/sample_clock.cpp
    find: '  jitter_sum_ += jitter_sigma_ * standard_normal(rng_);'
    replace: '  (void)standard_normal(rng_);'
    bug: every sensor samples at exact periods (no sampling-time jitter)
  - id: time-of-flight-x1.5
    suite: sensors
    file: sensors/src/sensor_sampler.cpp
    find: '      if (params_.time_of_flight) m.latency += m.clean[0] / sound_speed_;'
    replace: '      if (params_.time_of_flight) m.latency += 1.5 * m.clean[0] / sound_speed_;'
    bug: acoustic ranges arrive later than sound takes to travel
  - id: correlated-epochs-never-advance
    suite: sensors
    file: sensors/src/correlated_noise.cpp
    find: '  while (t > static_cast<double>(epoch_ + 1) * t_gap_) {'
    replace: '  while (t > static_cast<double>(epoch_ + 1) * t_gap_ * 1e9) {'
    bug: the correlated noise term is one constant for the whole run (a bias, not t_gap epochs)
  - id: outliers-never-drawn
    suite: sensors
    file: sensors/src/outliers.cpp
    find: '  const bool outlier = uniform01(rng_) < params_.probability;'
    replace: '  const bool outlier = uniform01(rng_) < 0.0 * params_.probability;'
    bug: the designed outliers never happen
  - id: gauss-markov-bias-frozen
    suite: sensors
    file: sensors/src/bias.cpp
    find: '      state_[i] = phi * state_[i] + sigma_[i] * drive * standard_normal(rng_);'
    replace: '      state_[i] = phi * state_[i] + 0.0 * sigma_[i] * drive * standard_normal(rng_);'
    bug: the slow bias of depth and AHRS never moves
  - id: relative-noise-dropped
    suite: sensors
    file: sensors/src/noise_channel.cpp
    find: '  const double relative = params_.relative_sigma * clean.norm();'
    replace: '  const double relative = 0.0 * params_.relative_sigma * clean.norm();'
    bug: the distance- and speed-proportional noise of the datasheet preset is missing
  - id: constant-latency-ignored
    suite: sensors
    file: sensors/src/sensor_sampler.cpp
    find: '    m.latency = params_.latency;'
    replace: '    m.latency = 0.0;'
    bug: every sensor publishes at its sample instant (no latency)

  # --- the pipeline as a whole -------------------------------------------------------------
  - id: new-attitude-used-for-the-past
    suite: pipeline
    file: estimator/include/kfloc/estimator/underwater_fuser.hpp
    find: "      if (initialized_) predict_to(m.utime);\n      const double roll = m.z[AttitudeZ::roll]"
    replace: "      const double roll = m.z[AttitudeZ::roll]"
    bug: the interval before an AHRS sample is predicted with the new attitude, not the held one
  - id: dvl-world-velocity-pipeline
    suite: pipeline
    file: sensors/src/kinds/dvl.cpp
    find: '  return s.velocity_body;'
    replace: '  return s.velocity_world;'
    bug: as dvl-measures-world-velocity, through batch generation and replay only

  # --- filter core: gating, the update, the guards --------------------------------------
  - id: gate-4x-loose
    suite: filter
    file: estimator/filter/include/kfloc/filter/innovation.hpp
    find: 'bool passes_gate() const { return valid() && nis <= gate; }'
    replace: 'bool passes_gate() const { return valid() && nis <= 4 * gate; }'
    bug: outliers up to 4x the chi-square threshold are fused
  - id: gate-quantile-from-the-wrong-tail
    suite: filter
    file: estimator/filter/include/kfloc/filter/gating.hpp
    find: '  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), probability);'
    replace: '  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), 1.0 - probability);'
    bug: a 0.999 gate gets the 0.001 quantile and rejects nearly every measurement
  - id: copy-fixed-half
    suite: filter
    file: estimator/filter/include/kfloc/filter/fixed_copy.hpp
    find: '    std::memcpy(dst.data(), src.data(), bytes);'
    replace: '    std::memcpy(dst.data(), src.data(), bytes / 2);'
    bug: a 14-state snapshot restores only the first half of P (a rewind corrupts the belief)
  - id: wrap-shortcut-closed-at-minus-pi
    suite: filter
    file: estimator/filter/include/kfloc/filter/angles.hpp
    find: '  if (a > -kPi && a <= kPi) return a;'
    replace: '  if (a >= -kPi && a <= kPi) return a;'
    bug: a residual of exactly half a turn keeps its sign, -pi and +pi both appear (two states for one heading)
  - id: error-scaling-skips-the-diagonal
    suite: filter
    file: estimator/filter/include/kfloc/models/underwater_process.hpp
    find: '      for (int r = c; r < N; ++r) a[c * N + r] = a[c * N + r] * pc * p[r];'
    replace: '      for (int r = c + 1; r < N; ++r) a[c * N + r] = a[c * N + r] * pc * p[r];'
    bug: the error states' variances are not decayed in the prediction (they grow without bound)
  - id: attitude-table-fills-only-empty-slots
    suite: filter-caches
    file: estimator/filter/include/kfloc/models/rotation_cache.hpp
    find: '    if (!s.holds(roll, pitch, yaw)) {'
    replace: '    if (s.roll != s.roll) {'
    bug: a slot taken by another attitude returns that attitude's rotation derivatives (a rewind predicts with the wrong attitude)
  - id: ldl-pivot-admits-infinity
    suite: filter
    file: estimator/filter/include/kfloc/filter/detail/checks.hpp
    find: '    if (!(dj > 0.0 && dj < std::numeric_limits<double>::infinity())) return false;'
    replace: '    if (!(dj > 0.0)) return false;'
    bug: a prediction whose covariance has +Inf on its diagonal is committed (the filters no longer check P's finiteness before the factorisation)
  - id: position-rows-reassociated
    suite: filter-caches
    file: estimator/filter/include/kfloc/models/underwater_process.hpp
    find: '      r[2] = M(2, 0) * v[0] + (M(2, 1) * v[1] + M(2, 2) * v[2]);'
    replace: '      r[2] = (M(2, 0) * v[0] + M(2, 1) * v[1]) + M(2, 2) * v[2];'
    bug: the depth row of the propagated covariance differs from the block products in its last bits (replays of the deployed scenario no longer byte-identical across the change)
  - id: row-pass-skips-the-attitude-error-columns
    suite: filter-caches
    file: estimator/filter/include/kfloc/models/underwater_process.hpp
    find: '      for (int c = uw::kEr; c < uw::kEr + 3; ++c) column(c);'
    replace: '      // (the attitude-error columns skipped too)'
    bug: the position block of the 14- and 15-state prediction misses the attitude errors' coupling (G P_ee G' and its cross terms), so the position variance is too small
  - id: prediction-not-mirrored
    suite: filter
    file: estimator/filter/include/kfloc/filter/detail/belief.hpp
    find: '    mirror_lower<N>(P);'
    replace: '    // (not mirrored)'
    bug: a prediction keeps its candidate's upper triangle, which the underwater model does not compute, so P is asymmetric, its upper cross-covariances are stale, and the updates (P H') use them
  - id: ekf-heap-temporary
    suite: filter-allocation
    file: estimator/filter/include/kfloc/filter/ekf.hpp
    find: '    return this->commit_lower(x, P) ? UpdateStatus::Fused : UpdateStatus::NumericFailure;'
    replace: "    P = Eigen::MatrixXd(P);\n    return this->commit_lower(x, P) ? UpdateStatus::Fused : UpdateStatus::NumericFailure;"
    bug: a heap allocation in every EKF update (real-time jitter, malloc under a lock)
  - id: joseph-term-dropped
    suite: filter
    file: estimator/filter/include/kfloc/filter/ekf.hpp
    find: '      detail::add_lower_product(P, 1.0, KR, K);'
    replace: '      // (K R K'' dropped)'
    bug: the Joseph form without its K R K' term shrinks P too fast (overconfident)
  - id: ekf-stale-innovation-accepted
    suite: filter
    file: estimator/filter/include/kfloc/filter/ekf.hpp
    find: '    if (inn.revision != revision_) return UpdateStatus::RejectedStale;'
    replace: '    // (revision not checked)'
    bug: an innovation computed before another update is applied to the new state
  - id: negative-dt-predicted
    suite: filter
    file: estimator/filter/include/kfloc/filter/ekf.hpp
    find: '    if (!std::isfinite(dt) || dt < 0.0) return PredictStatus::RejectedInvalid;'
    replace: '    if (!std::isfinite(dt)) return PredictStatus::RejectedInvalid;'
    bug: a prediction backwards in time shrinks P (Q negative)
  - id: no-symmetrisation
    suite: filter
    file: estimator/filter/include/kfloc/filter/detail/belief.hpp
    find: '    symmetrize<N>(P);'
    replace: '    // (not symmetrised)'
    bug: rounding makes P asymmetric, and the asymmetry grows over a long run
  - id: no-positive-definiteness-check
    suite: filter
    file: estimator/filter/include/kfloc/filter/detail/belief.hpp
    find: '    if (!positive_definite(P)) return false;'
    replace: '    (void)positive_definite(P);'
    bug: an indefinite P is kept; the next steps produce negative variances and NaN
  - id: ukf-wc0-equals-wm0
    suite: filter
    file: estimator/filter/include/kfloc/filter/unscented.hpp
    find: '    wc_[0] = wm_[0] + 1.0 - p.alpha * p.alpha + p.beta;'
    replace: '    wc_[0] = wm_[0];'
    bug: the scaled unscented transform loses its beta term; covariance too small for alpha < 1
  - id: ukf-sigma-points-one-sided
    suite: filter
    file: estimator/filter/include/kfloc/filter/unscented.hpp
    find: '      out.col(1 + n + i) = normalize(Vector<n>(x - gamma_ * L.col(i)));'
    replace: '      out.col(1 + n + i) = normalize(Vector<n>(x + gamma_ * L.col(i)));'
    bug: the sigma points are not symmetric; the mean is biased
  - id: range-jacobian-sign
    suite: filter
    file: estimator/filter/include/kfloc/models/underwater_measurements.hpp
    find: '    if (r > kMinRange) J.template leftCols<3>() = delta.transpose() / r;'
    replace: '    if (r > kMinRange) J.template leftCols<3>() = -delta.transpose() / r;'
    bug: every EKF range update pushes the position the wrong way
  - id: adaptive-noise-slope-ignored
    suite: filter
    file: estimator/filter/include/kfloc/filter/measurement_noise.hpp
    find: '      const double sigma = form_ == NoiseForm::Linear ? sigma0_[i] + kd'
    replace: '      const double sigma = form_ == NoiseForm::Linear ? sigma0_[i]'
    bug: the distance-adaptive range noise (the thesis' contribution) is a fixed R
  - id: dvl-bias-left-out-of-h
    suite: filter
    file: estimator/filter/include/kfloc/models/underwater_measurements.hpp
    find: '    if constexpr (uw::kHasSensorErrors<N>) z += x.template segment<3>(uw::kBu);'
    replace: '    // (DVL bias left out)'
    bug: the 11-state model's DVL bias state is never observed
  - id: position-ignores-attitude
    suite: filter
    file: estimator/filter/include/kfloc/models/underwater_process.hpp
    find: '    out.template head<3>() += true_rotation(x, u) * x.template segment<3>(uw::kU) * dt;'
    replace: '    out.template head<3>() += x.template segment<3>(uw::kU) * dt;'
    bug: body velocity integrated as if it were world velocity
  - id: lrf-bearing-not-wrapped
    suite: filter-indoor
    file: estimator/filter/include/kfloc/models/indoor_landmark.hpp
    find: 'filter::wrap_angle(std::atan2(dy, dx) - x[indoor::kTheta]));'
    replace: '(std::atan2(dy, dx) - x[indoor::kTheta]));'
    bug: the predicted bearing (INNOV's zhat) leaves (-pi, pi]; the filter itself is safe, its residual wraps

  # --- engine: ordering, late data, duplicates, time sanity, status --------------------
  - id: tie-break-by-arrival
    suite: estimator
    file: estimator/include/kfloc/estimator/fusion_engine.hpp
    find: '    if (a.sensor != b.sensor) return a.sensor < b.sensor;'
    replace: '    // (sensor not compared)'
    bug: two measurements with the same time fuse in arrival order; replay differs from live
  - id: late-beyond-horizon-fused
    suite: estimator
    file: estimator/include/kfloc/estimator/fusion_engine.hpp
    find: '    if (m.utime <= horizon_start_) return FuseResult::Late;'
    replace: '    // (horizon not checked)'
    bug: a measurement older than the horizon is fused out of order at the start of the history
  - id: duplicates-fused
    suite: estimator
    file: estimator/include/kfloc/estimator/fusion_engine.hpp
    find: '    if (contains(m)) return FuseResult::Duplicate;'
    replace: '    // (duplicates not checked)'
    bug: a repeated message is fused again (overconfident, 558x for one range in a burst)
  - id: rewind-to-the-wrong-snapshot
    suite: estimator
    file: estimator/include/kfloc/estimator/fusion_engine.hpp
    find: '      fuser_.restore(at == 0 ? base() : history_[slot(at - 1)].after);'
    replace: '      fuser_.restore(at == 0 ? base() : history_[slot(at)].after);'
    bug: a late measurement is re-fused from a state that already contains a later one
  - id: future-tolerance-ignored
    suite: estimator
    file: estimator/include/kfloc/estimator/data_clock.hpp
    find: '    return saturating_add(options_.future_tolerance,'
    replace: '    return saturating_add(options_.future_tolerance * 1000000,'
    bug: a message far in the future is accepted and holds the estimator for its whole jump
  - id: one-sensor-moves-the-clock
    suite: estimator
    file: estimator/include/kfloc/estimator/data_clock.hpp
    find: '  int confirmations = 3;            // distinct sensors that must agree on a jump'
    replace: '  int confirmations = 1;            // distinct sensors that must agree on a jump'
    bug: one bad sensor restarts the engine (a clock jump) and loses the track
  - id: stale-timeout-10x
    suite: estimator
    file: estimator/src/status_reporter.cpp
    find: '  return saturating_sub(now, silent_since) > to_utime(core_.sensors()[sensor].stale_timeout);'
    replace: '  return saturating_sub(now, silent_since) > to_utime(10 * core_.sensors()[sensor].stale_timeout);'
    bug: a dead sensor is reported stale ten times too late
  - id: unheard-sensor-stale-at-start
    suite: estimator
    file: estimator/src/status_reporter.cpp
    find: '  const Utime silent_since = s.seen ? s.last_heard : listening_since_;'
    replace: '  const Utime silent_since = s.last_heard;'
    bug: a slow sensor not heard yet is reported stale (DEGRADED) from the first input on

  - id: paced-clock-ignores-speed
    suite: common
    file: common/src/clock.cpp
    find: '      mono_start_ + static_cast<Utime>(static_cast<double>(sim_time - sim_start_) / speed_);'
    replace: '      mono_start_ + static_cast<Utime>(static_cast<double>(sim_time - sim_start_));'
    bug: --speed 10 runs the simulator at real time

# The PyPI tool (cosmic-ray, scripts/mutate --python) on modules whose tests run in seconds:
# every operator, comparison, constant and exception of the module is mutated in turn.
python:
  - module: scripts/kfloc_py/evaluation/consistency.py
    pytest: [tests/python/test_evaluate_math.py, tests/python/test_montecarlo.py, -k, "not short_seeded and not set_switches"]
  - module: scripts/kfloc_py/launch/file.py
    pytest: [tests/python/test_launch.py, -k, "substitutions or errors or select or override or parse or defaults_of or resolve_from"]
