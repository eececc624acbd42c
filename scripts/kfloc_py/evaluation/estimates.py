"""Estimates of one filter (EST_<name>) as arrays, matched to truth at their utime."""
from __future__ import annotations

import dataclasses

import numpy as np

from ..logs import reader
from ..logs.truth import Truth, last_of_each, wrap_angle

# What a state component means, by the names estimators give them: (truth field,
# index, is an angle). A state whose names are not all here has no full-state NEES.
STATE_MEANING = {
    "n": ("position", 0, False), "x": ("position", 0, False), "north": ("position", 0, False),
    "e": ("position", 1, False), "y": ("position", 1, False), "east": ("position", 1, False),
    "d": ("position", 2, False), "z": ("position", 2, False), "down": ("position", 2, False),
    "depth": ("position", 2, False),
    "u": ("velocity_body", 0, False), "v": ("velocity_body", 1, False), "w": ("velocity_body", 2, False),
    "vn": ("velocity_world", 0, False), "ve": ("velocity_world", 1, False), "vd": ("velocity_world", 2, False),
    "roll": ("attitude", 0, True), "pitch": ("attitude", 1, True),
    "yaw": ("attitude", 2, True), "theta": ("attitude", 2, True), "psi": ("attitude", 2, True),
    "heading": ("attitude", 2, True),
}


@dataclasses.dataclass
class EstimateSeries:
    channel: str
    filter: str
    algorithm: str
    model: str
    utime: np.ndarray         # (N,) us
    receive_us: np.ndarray
    position: np.ndarray      # (N, 3)
    position_cov: np.ndarray  # (N, 3, 3)
    state_names: list
    state: np.ndarray | None  # (N, n) or None when n changes within the log
    cov: np.ndarray | None
    attitude: np.ndarray | None = None  # (N, 3) roll, pitch, yaw the estimator published
    dropped_invalid: int = 0
    dropped_duplicate: int = 0

    @property
    def t(self):
        return self.utime * 1e-6


def load_estimates(ch: reader.Channel) -> EstimateSeries:
    """All estimates of a channel. Several estimates with one utime (for example one
    after each of several updates at the same instant) keep only the last: it is the
    filter's final answer for that instant, and one estimate per timestamp keeps the
    TUM export's association with truth exact. From the channel's columns: an estimate
    is dropped as invalid when its position, position covariance or state is not finite."""
    c = ch.columns()
    n_all = len(c["utime"])
    finite = _all_finite(c["position"]) & _all_finite(c["position_covariance"]) & _all_finite(c["state"])
    good = np.flatnonzero(finite)
    invalid = int(n_all - len(good))
    if len(good) == 0:
        raise ValueError(f"{ch.name}: no finite estimates")
    rows = good[last_of_each(c["utime"][good])]
    every = len(rows) == n_all   # nothing dropped: the columns as they are, not copies
    take = (lambda col: np.asarray(col, dtype=float)) if every else (lambda col: np.asarray(col[rows], dtype=float))
    names = list(c["state_names"][rows[-1]])
    same = _all_rows_equal(c["state_names"][rows], names)
    state = cov = None
    if same and names:
        if c["state"].dtype == object:
            state = np.array(_stack(c["state"][rows]), dtype=float)
            cov = np.array(_stack(c["covariance"][rows]), dtype=float)
        else:
            state, cov = take(c["state"]), take(c["covariance"])
    last = rows[-1]
    return EstimateSeries(
        channel=ch.name, filter=str(c["filter"][last]), algorithm=str(c["algorithm"][last]),
        model=str(c["model"][last]),
        utime=c["utime"][rows].astype(np.int64), receive_us=c["receive_us"][rows].astype(np.int64),
        position=take(c["position"]), position_cov=take(c["position_covariance"]),
        state_names=names, state=state, cov=cov, attitude=take(c["attitude"]),
        dropped_invalid=invalid, dropped_duplicate=n_all - invalid - len(rows))


def _all_finite(column) -> np.ndarray:
    """Per row: every value finite (an object column holds rows of different shapes)."""
    if column.dtype == object:
        return np.array([bool(np.all(np.isfinite(np.asarray(v, dtype=float)))) for v in column], dtype=bool)
    return np.isfinite(column.reshape(len(column), -1)).all(axis=1)


def _all_rows_equal(column, names: list) -> bool:
    if column.dtype == object:
        return all(list(v) == names for v in column)
    return column.shape[1:] == (len(names),) and bool((column == np.asarray(names, dtype=str)).all())


def _stack(column):
    return list(column) if column.dtype == object else column


def state_meaning(names):
    """[(field, index, angle)] for every state name, or None if any is unknown."""
    out = []
    for n in names:
        m = STATE_MEANING.get(n.strip().lower())
        if m is None:
            return None
        out.append(m)
    return out


def state_error(est: EstimateSeries, idx: np.ndarray, truth_at: Truth):
    """(error, columns): estimate - truth at the rows `idx` of the states whose names have a
    truth counterpart, and their column indices in the state; None when there are none.
    States without one (the underwater sensor-error states) are left out, so a NEES over
    `columns` uses their marginal covariance."""
    if est.state is None:
        return None
    known = [(j, STATE_MEANING.get(n.strip().lower())) for j, n in enumerate(est.state_names)]
    known = [(j, m) for j, m in known if m is not None]
    if not known:
        return None
    err = np.empty((len(idx), len(known)))
    for col, (j, (field, k, angle)) in enumerate(known):
        e = est.state[idx, j] - getattr(truth_at, field)[:, k]
        err[:, col] = wrap_angle(e) if angle else e
    return err, [j for j, _ in known]
