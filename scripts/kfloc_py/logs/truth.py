"""Ground truth from SIM_TRUTH as arrays, and its interpolation at arbitrary times.

The simulator publishes truth at its 0.01 s step; estimates and measurements refer
to other instants. Between two truth samples position and velocities are
interpolated linearly (the error of that is |a| dt^2 / 8, about 1e-5 m for the
vehicle's accelerations at dt = 0.01 s), angles along the shorter arc (unwrapped
before interpolating, wrapped to (-pi, pi] after) so that a yaw crossing +-pi does
not swing through zero.
"""
from __future__ import annotations

import dataclasses

import numpy as np


def wrap_angle(a):
    """Wraps to (-pi, pi]."""
    w = np.mod(np.asarray(a, dtype=float) + np.pi, 2.0 * np.pi) - np.pi
    return np.where(w == -np.pi, np.pi, w)


def last_of_each(keys: np.ndarray) -> np.ndarray:
    """Indices of the last occurrence of every distinct key, in ascending key order (what a
    dict filled in order, `last[key] = row`, and read in sorted key order gives)."""
    keys = np.asarray(keys)
    rev = keys[::-1]
    _, first_in_rev = np.unique(rev, return_index=True)
    return len(keys) - 1 - first_in_rev


@dataclasses.dataclass
class Truth:
    t: np.ndarray               # s since mission start (utime / 1e6), strictly increasing
    position: np.ndarray        # (N, 3) NED, m
    attitude: np.ndarray        # (N, 3) roll, pitch, yaw, rad
    velocity_world: np.ndarray  # (N, 3)
    velocity_body: np.ndarray   # (N, 3)
    angular_rate: np.ndarray    # (N, 3)

    @staticmethod
    def from_messages(messages) -> "Truth":
        if not messages:
            raise ValueError("no SIM_TRUTH messages in the log: cannot evaluate against truth")
        rows = {}
        for m in messages:  # last one wins on a repeated utime
            rows[m.utime] = m
        keys = sorted(rows)
        ms = [rows[k] for k in keys]
        return Truth(
            t=np.array(keys, dtype=float) * 1e-6,
            position=np.array([m.position for m in ms], dtype=float),
            attitude=np.array([m.attitude for m in ms], dtype=float),
            velocity_world=np.array([m.velocity_world for m in ms], dtype=float),
            velocity_body=np.array([m.velocity_body for m in ms], dtype=float),
            angular_rate=np.array([m.angular_rate for m in ms], dtype=float))

    @staticmethod
    def from_channel(ch) -> "Truth":
        """From SIM_TRUTH's columns (logs/reader.py): the same values as from_messages of
        its messages, without a Python object per message."""
        c = ch.columns()
        if len(c["utime"]) == 0:
            raise ValueError("no SIM_TRUTH messages in the log: cannot evaluate against truth")
        k = last_of_each(c["utime"])
        return Truth(
            t=c["utime"][k].astype(float) * 1e-6,
            position=c["position"][k].astype(float), attitude=c["attitude"][k].astype(float),
            velocity_world=c["velocity_world"][k].astype(float),
            velocity_body=c["velocity_body"][k].astype(float),
            angular_rate=c["angular_rate"][k].astype(float))

    def covers(self, t) -> np.ndarray:
        """Mask of the query times inside the truth's time span (no extrapolation)."""
        t = np.asarray(t, dtype=float)
        return (t >= self.t[0]) & (t <= self.t[-1])

    def at(self, t) -> "Truth":
        """Truth interpolated at times `t` (s); times outside the span are clamped to
        its ends, so callers mask with `covers` first."""
        t = np.asarray(t, dtype=float)
        lin = lambda y: np.column_stack([np.interp(t, self.t, y[:, i]) for i in range(y.shape[1])])
        unwrapped = np.unwrap(self.attitude, axis=0)
        att = wrap_angle(lin(unwrapped))
        return Truth(t=t, position=lin(self.position), attitude=att,
                     velocity_world=lin(self.velocity_world),
                     velocity_body=lin(self.velocity_body), angular_rate=lin(self.angular_rate))


def rotation_body_to_world(attitude) -> np.ndarray:
    """R(roll, pitch, yaw) for ZYX Euler angles: v_world = R v_body. Shape (..., 3, 3)."""
    a = np.asarray(attitude, dtype=float)
    cr, sr = np.cos(a[..., 0]), np.sin(a[..., 0])
    cp, sp = np.cos(a[..., 1]), np.sin(a[..., 1])
    cy, sy = np.cos(a[..., 2]), np.sin(a[..., 2])
    R = np.empty(a.shape[:-1] + (3, 3))
    R[..., 0, 0] = cy * cp
    R[..., 0, 1] = cy * sp * sr - sy * cr
    R[..., 0, 2] = cy * sp * cr + sy * sr
    R[..., 1, 0] = sy * cp
    R[..., 1, 1] = sy * sp * sr + cy * cr
    R[..., 1, 2] = sy * sp * cr - cy * sr
    R[..., 2, 0] = -sp
    R[..., 2, 1] = cp * sr
    R[..., 2, 2] = cp * cr
    return R


def quaternion_from_euler(attitude) -> np.ndarray:
    """Hamilton quaternion (qx, qy, qz, qw) of ZYX Euler angles, shape (..., 4)."""
    a = np.asarray(attitude, dtype=float) * 0.5
    cr, sr = np.cos(a[..., 0]), np.sin(a[..., 0])
    cp, sp = np.cos(a[..., 1]), np.sin(a[..., 1])
    cy, sy = np.cos(a[..., 2]), np.sin(a[..., 2])
    qw = cr * cp * cy + sr * sp * sy
    qx = sr * cp * cy - cr * sp * sy
    qy = cr * sp * cy + sr * cp * sy
    qz = cr * cp * sy - sr * sp * cy
    return np.stack([qx, qy, qz, qw], axis=-1)
