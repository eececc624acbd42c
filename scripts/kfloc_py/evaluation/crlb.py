"""Posterior Cramer-Rao lower bound of the underwater localization problem along the
true trajectory of a log (Tichavsky, Muravchik, Nehorai, "Posterior Cramer-Rao
bounds for discrete-time nonlinear filtering", IEEE TSP 46(5), 1998).

Model (the Gaussian, outlier-free reading of the scenario):
  state x = [n, e, d, u, v, w]: NED position and body-frame velocity;
  process  p_dot = R(att) v_b, v_b_dot = a, a white with spectral density Sa (3x3, body
           axes, the estimator's `process.acceleration_noise`),
           attitude from truth, its designed errors charged through the bias states below;
  measurements at the log's own measurement instants, noise = the designed white
           Gaussian covariance plus its part proportional to the true value (the
           preset's `relative_sigma`: variance (k |clean|)^2, |clean| the true range or
           speed, docs/sensors.md); the correlated (t_gap) and outlier terms only add
           noise, so leaving them out keeps the bound a lower bound:
    range_k = |p - B_k|       H = [(p - B_k)' / |p - B_k|, 0]
    depth   = d               H = [0 0 1 0 0 0]
    dvl     = v_b             H = [0 I]
    usbl    = (|D|, atan2(D_e, D_n), atan2(D_d, |D_ne|)), D = p - T (T the transceiver):
              the slant range, azimuth and elevation the USBL measures, with its designed
              noise on them; H = [dr/dp; daz/dp; del/dp, 0]
  the designed Gauss-Markov biases (`bias.gauss_markov_sigma`/`_tau`, exact first-order
  processes in the drivers) as states appended to x: a measurement bias adds to its
  sensor's channel (H column 1), and the AHRS's attitude bias e (reading - truth) moves
  the vehicle, p_dot = R(att - e) v_b ~ R v_b - sum_i e_i D_i v_b, D_i = dR/d(angle i) at
  the truth; each b_k+1 = phi b_k + w, phi = exp(-dt / tau), Var w = sigma^2 (1 - phi^2),
  starting at its stationary variance sigma^2.
  (sensors/kinds.py marks these kinds `crlb_measurement`; the indoor sensors are not in
  the model, and a sensor of no known kind is an error, not silently left out).

For additive Gaussian noise and a process linear in the state (it is, once the
attitude is known) Tichavsky's recursion J_{k+1} = D22 - D21 (J_k + D11)^-1 D12
reduces to J_{k+1} = (Q_k + F_k J_k^-1 F_k')^-1 + E[H' R^-1 H], with the
expectation over the state's prior evaluated, as usual for the bound along one
trajectory, at the true state. In covariance form that is a Kalman filter's
covariance recursion linearized at the truth, which is what is computed here
(Joseph form for the update, for symmetry and positivity).

Discretization over dt with rotation R held over the step:
  F = [[I, R dt, G dt], [0, I, 0], [0, 0, Phi]],  G = -[D_i v_b] on the attitude biases,
  Q = [[R Sa R' dt^3/3, R Sa dt^2/2, 0], [Sa R' dt^2/2, Sa dt, 0], [0, 0, Q_b]]
  (the vehicle block as the estimator's model).
"""
from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from ..logs.truth import Truth, rotation_body_to_world
from ..sensors import kinds


class Measurement(NamedTuple):
    t: float
    kind: str
    R: np.ndarray
    beacon: np.ndarray | None
    relative_sigma: float = 0.0   # + (k |true value|)^2 on the variance
    sensor: str | None = None     # its name: which bias states add to it


@dataclasses.dataclass(frozen=True)
class BiasState:
    """A time-correlated error of the design, one state of the bound."""
    sigma: float
    tau: float
    sensors: tuple = ()           # adds to these sensors' measurement channel ...
    channel: int = 0
    attitude_axis: int | None = None  # ... or is the AHRS's error of roll/pitch/yaw
    source: str = "bias"          # "bias" (Gauss-Markov), "correlated" (t_gap term), "unit"
                                  # (a constant bias drawn per run) or "scale" (the drawn
                                  # scale factor s: adds s x the true value on every channel
                                  # of its sensors instead of s on `channel`)

    @property
    def scale(self) -> bool:
        return self.source == "scale"


# The correlation time of a unit's drawn constant: a random constant over any run (phi = 1 to
# 1e-14), finite so that the JSON holds a number.
UNIT_TAU = 1e12


def bias_states(designs: dict, sensors, correlated: bool = True) -> list:
    """The time-correlated errors of the designs that the bound models, for the sensors in
    `sensors` (the bound's measurements) and the AHRS's attitude:
      - every Gauss-Markov bias (`bias.gauss_markov_sigma`, `_tau`): the drivers' process
        exactly;
      - with `correlated`, every t_gap term (`correlated.sigma`, `t_gap`) as the Gauss-Markov
        process with the same variance and the same integral of its autocorrelation,
        tau = t_gap / 2 (the estimator's model of it, docs/models.md); a shared group is one
        state that adds to every sensor of the group;
      - the unit's drawn constants (`bias.constant_sigma`, `scale_factor_sigma`: one draw
        per run, docs/sensors.md "Unit draws") as random constants, sd the draw's, no
        process noise (a scale factor only for the bound's measurements: the AHRS's would
        scale the attitude, which the bound takes from the truth).
    Left out, each would leave the bound lower (more optimistic) than the problem is."""
    out = []
    groups = {}
    for name, d in sorted(designs.items()):
        kind = kinds.find_kind(name)
        is_ahrs = kind is not None and kind.name == "ahrs"
        if not is_ahrs and name not in sensors:
            continue
        terms = []
        if d.bias_gm_sigma is not None and d.bias_gm_tau > 0:
            terms += [(c, float(sg), d.bias_gm_tau, "bias", None)
                      for c, sg in enumerate(np.asarray(d.bias_gm_sigma, dtype=float))]
        if correlated and d.correlated_sigma is not None and d.t_gap > 0:
            terms += [(c, float(sg), d.t_gap / 2, "correlated", d.shared)
                      for c, sg in enumerate(np.asarray(d.correlated_sigma, dtype=float))]
        if d.bias_constant_sigma is not None:
            terms += [(c, float(sg), UNIT_TAU, "unit", None)
                      for c, sg in enumerate(np.asarray(d.bias_constant_sigma, dtype=float))]
        if d.scale_factor_sigma > 0 and name in sensors:
            out.append(BiasState(d.scale_factor_sigma, UNIT_TAU, sensors=(name,), source="scale"))
        for c, sigma, tau, source, group in terms:
            if not sigma > 0:
                continue
            if is_ahrs:
                if c < 3:
                    out.append(BiasState(sigma, tau, attitude_axis=c, source=source))
            elif group is not None:
                key = (group, c)
                if key in groups:
                    i = groups[key]
                    out[i] = dataclasses.replace(out[i], sensors=out[i].sensors + (name,))
                else:
                    groups[key] = len(out)
                    out.append(BiasState(sigma, tau, sensors=(name,), channel=c, source=source))
            else:
                out.append(BiasState(sigma, tau, sensors=(name,), channel=c, source=source))
    return out


def _rotation_derivatives(attitude: np.ndarray) -> np.ndarray:
    """(K, 3, 3, 3): dR_nb / d(roll, pitch, yaw) at each attitude (ZYX, as truth.py)."""
    r, p, y = attitude[:, 0], attitude[:, 1], attitude[:, 2]
    z, o = np.zeros_like(r), np.ones_like(r)
    def m(*rows):
        return np.stack([np.stack(row, -1) for row in rows], -2)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx, dRx = m((o, z, z), (z, cr, -sr), (z, sr, cr)), m((z, z, z), (z, -sr, -cr), (z, cr, -sr))
    Ry, dRy = m((cp, z, sp), (z, o, z), (-sp, z, cp)), m((-sp, z, cp), (z, z, z), (-cp, z, -sp))
    Rz, dRz = m((cy, -sy, z), (sy, cy, z), (z, z, o)), m((-sy, -cy, z), (cy, -sy, z), (z, z, z))
    return np.stack([Rz @ Ry @ dRx, Rz @ dRy @ Rx, dRz @ Ry @ Rx], axis=1)


def process_model(R: np.ndarray, dt: float, Sa: np.ndarray):
    F = np.eye(6)
    F[:3, 3:] = R * dt
    Q = np.zeros((6, 6))
    Q[:3, :3] = R @ Sa @ R.T * (dt ** 3 / 3)
    Q[:3, 3:] = R @ Sa * (dt ** 2 / 2)
    Q[3:, :3] = Q[:3, 3:].T
    Q[3:, 3:] = Sa * dt
    return F, Q


def measurement_jacobian(kind: str, position: np.ndarray, beacon=None) -> np.ndarray:
    """H over the vehicle state [p, v_b] (6 columns): the kind's, from sensors/kinds.py."""
    jacobian = kinds.KINDS[kind].bound_jacobian if kind in kinds.KINDS else None
    if jacobian is None:
        raise ValueError(kind)
    return jacobian(position, beacon)


class _CleanValues:
    """The true value of each measurement's channels at a truth sample: its kind's
    truth_model (sensors/kinds.py, what the driver's generator measures), computed over
    every event once per sensor and anchor, when first asked."""

    def __init__(self, tr: Truth):
        self._tr, self._by_sensor = tr, {}

    def at(self, m, k) -> np.ndarray:
        anchor = None if m.beacon is None else np.asarray(m.beacon, dtype=float)
        key = (m.sensor, m.kind, None if anchor is None else anchor.tobytes())
        values = self._by_sensor.get(key)
        if values is None:
            model = kinds.KINDS[m.kind].truth_model
            values = np.asarray(model(self._tr, anchor, len(m.R)), dtype=float)
            self._by_sensor[key] = values
        return values[k]


def joseph_update(P, H, R, identity=None):
    HP = H @ P
    S = HP @ H.T + R
    K = (HP / S[0, 0]).T if len(S) == 1 else np.linalg.solve(S, HP).T   # scalar: no solve
    A = (np.eye(len(P)) if identity is None else identity) - K @ H
    return A @ P @ A.T + K @ R @ K.T


def bound(truth: Truth, measurements: list, eval_t: np.ndarray, accel_psd,
          P0: np.ndarray, t0: float | None = None, biases: list = (),
          turn_psd=0.0) -> np.ndarray:
    """Bound covariance of the vehicle state [p, v_b] (6 x 6) at every evaluation time.
    `measurements`: Measurement tuples (or their first four fields, t, kind, R, beacon);
    `accel_psd`: Sa as a 3x3 matrix or a scalar sigma_a (Sa = sigma_a^2 I); `biases`:
    BiasState list, appended to the state with their stationary variance (P0 is the 6 x 6
    prior of the vehicle); `turn_psd`: k^2 of the estimator's turn term, Sa + k^2 (|w|^2 I -
    w w') with w the truth's body rate at the start of each step (0: none), or with k per body
    axis the 3 x 3 k k', which scales the term elementwise (K (|w|^2 I - w w') K, K = diag(k)).
    Measurements at an evaluation time count before it (estimates at a measurement's utime are
    published after its update).

    The recursion is sequential; what does not depend on P (the event order, truth at every
    event, each step's F and Q, each measurement's H) is computed for all events at once
    beforehand, so the loop does only the covariance products."""
    q = np.asarray(accel_psd, dtype=float)
    if q.ndim == 0:
        q = np.eye(3) * float(q) ** 2
    measurements = [Measurement(*m) for m in measurements]
    biases = list(biases)
    n = 6 + len(biases)
    n_meas, n_eval = len(measurements), len(eval_t)
    times = np.concatenate([np.array([m[0] for m in measurements], dtype=float),
                            np.asarray(eval_t, dtype=float)])
    is_eval = np.concatenate([np.zeros(n_meas, bool), np.ones(n_eval, bool)])
    order = np.lexsort((is_eval, times))   # by time, measurements first; stable
    times, is_eval = times[order], is_eval[order]
    if len(times) == 0:
        return np.zeros((0, 6, 6))
    tr = truth.at(times)
    Rot = rotation_body_to_world(tr.attitude)
    # A step predicts from the latest earlier time (t0 or the first event at the start) over
    # dt > 0, with the rotation of the event before it.
    start = times[0] if t0 is None else t0
    t_prev = np.maximum.accumulate(np.concatenate([[start], times[:-1]]))
    dt = times - t_prev
    step = dt > 0
    R_step = np.concatenate([Rot[:1], Rot[:-1]])[step]
    d = dt[step][:, None, None]
    F = np.broadcast_to(np.eye(n), (len(d), n, n)).copy()
    F[:, :3, 3:6] = R_step * d
    Q = np.zeros((len(d), n, n))
    prev = np.concatenate([[0], np.arange(len(times) - 1)])[step]   # the event before the step
    turn_psd = np.broadcast_to(np.asarray(turn_psd, dtype=float), (3, 3))
    if np.any(turn_psd > 0):
        w = tr.angular_rate[prev]
        q = q + turn_psd * (np.einsum("si,si->s", w, w)[:, None, None] * np.eye(3)
                            - w[:, :, None] * w[:, None, :])
    RS = R_step @ q
    Q[:, :3, :3] = RS @ np.swapaxes(R_step, 1, 2) * (d ** 3 / 3)
    Q[:, :3, 3:6] = RS * (d ** 2 / 2)
    Q[:, 3:6, :3] = np.swapaxes(Q[:, :3, 3:6], 1, 2)
    Q[:, 3:6, 3:6] = q * d
    if biases:
        D = _rotation_derivatives(tr.attitude[prev])                   # (S, 3, 3, 3)
        v = tr.velocity_body[prev]
        for i, b in enumerate(biases):
            phi = np.exp(-d[:, 0, 0] / b.tau)
            F[:, 6 + i, 6 + i] = phi
            Q[:, 6 + i, 6 + i] = b.sigma ** 2 * (1 - phi ** 2)
            if b.attitude_axis is not None:
                F[:, :3, 6 + i] = -(D[:, b.attitude_axis] @ v[:, :, None])[:, :, 0] * d[:, :, 0]
    step_index = np.cumsum(step) - 1
    meas = [measurements[i] for i in order[~is_eval]]
    truth_meas = np.flatnonzero(~is_eval)
    clean = _CleanValues(tr)
    H, Rm = [], []
    for m, k in zip(meas, truth_meas):
        h6 = measurement_jacobian(m.kind, tr.position[k], m.beacon)
        Hm = np.zeros((h6.shape[0], n))
        Hm[:, :6] = h6
        for i, b in enumerate(biases):
            if m.sensor in b.sensors and b.scale:
                Hm[:, 6 + i] = clean.at(m, k)
            elif m.sensor in b.sensors and b.channel < h6.shape[0]:
                Hm[b.channel, 6 + i] = 1.0
        H.append(Hm)
        R = np.asarray(m.R, dtype=float)
        if m.relative_sigma > 0:   # the generator's k |clean| on every channel
            R = R + np.eye(len(R)) * (m.relative_sigma * np.linalg.norm(clean.at(m, k))) ** 2
        Rm.append(R)
    P = np.zeros((n, n))
    P[:6, :6] = P0
    for i, b in enumerate(biases):
        P[6 + i, 6 + i] = b.sigma ** 2
    out = np.empty((n_eval, 6, 6))
    j = mi = 0
    I = np.eye(n)
    for k in range(len(times)):
        if step[k]:
            Fk = F[step_index[k]]
            P = Fk @ P @ Fk.T + Q[step_index[k]]
        if is_eval[k]:
            out[j] = P[:6, :6]
            j += 1
        else:
            P = joseph_update(P, H[mi], Rm[mi], I)
            mi += 1
    return out


def bound_sensors(names) -> list:
    """The sensors among `names` whose measurements the bound uses (sensors/kinds.py says
    which kinds); UnknownSensorKind (a ValueError) for a name of no known kind, so that a new
    sensor cannot be left out of the bound without anyone noticing."""
    out = []
    for name in names:
        try:
            kind = kinds.kind_of(name)
        except kinds.UnknownSensorKind as e:
            raise kinds.UnknownSensorKind(f"Cramer-Rao bound: {e}; evaluate with --no-crlb to leave "
                                          "the bound out") from None
        if kind.crlb_measurement:
            out.append(name)
    return out


def measurement_list(sensor_times: dict, designs: dict, include_correlated: bool = False) -> list:
    """A Measurement for every published sample of the sensors in `sensor_times`
    (see bound_sensors); ValueError for a sensor whose kind the bound does not model. A
    sensor without a designed noise covariance (or a range without its beacon) adds nothing."""
    out = []
    for name, t in sensor_times.items():
        kind = kinds.kind_of(name)
        if not kind.crlb_measurement:
            raise ValueError(f"Cramer-Rao bound: {name}: {kind.name} measurements are not in the model")
        d = designs.get(name)
        if d is None or d.noise_cov is None:
            continue
        if kind.anchor is not None and d.beacon_position is None:
            continue
        R = np.array(d.noise_cov, dtype=float)
        if include_correlated:
            R = R + np.diag(np.asarray(d.correlated_sigma, dtype=float)[: len(R)] ** 2)
        out += [Measurement(float(ti), kind.name, R, d.beacon_position, d.relative_sigma, name)
                for ti in t]
    return out


def position_rmse(P: np.ndarray) -> float:
    """The bound on the RMSE of the 3D position: sqrt(mean_k trace P_pos,k)."""
    return float(np.sqrt(np.mean(np.trace(P[:, :3, :3], axis1=1, axis2=2))))
