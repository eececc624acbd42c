"""TUM trajectory files (one pose per line: `timestamp tx ty tz qx qy qz qw`, the
format of the TUM RGB-D benchmark that evo reads with `evo_ape tum`).

Truth is written at exactly the estimate's timestamps (interpolated like the
evaluation does), with the same decimal text, so evo's nearest-timestamp association
pairs every estimate with the truth it was evaluated against and
`evo_ape tum truth.tum est.tum` reproduces our position RMSE (evo's default pose
relation is the translation part; no alignment unless -a is given).

Each estimate's orientation is the attitude it published (estimate_t.attitude: under
water the AHRS attitude the filter holds, indoors the heading state), so evo's rotation
error (`evo_ape tum -r angle_deg`) measures what a user of the estimate would get.
"""
from __future__ import annotations

import pathlib

import numpy as np

from ..logs.truth import quaternion_from_euler


def format_rows(t_s, position, quat) -> str:
    lines = []
    for t, p, q in zip(t_s, position, quat):
        lines.append(f"{t:.6f} {p[0]:.9f} {p[1]:.9f} {p[2]:.9f} {q[0]:.9f} {q[1]:.9f} {q[2]:.9f} {q[3]:.9f}")
    return "\n".join(lines) + "\n"


def write(path, t_s, position, attitude):
    pathlib.Path(path).write_text(format_rows(t_s, position, quaternion_from_euler(attitude)))


def read(path):
    """(timestamps, positions, quaternions) of a TUM file (comments start with #)."""
    rows = [l.split() for l in pathlib.Path(path).read_text().splitlines() if l.strip() and not l.startswith("#")]
    a = np.array(rows, dtype=float).reshape(-1, 8)
    return a[:, 0], a[:, 1:4], a[:, 4:8]


def ape_translation_rmse(truth_path, est_path) -> float:
    """The translation APE RMSE that `evo_ape tum truth est` computes, for files whose
    timestamps match exactly (as ours do): sqrt(mean |p_est - p_truth|^2)."""
    t1, p1, _ = read(truth_path)
    t2, p2, _ = read(est_path)
    common, i1, i2 = np.intersect1d(t1, t2, return_indices=True)
    if len(common) == 0:
        raise ValueError("no common timestamps")
    return float(np.sqrt(np.mean(np.sum((p2[i2] - p1[i1]) ** 2, axis=1))))
