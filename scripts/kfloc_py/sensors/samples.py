"""Per-sensor arrays from a log: the published measurements (SENSOR_<NAME>) joined by
seq with what the driver injected (SIM_NOISE_<NAME>)."""
from __future__ import annotations

import dataclasses

import numpy as np

from . import kinds


def measurement_values(msg, n: int) -> list:
    """The published value of a measurement message as a flat list of n channels."""
    kind = kinds.kind_of_message(msg)
    if kind is None or kind.published_values is None:
        raise ValueError(f"unsupported measurement type {type(msg).__name__}")
    return kind.published_values(msg, n)


@dataclasses.dataclass
class SensorSeries:
    name: str
    utime: np.ndarray          # measurement time, us (published samples)
    seq: np.ndarray
    receive_us: np.ndarray     # log event timestamp of the measurement
    value: np.ndarray          # (N, n) published values
    # From SIM_NOISE_<NAME>, aligned with the rows above (NaN / False when missing):
    has_noise: np.ndarray
    clean: np.ndarray
    measured: np.ndarray
    error: np.ndarray
    gaussian: np.ndarray
    correlated: np.ndarray
    bias: np.ndarray
    outlier: np.ndarray
    latency: np.ndarray        # s
    noise_only: int = 0        # SIM_NOISE records of measured samples without a SENSOR_*
    # seq of the sample instants the driver annotated as not published:
    dropout_seq: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0, np.int64))
    no_truth_seq: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0, np.int64))
    annotated: bool = False    # the log has the driver's SIM_NOISE annotations

    @property
    def t(self) -> np.ndarray:
        return self.utime * 1e-6

    @property
    def dim(self) -> int:
        return self.value.shape[1]


STATUS_MEASURED, STATUS_DROPOUT, STATUS_NO_TRUTH = 0, 1, 2


def split_annotations(messages):
    """SIM_NOISE messages -> ({seq: annotation} of measured samples, dropout seqs, seqs
    without truth). Only measured samples have a SENSOR_* message."""
    measured, dropout, no_truth = {}, [], []
    for m in messages:
        status = getattr(m, "status", STATUS_MEASURED)
        if status == STATUS_DROPOUT:
            dropout.append(m.seq)
        elif status == STATUS_NO_TRUTH:
            no_truth.append(m.seq)
        else:
            measured[m.seq] = m
    return (measured, np.unique(np.array(dropout, np.int64)),
            np.unique(np.array(no_truth, np.int64)))


def sensor_names(log) -> list:
    """Sensors with a SENSOR_* or SIM_NOISE_* channel in the log (lower-case names, of any
    kind or none)."""
    names = set()
    for ch in log.channels:
        if ch.startswith(kinds.SENSOR_PREFIX):
            names.add(ch[len(kinds.SENSOR_PREFIX):].lower())
        elif ch.startswith(kinds.NOISE_PREFIX):
            names.add(ch[len(kinds.NOISE_PREFIX):].lower())
    return sorted(names)


def load_sensor(log, name: str) -> SensorSeries | None:
    meas = log.channel(kinds.sensor_channel(name))
    noise = log.channel(kinds.noise_channel(name))
    if meas is None and noise is None:
        return None
    by_seq, dropout_seq, no_truth_seq = split_annotations(
        noise.messages if noise is not None else [])
    n = next(iter(by_seq.values())).n if by_seq else None
    rows = []
    if meas is not None:
        for ts, m in zip(meas.timestamps, meas.messages):
            rows.append((m.utime, m.seq, ts, m))
    else:  # noise annotations only: use their utime and measured value
        for ts, m in zip(noise.timestamps, noise.messages):
            if getattr(m, "status", STATUS_MEASURED) == STATUS_MEASURED:
                rows.append((m.utime, m.seq, ts, None))
    rows.sort(key=lambda r: (r[1], r[0]))
    if n is None:
        n = len(measurement_values(rows[0][3], 3)) if rows else 1
    N = len(rows)
    nan = lambda: np.full((N, n), np.nan)
    s = SensorSeries(
        name=name, utime=np.array([r[0] for r in rows], dtype=np.int64),
        seq=np.array([r[1] for r in rows], dtype=np.int64),
        receive_us=np.array([r[2] for r in rows], dtype=np.int64),
        value=nan(), has_noise=np.zeros(N, bool), clean=nan(), measured=nan(), error=nan(),
        gaussian=nan(), correlated=nan(), bias=nan(), outlier=np.zeros(N, bool),
        latency=np.full(N, np.nan))
    used = set()
    for i, (_, seq, _, m) in enumerate(rows):
        nm = by_seq.get(seq)
        if m is not None:
            s.value[i] = measurement_values(m, n)
        if nm is None or nm.n != n:
            continue
        used.add(seq)
        s.has_noise[i] = True
        s.clean[i], s.measured[i], s.error[i] = nm.clean, nm.measured, nm.error
        s.gaussian[i], s.correlated[i], s.bias[i] = nm.gaussian, nm.correlated, nm.bias
        s.outlier[i] = nm.outlier
        s.latency[i] = nm.latency
        if m is None:
            s.value[i] = nm.measured
    s.noise_only = len(set(by_seq) - used)
    s.dropout_seq, s.no_truth_seq = dropout_seq, no_truth_seq
    s.annotated = noise is not None
    return s
