"""Synthetic lcm-logs with known parameters, for testing the log tools.

An independent, deliberately simple re-implementation of the sensor-generation
recipe (Tables 2.3, 2.6-2.9) in numpy: if `verify-sensors` passes on these logs and
fails when one parameter is wrong, the checks measure what they claim. Estimates
with a known error model test the evaluation the same way.

The log is written like a batch log: event timestamp = simulated publication time.
It knows the sensors by itself and does not use kfloc_py.sensors (kinds, channel names):
a test log must not be written by the code it tests.
"""
from __future__ import annotations

import lcm
import numpy as np
import yaml

import kfloc

from .truth import rotation_body_to_world


def lawnmower_truth(duration: float, dt: float = 0.01, speed: float = 1.0):
    """A vehicle at `speed` m/s on a slow circle (radius 30 m) with a depth oscillation:
    returns t, position, attitude, velocity_world, velocity_body, angular_rate."""
    t = np.arange(0.0, duration + 1e-9, dt)
    omega = speed / 30.0
    yaw = omega * t
    pos = np.column_stack([30 * np.sin(yaw), 30 * (1 - np.cos(yaw)), 10 + 2 * np.sin(0.05 * t)])
    vw = np.column_stack([speed * np.cos(yaw), speed * np.sin(yaw), 0.1 * np.cos(0.05 * t)])
    att = np.column_stack([np.zeros_like(t), np.zeros_like(t), np.angle(np.exp(1j * yaw))])
    R = rotation_body_to_world(att)
    vb = np.einsum("nji,nj->ni", R, vw)  # R^T v_world
    rate = np.column_stack([np.zeros_like(t), np.zeros_like(t), np.full_like(t, omega)])
    return t, pos, att, vw, vb, rate


def default_sensors() -> dict:
    """The thesis' simulated setting (Tables 2.4 and 3.6) plus the extra effects, in the
    resolved scenario's `sensors:` schema (drivers' to_yaml, docs/sensors.md)."""
    rng = lambda: {"channels": ["range"], "period": 0.1, "jitter_sigma": 0.002, "latency": 0.0,
                   "time_of_flight": True, "noise": {"covariance": [[0.01]], "relative_sigma": 0.0},
                   "correlated": {"sigma": [0.05], "t_gap": 1.0, "shared": False, "group": "range"},
                   "outliers": {"probability": 0.02, "distribution": "uniform", "low": 2.0, "high": 10.0},
                   "bias": {"constant": [0.0], "gauss_markov_sigma": [0.0], "gauss_markov_tau": 300.0},
                   "scale_factor": 0.0, "resolution": [0.0], "dropout_probability": 0.01}
    return {
        "dvl": {"channels": ["u", "v", "w"], "period": 0.2, "jitter_sigma": 0.002, "latency": 0.05,
                "noise": {"covariance": [[0.01, 0.002, 0.0], [0.002, 0.01, 0.0], [0.0, 0.0, 0.01]]},
                "outliers": {"probability": 0.01, "distribution": "uniform", "low": 0.5, "high": 2.0},
                "scale_factor": 0.003, "resolution": [0.001, 0.001, 0.001], "dropout_probability": 0.02},
        "depth": {"channels": ["depth"], "period": 0.02, "jitter_sigma": 0.0005, "latency": 0.01,
                  "noise": {"covariance": [[0.04]]},
                  "outliers": {"probability": 0.01, "distribution": "uniform", "low": 1.0, "high": 3.0},
                  "bias": {"constant": [0.05]}},
        "range1": rng(), "range2": rng(), "range3": rng(), "range4": rng(),
    }


SOUND_SPEED = 1500.0
BEACONS = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 100.0, 0.0], [100.0, 100.0, 20.0]]


def _encode_truth(i, t, pos, att, vw, vb, rate):
    m = kfloc.truth_t()
    m.utime, m.seq, m.vehicle = int(round(t * 1e6)), i, "underwater"
    m.position, m.attitude = list(pos), list(att)
    m.velocity_world, m.velocity_body, m.angular_rate = list(vw), list(vb), list(rate)
    return m


class _Writer:
    """Collects (timestamp, channel, message) and writes them in timestamp order."""

    def __init__(self):
        self.events = []

    def add(self, ts_us, channel, msg):
        self.events.append((int(ts_us), len(self.events), channel, msg.encode()))

    def write(self, path):
        log = lcm.EventLog(str(path), "w", overwrite=True)
        for ts, _, ch, data in sorted(self.events):
            log.write_event(ts, ch, data)
        log.close()


def _sensor_samples(name, spec, truth, rng, duration):
    """Sample instants, clean values and the injected noise parts for one sensor."""
    t_truth, pos, att, vw, vb, rate = truth
    period, jit = spec["period"], spec.get("jitter_sigma", 0.0)
    times, t = [], period
    while t < duration - period:
        times.append(t)
        t += period + rng.normal(0.0, jit) if jit > 0 else period
    times = np.round(np.array(times) * 1e6) / 1e6  # utime is integer us
    interp = lambda y: np.column_stack([np.interp(times, t_truth, y[:, i]) for i in range(y.shape[1])])
    if name.startswith("range"):
        b = np.array(BEACONS[int(name[5:]) - 1])
        clean = np.linalg.norm(interp(pos) - b, axis=1)[:, None]
    elif name == "depth":
        clean = interp(pos)[:, 2:3]
    elif name == "dvl":
        clean = interp(vb)
    else:
        raise ValueError(name)
    n, N = clean.shape[1], len(times)
    cov = np.asarray(spec["noise"]["covariance"], dtype=float)
    gauss = rng.standard_normal((N, n)) @ np.linalg.cholesky(cov).T
    corr = np.zeros((N, n))
    cs = spec.get("correlated", {})
    sig_c = np.asarray(cs.get("sigma", [0.0] * n), dtype=float)
    if (sig_c > 0).any():
        epoch, unit = 0, rng.standard_normal(n)
        for k, ts in enumerate(times):
            while ts > (epoch + 1) * cs["t_gap"]:  # Table 2.8, epochs at multiples of t_gap
                epoch += 1
                unit = rng.standard_normal(n)
            corr[k] = sig_c * unit
    bias = np.tile(np.asarray(spec.get("bias", {}).get("constant", [0.0] * n), dtype=float), (N, 1))
    o = spec.get("outliers", {})
    outlier = rng.uniform(size=N) < o.get("probability", 0.0)
    offs = rng.uniform(o.get("low", 0.0), o.get("high", 0.0), (N, n)) * rng.choice([-1, 1], (N, n))
    measured = (1 + spec.get("scale_factor", 0.0)) * clean + bias + gauss + corr + np.where(outlier[:, None], offs, 0)
    res = np.asarray(spec.get("resolution", [0.0] * n), dtype=float)
    measured = np.where(res > 0, np.round(measured / np.where(res > 0, res, 1)) * res, measured)
    error = measured - clean
    keep = rng.uniform(size=N) >= spec.get("dropout_probability", 0.0)
    latency = np.full(N, float(spec.get("latency", 0.0)))
    if spec.get("time_of_flight"):
        latency += clean[:, 0] / SOUND_SPEED
    return dict(times=times, clean=clean, measured=measured, gauss=gauss, corr=corr, bias=bias, error=error,
                outlier=outlier, keep=keep, latency=latency)


def _measurement(name, utime, seq, value, k):
    if name.startswith("range"):
        m = kfloc.range_t()
        m.beacon_id, m.range = k, float(value[0])
    elif name == "depth":
        m = kfloc.depth_t()
        m.depth = float(value[0])
    else:
        m = kfloc.dvl_t()
        m.velocity, m.bottom_lock = [float(v) for v in value], True
    m.utime, m.seq = utime, seq
    return m


def write_sensor_log(path, duration=120.0, seed=1, sensors=None, designed=None, extra=None):
    """Writes truth, SIM_SCENARIO and every sensor with its SIM_NOISE annotation.
    `sensors` is what the generator uses; `designed` what SIM_SCENARIO claims (default
    the same) - a mismatch is how a test makes the verification fail. `extra(writer,
    truth, samples)` may add more channels. Returns the truth tuple."""
    rng = np.random.default_rng(seed)
    sensors = sensors or default_sensors()
    designed = designed or sensors
    truth = lawnmower_truth(duration)
    w = _Writer()
    sc = kfloc.scenario_t()
    sc.utime, sc.name, sc.path, sc.seed = 0, "synthetic", "synthetic.yaml", seed
    sc.resolved_yaml = yaml.safe_dump({
        "scenario": {"name": "synthetic", "seed": seed, "duration": duration, "truth_step": 0.01},
        "sound_speed": SOUND_SPEED,
        "beacons": [{"id": i + 1, "position": b} for i, b in enumerate(BEACONS)],
        "sensors": dict({"preset": "none", "resolved_from": "synthetic", "outliers": True, "correlated": True},
                        **designed),
        "estimator": {"model": "underwater", "process": {"acceleration_noise": [0.05, 0.05, 0.05]}}})
    w.add(0, "SIM_SCENARIO", sc)
    for i, row in enumerate(zip(*truth)):
        m = _encode_truth(i, *row)
        w.add(m.utime, "SIM_TRUTH", m)
    samples = {}
    for name, spec in sensors.items():
        s = samples[name] = _sensor_samples(name, spec, truth, rng, duration)
        k = int(name[5:]) if name.startswith("range") else 0
        for seq in range(len(s["times"])):
            utime = int(round(s["times"][seq] * 1e6))
            measured = s["measured"][seq]
            pub = utime + int(round(s["latency"][seq] * 1e6))
            nm = kfloc.sensor_noise_t()
            if not s["keep"][seq]:  # a designed dropout: annotated, not published
                nm.utime, nm.seq, nm.sensor, nm.n = utime, seq, name, 0
                nm.status = kfloc.sensor_noise_t.STATUS_DROPOUT
                w.add(pub, "SIM_NOISE_" + name.upper(), nm)
                continue
            nm.utime, nm.seq, nm.sensor, nm.latency, nm.n = utime, seq, name, (pub - utime) * 1e-6, len(measured)
            nm.clean, nm.measured = list(s["clean"][seq]), list(measured)
            nm.error = list(measured - s["clean"][seq])
            nm.gaussian, nm.correlated, nm.bias = list(s["gauss"][seq]), list(s["corr"][seq]), list(s["bias"][seq])
            nm.outlier = bool(s["outlier"][seq])
            w.add(pub, "SENSOR_" + name.upper(), _measurement(name, utime, seq, measured, k))
            w.add(pub, "SIM_NOISE_" + name.upper(), nm)
    if extra is not None:
        extra(w, truth, samples)
    w.write(path)
    return truth


def estimator_channels(name="ekf", algorithm="ekf", sigma=(0.1, 0.2, 0.3), offset=(0.0, 0.0, 0.0),
                       rate=10.0, seed=7, cov_scale=1.0, innovations_of=("range1",), gate=9.0,
                       model="underwater", extra_states=()):
    """An `extra` for write_sensor_log: EST_<name> at `rate` Hz whose position error is
    offset + N(0, diag(sigma^2)) and whose reported covariance is cov_scale times the
    true one (cov_scale 1: consistent, NEES ~ chi2); body velocity with the same
    model (sd 0.05); and INNOV_<name> for the listed sensors at their sample times with
    a unit-variance innovation (NIS ~ chi2(1)) that is fused when NIS < gate and the
    sample is no injected outlier (outliers get a large innovation). `extra_states`: names
    of further states without a truth counterpart (as the underwater sensor errors), value 0,
    variance 0.01, correlated with the body velocity."""
    def extra(w, truth, samples):
        rng = np.random.default_rng(seed)
        t_truth, pos, att, vw, vb, rate_ = truth
        step = int(round(1.0 / (rate * 0.01)))
        sig = np.asarray(sigma, dtype=float)
        sv = 0.05
        P = np.diag(np.concatenate([sig ** 2, np.full(3, sv ** 2)])) * cov_scale
        if extra_states:
            ne = len(extra_states)
            full = np.zeros((6 + ne, 6 + ne))
            full[:6, :6] = P
            full[6:, 6:] = np.eye(ne) * 0.01
            full[3, 6:] = full[6:, 3] = 0.5 * np.sqrt(P[3, 3] * 0.01)  # rho 0.5 with u
            P = full
        for k, i in enumerate(range(step, len(t_truth), step)):
            m = kfloc.estimate_t()
            m.utime, m.seq, m.filter, m.algorithm, m.model = int(round(t_truth[i] * 1e6)), k, name, algorithm, model
            m.after_update = True
            p = pos[i] + np.asarray(offset) + rng.normal(0, 1, 3) * sig
            v = vb[i] + rng.normal(0, sv, 3)
            m.position = list(p)
            m.position_covariance = P[:3, :3].tolist()
            m.frame, m.attitude = "ned", list(att[i])  # the AHRS input: the truth here
            m.state_names = ["n", "e", "d", "u", "v", "w"] + list(extra_states)
            m.n = len(m.state_names)
            m.state = list(np.concatenate([p, v, np.zeros(len(extra_states))]))
            m.covariance = P.tolist()
            w.add(m.utime + 2000, "EST_" + name, m)
        for sensor in innovations_of:
            s = samples[sensor]
            for seq in np.flatnonzero(s["keep"]):
                m = kfloc.innovation_t()
                m.utime, m.filter, m.sensor, m.nz = int(round(s["times"][seq] * 1e6)), name, sensor, 1
                y = rng.normal(0, 1) if not s["outlier"][seq] else 20.0
                m.innovation, m.innovation_covariance = [y * 0.1], [[0.01]]
                m.measurement = [float(np.ravel(s["measured"][seq])[0])]
                m.nis, m.gate = y * y, gate
                m.fused = bool(m.nis < gate)
                w.add(m.utime + 1000, "INNOV_" + name, m)
    return extra


def combine_extras(*extras):
    def extra(w, truth, samples):
        for e in extras:
            e(w, truth, samples)
    return extra
