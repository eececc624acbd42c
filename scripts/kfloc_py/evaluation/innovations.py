"""Innovations of one filter (INNOV_<name>): NIS per sensor, and gating quality judged
against what the generator injected (SIM_NOISE_<SENSOR>, joined on sensor and utime; for a
message with several observations, such as an LRF scan, on the measured value too)."""
from __future__ import annotations

import collections

import numpy as np
from scipy import stats as sps

from ..common import stats
from ..logs import reader
from ..sensors import kinds
from . import consistency


class SensorInnovations:
    def __init__(self, sensor):
        self.sensor = sensor
        self.utime, self.nis, self.nz, self.gate, self.fused = [], [], [], [], []
        self.measurement = []  # z of each update (empty tuple in logs from before the field)
        self.normalized = []  # innovation / sqrt(diag S), per component, for histograms

    def arrays(self):
        return (np.array(self.utime, dtype=np.int64), np.array(self.nis, dtype=float),
                np.array(self.nz, dtype=float), np.array(self.gate, dtype=float),
                np.array(self.fused, dtype=bool))


def load_innovations(ch) -> tuple[dict, int]:
    """sensor -> SensorInnovations; and the count of malformed messages dropped."""
    out = collections.OrderedDict()
    invalid = 0
    for m in ch.messages:
        S = np.asarray(m.innovation_covariance, dtype=float).reshape(m.nz, m.nz) if m.nz else None
        if m.nz <= 0 or not reader.finite(m.innovation, m.nis) or not np.all(np.isfinite(S)):
            invalid += 1
            continue
        s = out.setdefault(m.sensor, SensorInnovations(m.sensor))
        s.utime.append(m.utime)
        s.nis.append(m.nis)
        s.nz.append(m.nz)
        s.gate.append(m.gate)
        s.fused.append(m.fused)
        s.measurement.append(tuple(getattr(m, "measurement", ())))
        d = np.diag(S)
        with np.errstate(divide="ignore", invalid="ignore"):
            s.normalized.append(np.asarray(m.innovation) / np.sqrt(d))
    return out, invalid


def injected(log, s: SensorInnovations) -> tuple[np.ndarray, np.ndarray, int] | None:
    """(known, outlier, injected count) per update of `s` from SIM_NOISE_<SENSOR>, or None
    when the log has no such channel. A message with one observation is judged as a whole
    (its `outlier` flag). A message with several observations of nz values each (an LRF
    scan: the flag says "some observation is false") is judged per observation: the update
    is matched to the observation with its measured value, and that observation is an
    outlier when it has no clean value (a false detection). An update that matches nothing
    is not known."""
    ch = log.channel(kinds.noise_channel(s.sensor))
    if ch is None:
        return None
    # Only measured samples were published, so only they can be behind an update.
    by_utime = {m.utime: m for m in ch.messages if getattr(m, "status", 0) == 0}
    known = np.zeros(len(s.utime), dtype=bool)
    outl = np.zeros(len(s.utime), dtype=bool)
    multi = False
    for i, (u, nz, z) in enumerate(zip(s.utime, s.nz, s.measurement)):
        m = by_utime.get(u)
        if m is None:
            continue
        if m.n <= nz:
            known[i], outl[i] = True, bool(m.outlier)
            continue
        multi = True
        measured = np.asarray(m.measured, dtype=float).reshape(-1, nz)
        clean = np.asarray(m.clean, dtype=float).reshape(-1, nz)
        if len(z) != nz:
            continue
        j = np.flatnonzero(np.all(measured == np.asarray(z), axis=1))
        if len(j):
            known[i], outl[i] = True, not np.all(np.isfinite(clean[j[0]]))
    if multi:
        nz = int(s.nz[0])
        count = sum(int((~np.all(np.isfinite(np.asarray(m.clean, dtype=float).reshape(-1, nz)),
                                 axis=1)).sum()) for m in ch.messages if m.n % nz == 0)
    else:
        count = sum(bool(m.outlier) for m in ch.messages)
    return known, outl, count


def nis_and_gating(log, innov: dict) -> tuple[dict, dict]:
    nis_out, gate_out = {}, {}
    for sensor, s in innov.items():
        utime, nis, nz, gate, fused = s.arrays()
        truth = injected(log, s)
        known, outl, n_injected = truth if truth is not None else (
            np.zeros(len(utime), dtype=bool), np.zeros(len(utime), dtype=bool), 0)
        # NIS of the measurements the model describes: without injected outliers
        # (all of them when the log has no SIM_NOISE to tell).
        model = ~outl
        nis_out[sensor] = consistency.summary(nis[model], nz[model])
        nis_out[sensor]["updates"] = int(len(nis))
        nis_out[sensor]["fused"] = int(fused.sum())
        nis_out[sensor]["gate"] = float(np.median(gate)) if len(gate) else None
        if truth is not None:
            good = known & ~outl
            rejected = ~fused
            gate_out[sensor] = {
                "outliers_injected": int(n_injected),
                "outliers_seen": int((known & outl).sum()),
                "outliers_rejected": int((outl & rejected).sum()),
                "outliers_fused": int((outl & fused).sum()),
                "good_seen": int(good.sum()),
                "good_rejected": int((good & rejected).sum()),
                "good_rejected_rate": float((good & rejected).sum() / max(good.sum(), 1)),
                "good_rejected_rate_ci": stats.proportion_ci(int((good & rejected).sum()), int(good.sum())),
                # a consistent filter rejects good samples at the gate's tail probability
                "good_rejected_expected_rate": float(np.mean(sps.chi2.sf(gate[good], nz[good])))
                if good.any() else None,
                "outlier_rejection_rate": (float((outl & rejected).sum() / (known & outl).sum())
                                           if (known & outl).any() else None),
                "unmatched_updates": int((~known).sum()),
            }
    return nis_out, gate_out
