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
from ..logs.truth import last_of_each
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
    """sensor -> SensorInnovations (in order of each sensor's first update); and the count of
    malformed messages dropped (no measurement dimension, or an innovation, NIS or S that is
    not finite). From the channel's columns, one group per innovation size."""
    parts = []   # (positions, columns, valid, normalized) per layout
    for pos, c in ch.column_groups():
        inn = c["innovation"].astype(float)              # (k, nz): one nz per group
        S = c["innovation_covariance"].astype(float)     # (k, nz, nz)
        valid = (c["nz"] > 0) & np.isfinite(inn).all(axis=1) & np.isfinite(c["nis"]) & \
            np.isfinite(S).all(axis=(1, 2))
        with np.errstate(divide="ignore", invalid="ignore"):
            normalized = inn / np.sqrt(np.diagonal(S, axis1=1, axis2=2))
        parts.append((pos, c, valid, normalized))
    invalid = int(sum((~v).sum() for _, _, v, _ in parts))
    # Every valid update in log order, with the sensor's name.
    order = np.concatenate([p[v] for p, _, v, _ in parts]) if parts else np.zeros(0, np.int64)
    names = np.concatenate([c["sensor"][v] for _, c, v, _ in parts]) if parts else np.zeros(0, str)
    out = collections.OrderedDict()
    if len(order) == 0:
        return out, invalid
    srt = np.argsort(order, kind="stable")
    names = names[srt]
    uniq, first = np.unique(names, return_index=True)
    for sensor in uniq[np.argsort(first)]:
        s = SensorInnovations(str(sensor))
        rows = {k: [] for k in ("pos", "utime", "nis", "nz", "gate", "fused", "measurement", "normalized")}
        for pos, c, valid, normalized in parts:
            w = valid & (c["sensor"] == sensor)
            if not w.any():
                continue
            rows["pos"].append(pos[w])
            for f in ("utime", "nis", "nz", "gate", "fused"):
                rows[f].append(c[f][w])
            rows["measurement"].append(c["measurement"].astype(float)[w])
            rows["normalized"].append(normalized[w])
        at = np.argsort(np.concatenate(rows["pos"]), kind="stable")
        join = lambda f: np.concatenate(rows[f])[at]
        s.utime, s.nis, s.nz, s.gate, s.fused = join("utime"), join("nis"), join("nz"), join("gate"), join("fused")
        if len({a.shape[1] for a in rows["measurement"]}) == 1:   # one size per sensor: arrays
            s.measurement, s.normalized = join("measurement"), join("normalized")
        else:
            s.measurement = [r for a in rows["measurement"] for r in a]
            s.measurement = [s.measurement[i] for i in at]
            s.normalized = [r for a in rows["normalized"] for r in a]
            s.normalized = [s.normalized[i] for i in at]
        out[s.sensor] = s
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
    c = ch.columns()
    utime = np.asarray(s.utime, dtype=np.int64)
    nz = np.asarray(s.nz, dtype=float)
    # Only measured samples were published, so only they can be behind an update; the
    # last annotation of a utime counts.
    measured = np.flatnonzero(c["status"] == 0)
    rows = measured[last_of_each(c["utime"][measured])]
    keys = c["utime"][rows]
    j = np.clip(np.searchsorted(keys, utime), 0, max(len(keys) - 1, 0))
    found = (np.asarray(keys[j] == utime) if len(keys) else np.zeros(len(utime), bool))
    n = np.asarray(c["n"][rows][j] if len(keys) else np.zeros(len(utime)), dtype=float)
    if not (found & (n > nz)).any():   # one observation per message: judged as a whole
        outl = found & np.asarray(c["outlier"][rows][j] if len(keys) else found, dtype=bool)
        return found, outl, int(np.count_nonzero(c["outlier"]))
    return _injected_per_observation(ch.messages, s)


def _injected_per_observation(messages, s: SensorInnovations):
    """injected() for a sensor with several observations per message (the LRF: a few
    scans a second, so message by message)."""
    by_utime = {m.utime: m for m in messages if getattr(m, "status", 0) == 0}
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
        measured = np.asarray(m.measured, dtype=float).reshape(-1, int(nz))
        clean = np.asarray(m.clean, dtype=float).reshape(-1, int(nz))
        if len(z) != nz:
            continue
        j = np.flatnonzero(np.all(measured == np.asarray(z), axis=1))
        if len(j):
            known[i], outl[i] = True, not np.all(np.isfinite(clean[j[0]]))
    if multi:
        nz = int(s.nz[0])
        count = sum(int((~np.all(np.isfinite(np.asarray(m.clean, dtype=float).reshape(-1, nz)),
                                 axis=1)).sum()) for m in messages if m.n % nz == 0)
    else:
        count = sum(bool(m.outlier) for m in messages)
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
