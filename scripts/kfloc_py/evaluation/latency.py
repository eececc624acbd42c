"""Latency of an estimator: how long after its measurement time an estimate existed.

- processing latency, from STATUS_<name>: the estimator's own measurement from a
  message's arrival to the published estimate (s);
- end-to-end latency from the log: receive time of EST_<name> minus the estimate's
  utime. In a batch log both are simulated microseconds and subtract directly. In a
  live log the receive time is the wall clock and utime the simulated clock (which
  runs `--speed` times faster); the two are related through SIM_TRUTH, which the
  simulator publishes the moment its clock reaches utime: a least-squares line
  wall = a + b utime fitted to SIM_TRUTH (its residual is the truth's own delivery
  jitter, reported) maps a utime to the wall instant it happened, and the latency is
  receive - (a + b utime), in wall seconds.
"""
from __future__ import annotations

import numpy as np

from ..common import stats


def clock_map(log):
    """(a, b, residual_sd) with wall_us = a + b utime from SIM_TRUTH, or None."""
    ch = log.channel("SIM_TRUTH")
    c = ch.columns() if ch is not None else None
    if c is None or len(c["utime"]) < 2:
        return None
    u = c["utime"].astype(float)
    w = c["receive_us"].astype(float)
    b, a = np.polyfit(u - u[0], w - w[0], 1)
    res = (w - w[0]) - (a + b * (u - u[0]))
    # Delivery only ever delays: anchor the line on the earliest deliveries.
    a += np.percentile(res, 1)
    return (w[0] + a - b * u[0], b, float(np.std(res)))


def end_to_end(log, utime: np.ndarray, receive_us: np.ndarray) -> dict:
    if log.clock == "batch":
        out = stats.percentiles((receive_us - utime) * 1e-6)
        out["method"] = "batch log: receive (simulated) - utime"
        return out
    cm = clock_map(log)
    if cm is None:
        return {"n": 0, "method": "live log without SIM_TRUTH: not measurable"}
    a, b, sd = cm
    out = stats.percentiles((receive_us - (a + b * utime)) * 1e-6)
    out["method"] = "live log: receive wall time - utime mapped to wall time through SIM_TRUTH"
    out["clock_speed"] = float(1.0 / b) if b else None
    out["clock_fit_residual_sd"] = sd * 1e-6
    return out


def processing(status_channel) -> dict:
    if status_channel is None or not status_channel.messages:
        return {"n": 0}
    mean = [m.processing_latency_mean for m in status_channel.messages if np.isfinite(m.processing_latency_mean)]
    mx = [m.processing_latency_max for m in status_channel.messages if np.isfinite(m.processing_latency_max)]
    out = {"mean_of_status": stats.percentiles(mean)}
    out["max"] = float(np.max(mx)) if mx else None
    out["n"] = len(mean)
    return out
