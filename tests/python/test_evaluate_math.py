"""Known-answer tests of the evaluation's mathematics: error statistics, truth
interpolation, NEES and its chi-square interval, TUM files, the Cramer-Rao bound."""
import shutil
import subprocess

import numpy as np
import pytest
from scipy import stats as sps

from kfloc_py.common import stats
from kfloc_py.evaluation import consistency, crlb, tum
from kfloc_py.logs.truth import Truth, quaternion_from_euler, rotation_body_to_world, wrap_angle


def test_error_statistics_of_constant_offset():
    err = np.tile([0.3, 0.4, 0.0], (50, 1))
    s = stats.error_statistics(err)
    assert s["mean"] == pytest.approx(0.5)
    assert s["std"] == pytest.approx(0.0, abs=1e-15)
    assert s["max"] == s["min"] == s["median"] == pytest.approx(0.5)
    assert s["rmse"] == pytest.approx(0.5)
    assert s["rmse_axis"] == pytest.approx([0.3, 0.4, 0.0])


def test_error_statistics_population_sigma_and_rmse_identity():
    err = np.array([[1.0, 0, 0], [0, 2.0, 0], [0, 0, 3.0]])  # norms 1, 2, 3
    s = stats.error_statistics(err)
    assert s["mean"] == pytest.approx(2.0)
    assert s["std"] == pytest.approx(np.sqrt(2.0 / 3.0))  # population, not sample
    assert s["rmse"] == pytest.approx(np.sqrt(14.0 / 3.0))
    assert s["rmse"] ** 2 == pytest.approx(s["mean"] ** 2 + s["std"] ** 2)
    # The thesis' Table 3.11 obeys the same identity (SEED_NOTES.md).
    assert 0.1629 ** 2 + 0.0909 ** 2 == pytest.approx(0.1866 ** 2, rel=2e-3)


def _truth(t, pos, yaw):
    z = np.zeros((len(t), 3))
    att = np.column_stack([np.zeros_like(t), np.zeros_like(t), yaw])
    return Truth(np.asarray(t, float), np.asarray(pos, float), att, z.copy(), z.copy(), z.copy())


def test_interpolation_is_linear_in_position_and_takes_the_short_arc_in_yaw():
    tr = _truth([0.0, 0.01, 0.02], [[0, 0, 0], [1, 2, 3], [2, 2, 2]], [3.10, -3.10, -3.00])
    q = tr.at([0.005, 0.015])
    assert q.position[0] == pytest.approx([0.5, 1.0, 1.5])
    assert q.position[1] == pytest.approx([1.5, 2.0, 2.5])
    # 3.10 -> -3.10 crosses +-pi: the midpoint is pi, not 0.
    assert abs(wrap_angle(q.attitude[0, 2] - np.pi)) < 1e-12
    assert q.attitude[1, 2] == pytest.approx(-3.05)
    assert tr.covers([-0.001, 0.0, 0.02, 0.021]).tolist() == [False, True, True, False]


def test_wrap_angle_range():
    a = wrap_angle(np.array([np.pi, -np.pi, 3 * np.pi, 0.1]))
    assert a.tolist() == pytest.approx([np.pi, np.pi, np.pi, 0.1])


def test_quaternion_and_rotation_agree():
    att = np.array([0.1, -0.2, 2.5])
    qx, qy, qz, qw = quaternion_from_euler(att)
    R_q = np.array([[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                    [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                    [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]])
    assert np.allclose(R_q, rotation_body_to_world(att), atol=1e-12)


def _random_spd(rng, n):
    A = rng.normal(size=(n, n))
    return A @ A.T + n * np.eye(n)


def test_nees_of_a_known_gaussian_lies_in_its_chi2_interval():
    rng = np.random.default_rng(42)
    N, n = 4000, 3
    P = np.array([_random_spd(rng, n) for _ in range(N)])
    e = np.array([np.linalg.cholesky(p) @ rng.normal(size=n) for p in P])
    s = consistency.summary(consistency.nees(e, P), n)
    # Independent draws: the 95% interval of chi2(N n)/N holds (seeded, so this is
    # deterministic; the interval's half width is 1.96 sqrt(2 n / N) = 0.076).
    assert s["interval"][0] <= s["average"] <= s["interval"][1]
    assert s["n_eff"] == pytest.approx(N, rel=0.1)
    assert s["fraction_inside"] == pytest.approx(0.95, abs=3 * np.sqrt(0.05 * 0.95 / N))
    # A filter that claims twice the true covariance has ANEES n / 2: far outside.
    over = consistency.summary(consistency.nees(e, 2 * P), n)
    assert over["average"] == pytest.approx(n / 2, rel=0.05)
    assert over["average"] < over["interval"][0]


def test_nees_marks_a_non_positive_definite_covariance_invalid():
    e = np.ones((2, 2))
    P = np.array([np.eye(2), -np.eye(2)])
    v = consistency.nees(e, P)
    assert v[0] == pytest.approx(2.0) and np.isnan(v[1])
    assert consistency.summary(v, 2)["invalid"] == 1


def test_consistency_summary_of_known_values_and_of_nothing():
    # Values 1, 2, 3 of a 2-dof statistic and two invalid epochs: every field by hand.
    s = consistency.summary(np.array([1.0, np.nan, 2.0, 3.0, np.inf]), 2)
    assert s["n"] == 3 and s["invalid"] == 2 and s["dof"] == 2.0
    assert s["average"] == pytest.approx(2.0) and s["normalized"] == pytest.approx(1.0)
    assert s["interval"] == pytest.approx(stats.chi2_average_interval(3, 2.0))
    # chi2(2)'s 95 % interval is [0.0506, 7.38]: all three values are inside it.
    assert s["fraction_inside"] == 1.0
    assert consistency.summary(np.array([0.01, 9.0]), 2)["fraction_inside"] == 0.0
    assert consistency.summary(np.array([np.nan, np.nan]), 1) == {"n": 0, "invalid": 2}
    assert consistency.summary(np.array([]), 1) == {"n": 0, "invalid": 0}
    empty = consistency.nees(np.zeros((0, 3)), np.zeros((0, 3, 3)))
    assert empty.shape == (0,)


def test_chi2_average_interval():
    lo, hi = stats.chi2_average_interval(100, 3)
    assert lo == pytest.approx(sps.chi2.ppf(0.025, 300) / 100)
    assert hi == pytest.approx(sps.chi2.ppf(0.975, 300) / 100)
    assert stats.chi2_average_interval(1, 2) == pytest.approx(list(sps.chi2.ppf([0.025, 0.975], 2)))


def test_effective_sample_size_of_ar1():
    rng = np.random.default_rng(3)
    phi, N = 0.9, 20000
    x = np.zeros(N)
    for k in range(1, N):
        x[k] = phi * x[k - 1] + rng.normal()
    # N (1 - phi) / (1 + phi) for an AR(1); the truncated sum estimates it to ~20%.
    assert stats.effective_sample_size(x) == pytest.approx(N * (1 - phi) / (1 + phi), rel=0.25)


def test_rate_acceptance_matches_the_binomial_test():
    lo, hi = stats.rate_acceptance(0.02, 1000, 0.01)
    for k in range(0, 60):
        accepted = lo <= k / 1000 <= hi
        assert accepted == (sps.binomtest(k, 1000, 0.02).pvalue > 0.01 * (1 - 1e-6)), k


def test_tum_format_and_rmse(tmp_path):
    rng = np.random.default_rng(5)
    t = np.arange(1, 101) * 0.1 + 0.000001  # us-resolution timestamps
    p_true = rng.normal(size=(100, 3)) * 10
    err = rng.normal(size=(100, 3)) * 0.2
    att = np.column_stack([np.zeros(100), np.zeros(100), rng.uniform(-3, 3, 100)])
    tum.write(tmp_path / "truth.tum", t, p_true, att)
    tum.write(tmp_path / "est.tum", t, p_true + err, att)
    for line in (tmp_path / "est.tum").read_text().splitlines():
        fields = line.split()
        assert len(fields) == 8
        assert len(fields[0].split(".")[1]) == 6
    ts, p, q = tum.read(tmp_path / "est.tum")
    assert np.allclose(ts, t) and np.allclose(p, p_true + err, atol=1e-9)
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0)
    rmse = stats.error_statistics(err)["rmse"]
    assert tum.ape_translation_rmse(tmp_path / "truth.tum", tmp_path / "est.tum") == pytest.approx(rmse, abs=1e-8)
    if shutil.which("evo_ape"):
        out = subprocess.run(["evo_ape", "tum", str(tmp_path / "truth.tum"), str(tmp_path / "est.tum")],
                             capture_output=True, text=True, check=True).stdout
        evo_rmse = float(next(l for l in out.splitlines() if l.strip().startswith("rmse")).split()[1])
        assert evo_rmse == pytest.approx(rmse, abs=1e-6)


def test_crlb_static_vehicle_with_ranges_has_the_closed_form():
    """No process noise, a vehicle at rest and a velocity prior of (numerically) zero:
    the position information is the prior's plus N sum_k u_k u_k' / sigma_r^2 with u_k
    the unit vector from beacon k - the bound is its inverse."""
    t = np.arange(0, 10.001, 0.01)
    p = np.array([10.0, 20.0, 30.0])
    tr = _truth(t, np.tile(p, (len(t), 1)), np.full(len(t), 0.7))
    beacons = [np.array([0.0, 0.0, 0.0]), np.array([50.0, 0.0, 10.0]), np.array([0.0, 60.0, 5.0])]
    sigma_r, s0, N = 0.1, 2.0, 50
    meas = []
    for k, b in enumerate(beacons):
        meas += [(0.1 * (i + 1) + 0.01 * k, "range", np.array([[sigma_r ** 2]]), b) for i in range(N)]
    P0 = np.diag([s0 ** 2] * 3 + [1e-14] * 3)
    P = crlb.bound(tr, meas, np.array([9.0]), accel_psd=0.0, P0=P0, t0=0.0)
    J = np.eye(3) / s0 ** 2
    for b in beacons:
        u = (p - b) / np.linalg.norm(p - b)
        J += N * np.outer(u, u) / sigma_r ** 2
    assert np.allclose(P[0, :3, :3], np.linalg.inv(J), rtol=1e-6, atol=1e-12)


def test_crlb_depth_only_variance_and_process_noise_growth():
    t = np.arange(0, 20.001, 0.01)
    tr = _truth(t, np.zeros((len(t), 3)), np.zeros(len(t)))
    sd, s0, N = 0.2, 1.0, 100
    meas = [(0.02 * (i + 1), "depth", np.array([[sd ** 2]]), None) for i in range(N)]
    P0 = np.diag([s0 ** 2] * 3 + [1e-14] * 3)
    P = crlb.bound(tr, meas, np.array([0.02 * N, 10.0]), accel_psd=0.0, P0=P0, t0=0.0)
    assert P[0, 2, 2] == pytest.approx(1.0 / (1.0 / s0 ** 2 + N / sd ** 2), rel=1e-9)
    assert P[0, 0, 0] == pytest.approx(s0 ** 2)  # depth says nothing about north
    # With white acceleration q, the position variance of an unobserved axis grows
    # by q dt^3 / 3 over dt when the velocity starts known.
    q = 0.05
    P = crlb.bound(tr, [], np.array([0.0, 10.0]), accel_psd=q, P0=np.diag([0.0] * 3 + [0.0] * 3), t0=0.0)
    assert P[1, 0, 0] == pytest.approx(q ** 2 * 10.0 ** 3 / 3, rel=1e-9)
    assert P[1, 3, 3] == pytest.approx(q ** 2 * 10.0, rel=1e-9)


def test_the_turn_noise_of_the_running_section_is_k_per_body_axis():
    """process.turn_noise: a scalar is the same k on every axis, a list is k per axis, and a
    section without it has none."""
    from kfloc_py.sensors import design
    assert np.array_equal(design.estimator_turn_noise({"estimator": {"process": {"turn_noise": 0.1}}}),
                          [0.1, 0.1, 0.1])
    per_axis = {"estimator": {"process": {"turn_noise": [0.2, 0.15, 0.05]}}}
    assert np.array_equal(design.estimator_turn_noise(per_axis), [0.2, 0.15, 0.05])
    assert np.array_equal(design.estimator_turn_noise({"estimator": {"process": {}}}), np.zeros(3))


def test_crlb_turn_term_is_the_white_acceleration_of_sa_plus_k2_perpendicular_to_the_rate():
    """The estimator's turn term (process.turn_noise k): with a constant body rate w the
    bound equals the one with Sa + k^2 (|w|^2 I - w w') and no turn term; at w = 0 it adds
    nothing."""
    t = np.arange(0, 10.001, 0.01)
    tr = _truth(t, np.zeros((len(t), 3)), np.zeros(len(t)))
    P0 = np.zeros((6, 6))
    sa, k = 1e-4, 0.1
    still = crlb.bound(tr, [], np.array([10.0]), accel_psd=np.eye(3) * sa, P0=P0, t0=0.0, turn_psd=k ** 2)
    plain = crlb.bound(tr, [], np.array([10.0]), accel_psd=np.eye(3) * sa, P0=P0, t0=0.0)
    assert np.allclose(still, plain, rtol=1e-12, atol=0)
    w = np.array([0.01, -0.02, 0.1])
    tr.angular_rate[:] = w
    got = crlb.bound(tr, [], np.array([10.0]), accel_psd=np.eye(3) * sa, P0=P0, t0=0.0, turn_psd=k ** 2)
    Sa = np.eye(3) * sa + k ** 2 * (w @ w * np.eye(3) - np.outer(w, w))
    want = crlb.bound(tr, [], np.array([10.0]), accel_psd=Sa, P0=P0, t0=0.0)
    assert np.allclose(got, want, rtol=1e-10, atol=1e-15)
    assert got[0, 3, 3] == pytest.approx(Sa[0, 0] * 10.0, rel=1e-9)
    # k per body axis: turn_psd k k' scales the term to K (|w|^2 I - w w') K, K = diag(k)
    kv = np.array([0.2, 0.15, 0.05])
    got = crlb.bound(tr, [], np.array([10.0]), accel_psd=np.eye(3) * sa, P0=P0, t0=0.0,
                     turn_psd=np.outer(kv, kv))
    K = np.diag(kv)
    Sa = np.eye(3) * sa + K @ (w @ w * np.eye(3) - np.outer(w, w)) @ K
    want = crlb.bound(tr, [], np.array([10.0]), accel_psd=Sa, P0=P0, t0=0.0)
    assert np.allclose(got, want, rtol=1e-10, atol=1e-15)
    assert got[0, 5, 5] == pytest.approx(Sa[2, 2] * 10.0, rel=1e-9)


def test_crlb_relative_sigma_adds_the_range_proportional_variance():
    """A static vehicle 80 m from one beacon: the designed range variance is
    sigma0^2 + (k r)^2 (the datasheet's 15 mm + 0.1 % of the slant range), so N ranges give
    along the line of sight 1 / (1 / s0^2 + N / (sigma0^2 + (k r)^2))."""
    t = np.arange(0, 10.001, 0.01)
    p = np.array([80.0, 0.0, 0.0])
    tr = _truth(t, np.tile(p, (len(t), 1)), np.zeros(len(t)))
    s0, sigma0, k, N = 2.0, 0.015, 0.001, 50
    meas = [crlb.Measurement(0.1 * (i + 1), "range", np.array([[sigma0 ** 2]]), np.zeros(3), k, "range1")
            for i in range(N)]
    P = crlb.bound(tr, meas, np.array([9.0]), accel_psd=0.0, P0=np.diag([s0 ** 2] * 3 + [1e-14] * 3), t0=0.0)
    var = sigma0 ** 2 + (k * 80.0) ** 2
    assert P[0, 0, 0] == pytest.approx(1.0 / (1.0 / s0 ** 2 + N / var), rel=1e-9)


def test_crlb_depth_bias_state_limits_what_depth_samples_give():
    """z = d + b + w with b a Gauss-Markov bias of correlation time far beyond the run (a
    random constant of sd sb): N samples cannot average b away; the bound on d is the (d, d)
    element of inv(diag(1/s0^2, 1/sb^2) + N/sd^2 [[1, 1], [1, 1]])."""
    t = np.arange(0, 20.001, 0.01)
    tr = _truth(t, np.zeros((len(t), 3)), np.zeros(len(t)))
    sd, s0, sb, N = 0.01, 1.0, 0.03, 200
    meas = [crlb.Measurement(0.02 * (i + 1), "depth", np.array([[sd ** 2]]), None, 0.0, "depth")
            for i in range(N)]
    bias = [crlb.BiasState(sb, 1e12, sensors=("depth",))]
    P = crlb.bound(tr, meas, np.array([0.02 * N]), accel_psd=0.0, P0=np.diag([s0 ** 2] * 3 + [1e-14] * 3),
                   t0=0.0, biases=bias)
    J = np.diag([1 / s0 ** 2, 1 / sb ** 2]) + N / sd ** 2 * np.ones((2, 2))
    assert P[0, 2, 2] == pytest.approx(np.linalg.inv(J)[0, 0], rel=1e-6)
    assert P[0, 2, 2] > sb ** 2 * 0.99 * s0 ** 2 / (s0 ** 2 + sb ** 2)   # about sb^2: the bias stays


def test_crlb_attitude_bias_moves_the_vehicle_sideways():
    """Heading north at 1 m/s with a heading bias of sd se (a random constant) and nothing
    measured: the vehicle's east position is off by e * v * T, so its variance grows by
    (se v T)^2 (the bound's G = -dR/dyaw v couples the bias into the position)."""
    t = np.arange(0, 10.001, 0.01)
    pos = np.column_stack([t, np.zeros_like(t), np.zeros_like(t)])
    tr = _truth(t, pos, np.zeros(len(t)))
    tr.velocity_body[:, 0] = 1.0
    se, T = 0.0174533, 10.0
    bias = [crlb.BiasState(se, 1e12, attitude_axis=2)]
    P = crlb.bound(tr, [], np.array([0.0, T]), accel_psd=0.0, P0=np.zeros((6, 6)), t0=0.0, biases=bias)
    assert P[0, 1, 1] == pytest.approx(0.0, abs=1e-18)
    assert P[1, 1, 1] == pytest.approx((se * 1.0 * T) ** 2, rel=1e-6)
    assert P[1, 0, 0] == pytest.approx(0.0, abs=1e-12)   # along the track: no effect


def test_position_nees_of_a_planar_estimator_uses_the_xy_block():
    """The indoor estimator publishes z variance 0 (z = 0 is known): the NEES is then taken
    over x-y with 2 dof instead of being NaN; a 3-D covariance keeps 3 dof."""
    from kfloc_py.evaluation import consistency
    rng = np.random.default_rng(4)
    n = 4000
    cov = np.zeros((n, 3, 3))
    cov[:, 0, 0], cov[:, 1, 1], cov[:, 0, 1], cov[:, 1, 0] = 0.04, 0.01, 0.006, 0.006
    err = np.zeros((n, 3))
    err[:, :2] = rng.multivariate_normal([0, 0], cov[0, :2, :2], size=n)
    values, dof = consistency.position_nees(err, cov)
    assert dof == 2 and np.all(np.isfinite(values))
    # mean of chi2(2) over n samples: sd 2/sqrt(n); 4 sd tolerance
    assert abs(values.mean() - 2.0) < 4 * 2.0 / np.sqrt(n)
    cov[:, 2, 2] = 0.09
    err[:, 2] = rng.normal(0, 0.3, size=n)
    values, dof = consistency.position_nees(err, cov)
    assert dof == 3 and abs(values.mean() - 3.0) < 4 * np.sqrt(6.0 / n)


def test_scan_outliers_are_judged_per_observation(tmp_path):
    """An LRF scan's SIM_NOISE flags the whole scan when one observation is false; gating is
    judged per observation, matched by the measured value (innovations.injected)."""
    import kfloc
    from kfloc_py.evaluation import innovations

    def noise(utime, clean, measured):
        m = kfloc.sensor_noise_t()
        m.utime, m.sensor, m.n = utime, "lrf", len(clean)
        m.clean, m.measured = clean, measured
        m.error = m.gaussian = m.correlated = m.bias = [0.0] * len(clean)
        m.outlier = bool(np.any(np.isnan(clean)))
        return m

    nan = float("nan")
    scans = [noise(100, [5.0, 0.1, nan, nan, 7.0, -0.2], [5.01, 0.11, 3.3, 0.5, 7.02, -0.21]),
             noise(200, [6.0, 0.3], [6.02, 0.29])]

    import lcm
    from kfloc_py.logs import reader
    out = lcm.EventLog(str(tmp_path / "scans.lcmlog"), "w", overwrite=True)
    for m in scans:
        out.write_event(m.utime, "SIM_NOISE_LRF", m.encode())
    out.close()
    log = reader.read_log(tmp_path / "scans.lcmlog")

    s = innovations.SensorInnovations("lrf")
    for u, z, fused in [(100, (5.01, 0.11), True), (100, (3.3, 0.5), False), (100, (7.02, -0.21), True),
                        (200, (6.02, 0.29), False), (300, (1.0, 0.0), True), (100, (9.9, 0.0), True)]:
        s.utime.append(u), s.nz.append(2), s.measurement.append(z), s.fused.append(fused)
    known, outl, count = innovations.injected(log, s)
    assert known.tolist() == [True, True, True, True, False, False]  # no scan / no match
    assert outl.tolist() == [False, True, False, False, False, False]
    assert count == 1  # one false detection in the log
    # An old log without the measured value: nothing can be matched inside a scan.
    s.measurement = [()] * len(s.utime)
    known, _, _ = innovations.injected(log, s)
    assert known.tolist() == [False, False, False, True, False, False]


def test_crlb_a_drawn_dvl_unit_is_a_random_constant_the_velocity_cannot_average_away():
    """z = (1 + s) v + b + w per DVL axis with b ~ N(0, sb^2) and s ~ N(0, ss^2) drawn once
    per run (bias.constant_sigma, scale_factor_sigma): at a constant forward speed V only
    (b_u + s V) shows on u, so N samples leave the bound on u at the (u, u) element of
    inv(diag(1/s0^2, 1/sb^2, 1/ss^2) + N/sd^2 h h'), h = [1, 1, V]; at rest s does nothing."""
    from kfloc_py.sensors import design
    d = design.parse_sensor("dvl", {"period": 0.2, "noise": {"sigma": 0.01},
                                    "bias": {"constant_sigma": [0.002, 0.0, 0.0]},
                                    "scale_factor_sigma": 0.003}, {})
    biases = crlb.bias_states({"dvl": d}, {"dvl"})
    assert sorted((b.source, b.scale, b.channel) for b in biases) == [("scale", True, 0), ("unit", False, 0)]
    assert all(b.tau == crlb.UNIT_TAU for b in biases)
    t = np.arange(0, 20.001, 0.01)
    V, sd, s0, N = 1.5, 0.01, 1.0, 100
    pos = np.column_stack([V * t, np.zeros_like(t), np.zeros_like(t)])
    tr = _truth(t, pos, np.zeros(len(t)))
    tr.velocity_body[:, 0] = V
    meas = [crlb.Measurement(0.2 * (i + 1), "dvl", np.eye(3) * sd ** 2, None, 0.0, "dvl") for i in range(N)]
    P0 = np.diag([1e-14] * 3 + [s0 ** 2] * 3)
    P = crlb.bound(tr, meas, np.array([0.2 * N]), accel_psd=0.0, P0=P0, t0=0.0, biases=biases)
    h = np.array([1.0, 1.0, V])
    J = np.diag([1 / s0 ** 2, 1 / 0.002 ** 2, 1 / 0.003 ** 2]) + N / sd ** 2 * np.outer(h, h)
    assert P[0, 3, 3] == pytest.approx(np.linalg.inv(J)[0, 0], rel=1e-6)
    assert P[0, 4, 4] == pytest.approx(1.0 / (1 / s0 ** 2 + N / sd ** 2), rel=1e-6)  # v: no unit error
    still = _truth(t, np.zeros((len(t), 3)), np.zeros(len(t)))
    P = crlb.bound(still, meas, np.array([0.2 * N]), accel_psd=0.0, P0=P0, t0=0.0, biases=biases)
    J = np.diag([1 / s0 ** 2, 1 / 0.002 ** 2]) + N / sd ** 2 * np.ones((2, 2))
    assert P[0, 3, 3] == pytest.approx(np.linalg.inv(J)[0, 0], rel=1e-6)
