"""Posterior Cramer-Rao lower bound of the underwater localization problem along the
true trajectory of a log (Tichavsky, Muravchik, Nehorai, "Posterior Cramer-Rao
bounds for discrete-time nonlinear filtering", IEEE TSP 46(5), 1998).

Model (the Gaussian, outlier-free reading of the scenario):
  state x = [n, e, d, u, v, w]: NED position and body-frame velocity;
  process  p_dot = R(att) v_b, v_b_dot = a, a white with spectral density Sa (3x3, body
           axes, the estimator's `process.acceleration_noise`),
           attitude known (taken from truth: the bound does not charge AHRS errors);
  measurements at the log's own measurement instants, noise = the designed white
           Gaussian covariance (correlated, bias and outlier terms only add noise, so
           leaving them out keeps the bound a lower bound):
    range_k = |p - B_k|       H = [(p - B_k)' / |p - B_k|, 0]
    depth   = d               H = [0 0 1 0 0 0]
    dvl     = v_b             H = [0 I]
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
  F = [[I, R dt], [0, I]],
  Q = [[R Sa R' dt^3/3, R Sa dt^2/2], [Sa R' dt^2/2, Sa dt]]   (as the estimator's model).
"""
from __future__ import annotations

import numpy as np

from ..logs.truth import Truth, rotation_body_to_world
from ..sensors import kinds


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
    if kind == "range":
        b = np.asarray(beacon, dtype=float)
        d = position[: len(b)] - b
        H = np.zeros((1, 6))
        H[0, : len(b)] = d / np.linalg.norm(d)
        return H
    if kind == "depth":
        H = np.zeros((1, 6))
        H[0, 2] = 1.0
        return H
    if kind == "dvl":
        return np.hstack([np.zeros((3, 3)), np.eye(3)])
    raise ValueError(kind)


def joseph_update(P, H, R, identity=None):
    HP = H @ P
    S = HP @ H.T + R
    K = (HP / S[0, 0]).T if len(S) == 1 else np.linalg.solve(S, HP).T   # scalar: no solve
    A = (np.eye(len(P)) if identity is None else identity) - K @ H
    return A @ P @ A.T + K @ R @ K.T


def bound(truth: Truth, measurements: list, eval_t: np.ndarray, accel_psd,
          P0: np.ndarray, t0: float | None = None) -> np.ndarray:
    """Bound covariance at every evaluation time. `measurements`: (t, kind, R, beacon)
    tuples; `accel_psd`: Sa as a 3x3 matrix or a scalar sigma_a (Sa = sigma_a^2 I).
    Measurements at an evaluation time count before it (estimates at a measurement's
    utime are published after its update).

    The recursion is sequential; what does not depend on P (the event order, truth at every
    event, each step's F and Q, each measurement's H) is computed for all events at once
    beforehand, so the loop does only the covariance products."""
    q = np.asarray(accel_psd, dtype=float)
    if q.ndim == 0:
        q = np.eye(3) * float(q) ** 2
    n_meas, n_eval = len(measurements), len(eval_t)
    times = np.concatenate([np.array([m[0] for m in measurements], dtype=float),
                            np.asarray(eval_t, dtype=float)])
    is_eval = np.concatenate([np.zeros(n_meas, bool), np.ones(n_eval, bool)])
    order = np.lexsort((is_eval, times))   # by time, measurements first; stable
    times, is_eval = times[order], is_eval[order]
    if len(times) == 0:
        return np.zeros((0,) + P0.shape)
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
    F = np.broadcast_to(np.eye(6), (len(d), 6, 6)).copy()
    F[:, :3, 3:] = R_step * d
    Q = np.zeros((len(d), 6, 6))
    RS = R_step @ q
    Q[:, :3, :3] = RS @ np.swapaxes(R_step, 1, 2) * (d ** 3 / 3)
    Q[:, :3, 3:] = RS * (d ** 2 / 2)
    Q[:, 3:, :3] = np.swapaxes(Q[:, :3, 3:], 1, 2)
    Q[:, 3:, 3:] = q * d
    step_index = np.cumsum(step) - 1
    meas = [measurements[i] for i in order[~is_eval]]
    H = [measurement_jacobian(kind, p, beacon)
         for (_, kind, _, beacon), p in zip(meas, tr.position[~is_eval])]
    P = P0.copy()
    out = np.empty((n_eval,) + P0.shape)
    j = m = 0
    I = np.eye(len(P0))
    for k in range(len(times)):
        if step[k]:
            Fk = F[step_index[k]]
            P = Fk @ P @ Fk.T + Q[step_index[k]]
        if is_eval[k]:
            out[j] = P
            j += 1
        else:
            P = joseph_update(P, H[m], meas[m][2], I)
            m += 1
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
    """(t, kind, R, beacon) for every published sample of the sensors in `sensor_times`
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
        if kind.name == "range" and d.beacon_position is None:
            continue
        R = np.array(d.noise_cov, dtype=float)
        if include_correlated:
            R = R + np.diag(np.asarray(d.correlated_sigma, dtype=float)[: len(R)] ** 2)
        out += [(float(ti), kind.name, R, d.beacon_position) for ti in t]
    return out


def position_rmse(P: np.ndarray) -> float:
    """The bound on the RMSE of the 3D position: sqrt(mean_k trace P_pos,k)."""
    return float(np.sqrt(np.mean(np.trace(P[:, :3, :3], axis1=1, axis2=2))))
