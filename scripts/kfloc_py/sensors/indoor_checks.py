"""Generator verification of the indoor sensors (issue 6): wheel odometry and the laser
range finder, from a log alone and the resolved scenario it carries (SIM_SCENARIO).

Odometry (sensors/include/kfloc/sensors/wheel_odometry.hpp): per message and wheel the
encoder travel is  delta = d / (1 + e) + n + slip + tick error, n ~ N(0, k^2 |d|) with
correlation rho between the wheels. Checked on the intervals without slip:
  wheel scale     sum(delta sign d) / sum(|d|) against 1 / (1 + e)  (weighted LS)
  wheel noise k   sd of u = (delta - d / (1 + e)) / sqrt(k^2 |d| + q^2 / 6) against 1
  correlation     corr(u_l, u_r) against rho (Fisher z interval)
  slip rate       slips against sum of p0 + p_turn |omega| (Poisson-binomial, normal)
  clean vs truth  (d_l + d_r) / 2 and (d_r - d_l) / b_true against the truth's motion
LRF (sensors/include/kfloc/sensors/lrf.hpp): visibility is recomputed here from the
truth, the walls and the field of view (an independent implementation of the line of
sight), and then
  miss rate       1 - detected / visible (binomial), no detection of a hidden landmark
  false rate      false detections per scan (Poisson)
  noise           range error / (sigma0 + k d) for near and far halves, bearing sigma,
                  range-bearing correlation, mean.
"""
from __future__ import annotations

import numpy as np
from scipy import stats as sps

from ..common import stats
from ..logs.truth import Truth, wrap_angle
from . import kinds, samples
from .checks import US, Check, proportion_ci_text


def _robot(scenario: dict) -> dict:
    return scenario.get("robot") or {}


def _fisher_interval(rho: float, n: int, alpha: float):
    half = sps.norm.ppf(1 - alpha / 2) / np.sqrt(max(n - 3, 1))
    z = np.arctanh(np.clip(rho, -0.999999, 0.999999))
    return float(np.tanh(z - half)), float(np.tanh(z + half))


# --- odometry ------------------------------------------------------------------

def odometry_checks(s, d, scenario: dict, truth: Truth | None, messages) -> list:
    """`s`: the SensorSeries of the odometry (value = published delta_left, delta_right);
    `messages`: the SENSOR_ODOMETRY messages by seq (for dt, velocity, yaw rate)."""
    spec, robot = d.raw, _robot(scenario)
    ok = s.has_noise
    if not ok.any():
        return []
    b_nom = float(robot.get("track", 0.5))
    radius = float(robot.get("wheel_radius", 0.1))
    b_true = b_nom * (1.0 + float(spec.get("track_error", 0.0)))
    e = np.asarray(spec.get("wheel_radius_error", [0.0, 0.0]), float)
    k = np.asarray((spec.get("noise") or {}).get("k", [0.0, 0.0]), float)
    rho = float((spec.get("noise") or {}).get("correlation", 0.0))
    slip = spec.get("slip") or {}
    ticks = int(spec.get("ticks_per_revolution", 0))
    q = 2 * np.pi * radius / ticks if ticks > 0 else 0.0
    dt = np.array([messages[q_].dt for q_ in s.seq[ok]])
    clean, meas, outl = s.clean[ok], s.measured[ok], s.outlier[ok]
    out = []

    # The published velocity and yaw rate follow from the travel with the NOMINAL geometry.
    m_ok = [messages[q_] for q_ in s.seq[ok]]
    v_pub = np.array([m.velocity for m in m_ok])
    w_pub = np.array([m.yaw_rate for m in m_ok])
    dev = max(np.max(np.abs(v_pub - 0.5 * (meas[:, 0] + meas[:, 1]) / dt)),
              np.max(np.abs(w_pub - (meas[:, 1] - meas[:, 0]) / (b_nom * dt))))
    out.append(Check(s.name, "velocity, yaw_rate == travel / dt", float(dev), 0.0, len(dt), "bound",
                     (0.0, 1e-9), "", "nominal track and the measured wheel travel"))

    moving = np.all(np.abs(clean) > 1e-4, axis=1) & ~outl
    n = int(moving.sum())
    if n < 30:
        return out + [Check.info(s.name, "wheel noise", np.nan, None, n, note="fewer than 30 moving intervals")]
    for w, wheel in enumerate(("left", "right")):
        dw, mw = clean[moving, w], meas[moving, w]
        c_designed = 1.0 / (1.0 + e[w])
        sum_abs = np.sum(np.abs(dw))
        c_hat = float(np.sum(mw * np.sign(dw)) / sum_abs)
        sd = np.sqrt(k[w] ** 2 * sum_abs + n * q * q / 6.0) / sum_abs
        out.append(Check(s.name, f"wheel scale {wheel}", c_hat, c_designed, n, "normal",
                         lambda a, c=c_designed, sd=sd: stats.mean_interval(c, sd, 1, a), "",
                         f"1 / (1 + radius error {e[w]:g}); weighted LS over {sum_abs:.1f} m"))
    var = k[None, :] ** 2 * np.abs(clean[moving]) + q * q / 6.0
    u = (meas[moving] - clean[moving] / (1.0 + e[None, :])) / np.sqrt(var)
    for w, wheel in enumerate(("left", "right")):
        if k[w] <= 0:
            continue
        ratio = float(np.std(u[:, w], ddof=1))
        out.append(Check(s.name, f"wheel noise k {wheel}", k[w] * ratio, k[w], n, "chi2",
                         lambda a, kk=k[w], n=n: tuple(kk * v for v in stats.sigma_interval(1.0, n, a)),
                         "sqrt(m)", "sigma of a wheel's travel over 1 m; ticks included"))
    if k.min() > 0:
        r = float(np.corrcoef(u[:, 0], u[:, 1])[0, 1])
        sl, sr = k[0] * np.sqrt(np.abs(clean[moving, 0])), k[1] * np.sqrt(np.abs(clean[moving, 1]))
        r_designed = float(np.mean(rho * sl * sr / np.sqrt(var[:, 0] * var[:, 1])))
        out.append(Check(s.name, "wheel noise correlation", r, r_designed, n, "normal",
                         lambda a, r0=r_designed, n=n: _fisher_interval(r0, n, a), "",
                         "off-diagonal term of the motion noise (Fisher z)"))

    # Slip events: every interval in which the wheels moved can slip.
    p0, pt = float(slip.get("probability", 0.0)), float(slip.get("turn_probability", 0.0))
    can = np.any(np.abs(clean) > 0, axis=1)
    omega = (clean[can, 1] - clean[can, 0]) / (b_true * dt[can])
    p = np.minimum(1.0, p0 + pt * np.abs(omega))
    if p.sum() > 0:
        N, expected, sd = int(can.sum()), float(p.sum()), float(np.sqrt(np.sum(p * (1 - p))))
        count = int(outl[can].sum())
        out.append(Check(s.name, "slip rate", count / N, expected / N, N, "normal",
                         lambda a, m=expected, sd=sd, N=N: tuple(v / N for v in stats.mean_interval(m, sd, 1, a)),
                         "", f"{count} slips; p = {p0:g} + {pt:g} |omega|; 95% CI {proportion_ci_text(count, N)}"))

    if truth is not None:
        t1 = s.utime[ok] * US
        t0 = t1 - dt
        inside = truth.covers(t0) & truth.covers(t1)
        if inside.sum() > 10:
            a, b = truth.at(t0[inside]), truth.at(t1[inside])
            dist = np.linalg.norm(b.position[:, :2] - a.position[:, :2], axis=1)
            dth = wrap_angle(b.attitude[:, 2] - a.attitude[:, 2])
            c_in = clean[inside]
            rms_d = float(np.sqrt(np.mean((0.5 * np.abs(c_in.sum(axis=1)) - dist) ** 2)))
            rms_th = float(np.sqrt(np.mean(((c_in[:, 1] - c_in[:, 0]) / b_true - dth) ** 2)))
            out.append(Check(s.name, "clean travel vs truth", rms_d, 0.0, int(inside.sum()), "bound",
                             (0.0, 5e-6), "m", "rms of (d_l + d_r) / 2 - |truth displacement|"))
            out.append(Check(s.name, "clean heading change vs truth", rms_th, 0.0, int(inside.sum()),
                             "bound", (0.0, 2e-5), "rad", "(d_r - d_l) / true track vs truth yaw change"))
    return out


# --- LRF -----------------------------------------------------------------------

def _segments_intersect(p0, p1, walls):
    """Closed-segment intersection of the beams p0[i] -> p1[i] (M x 2) with every wall
    (W x 2 x 2): (M, W) booleans; touching and collinear overlap count (as the driver)."""
    eps = 1e-12

    def orient(a, b, c):
        return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])

    def on(a, b, c):
        return ((np.minimum(a[..., 0], b[..., 0]) - eps <= c[..., 0]) & (c[..., 0] <= np.maximum(a[..., 0], b[..., 0]) + eps)
                & (np.minimum(a[..., 1], b[..., 1]) - eps <= c[..., 1]) & (c[..., 1] <= np.maximum(a[..., 1], b[..., 1]) + eps))

    A, B = p0[:, None, :], p1[:, None, :]
    C, D = walls[None, :, 0, :], walls[None, :, 1, :]
    sgn = lambda v: np.where(v > eps, 1, np.where(v < -eps, -1, 0))
    d1, d2 = sgn(orient(C, D, A)), sgn(orient(C, D, B))
    d3, d4 = sgn(orient(A, B, C)), sgn(orient(A, B, D))
    proper = (d1 * d2 < 0) & (d3 * d4 < 0)
    touch = (((d1 == 0) & on(C, D, A)) | ((d2 == 0) & on(C, D, B))
             | ((d3 == 0) & on(A, B, C)) | ((d4 == 0) & on(A, B, D)))
    return proper | touch


def visible(scenario: dict, spec: dict, position, heading):
    """(ids, ranges, bearings) of the landmarks the LRF sees from one pose."""
    world = scenario.get("world") or {}
    marks = world.get("landmarks") or []
    ids = np.array([int(m["id"]) for m in marks])
    pts = np.array([m["position"] for m in marks], float)
    walls = np.array(world.get("walls") or [], float).reshape(-1, 2, 2)
    rel = pts - np.asarray(position, float)[None, :]
    rng = np.linalg.norm(rel, axis=1)
    brg = wrap_angle(np.arctan2(rel[:, 1], rel[:, 0]) - heading)
    fov = np.radians(float(spec.get("fov_deg", 270.0)))
    keep = ((rng >= float(spec.get("min_range", 0.0))) & (rng <= float(spec.get("max_range", 30.0)))
            & (np.abs(brg) <= 0.5 * fov))
    if keep.any() and len(walls):
        idx = np.where(keep)[0]
        blocked = _segments_intersect(np.repeat(np.asarray(position, float)[None, :], len(idx), 0),
                                      pts[idx], walls).any(axis=1)
        keep[idx[blocked]] = False
    return ids[keep], rng[keep], brg[keep]


def load_lrf(log):
    """Scans joined with their annotation by seq: a list of dicts, and the SensorSeries
    the generic timing, dropout and latency checks take."""
    meas, noise = log.channel(kinds.sensor_channel("lrf")), log.channel(kinds.noise_channel("lrf"))
    if meas is None:
        return [], None
    by_seq, dropout_seq, no_truth_seq = samples.split_annotations(
        noise.messages if noise is not None else [])
    scans = []
    for ts, m in zip(meas.timestamps, meas.messages):
        nm = by_seq.get(m.seq)
        scans.append({"utime": m.utime, "seq": m.seq, "receive": ts, "msg": m, "noise": nm})
    scans.sort(key=lambda r: r["seq"])
    N = len(scans)
    s = samples.SensorSeries(
        name="lrf", utime=np.array([r["utime"] for r in scans], np.int64),
        seq=np.array([r["seq"] for r in scans], np.int64),
        receive_us=np.array([r["receive"] for r in scans], np.int64),
        value=np.zeros((N, 0)), has_noise=np.array([r["noise"] is not None for r in scans], bool),
        clean=np.zeros((N, 1)), measured=np.zeros((N, 0)), error=np.zeros((N, 0)),
        gaussian=np.zeros((N, 0)), correlated=np.zeros((N, 0)), bias=np.zeros((N, 0)),
        outlier=np.array([bool(r["noise"] and r["noise"].outlier) for r in scans], bool),
        latency=np.array([r["noise"].latency if r["noise"] else np.nan for r in scans]))
    s.noise_only = len(set(by_seq) - {r["seq"] for r in scans})
    s.dropout_seq, s.no_truth_seq = dropout_seq, no_truth_seq
    s.annotated = noise is not None
    return scans, s


def lrf_checks(scans, s, d, scenario: dict, truth: Truth | None) -> list:
    spec = d.raw
    noise = spec.get("noise") or {}
    s0, k = float(noise.get("range_sigma", 0.0)), float(noise.get("range_slope", 0.0))
    sb = np.radians(float(noise.get("bearing_sigma_deg", 0.0)))
    rho = float(noise.get("correlation", 0.0))
    qr = float(spec.get("range_resolution", 0.0))
    qb = np.radians(float(spec.get("bearing_resolution_deg", 0.0)))
    known = bool(spec.get("known_ids", True))
    p_miss = float(spec.get("miss_probability", 0.0))
    lam = float((spec.get("false_detections") or {}).get("rate", 0.0))
    out = []

    # Annotation: one (range, bearing) pair per observation, equal to the published one.
    dev, bad_ids, n_obs = 0.0, 0, 0
    rows = []  # (scan index, id, clean r, clean b, error r, error b) of true detections
    false_per_scan = []
    for i, sc in enumerate(scans):
        nm, obs = sc["noise"], sc["msg"].observations
        if nm is None:
            continue
        if nm.n != 2 * len(obs):
            dev = np.inf
            continue
        meas = np.asarray(nm.measured).reshape(-1, 2)
        clean = np.asarray(nm.clean).reshape(-1, 2)
        err = np.asarray(nm.error).reshape(-1, 2)
        pub = np.array([[o.range, o.bearing] for o in obs]).reshape(-1, 2)
        if len(obs):
            dev = max(dev, float(np.max(np.abs(pub - meas))))
        n_false = 0
        for j, o in enumerate(obs):
            n_obs += 1
            if np.isnan(clean[j, 0]):
                n_false += 1
                bad_ids += o.landmark_id != -1
            else:
                bad_ids += (o.landmark_id < 1) if known else (o.landmark_id != -1)
                rows.append((i, o.landmark_id, clean[j, 0], clean[j, 1], err[j, 0], err[j, 1]))
        false_per_scan.append(n_false)
    out.append(Check(s.name, "published == measured", float(dev), 0.0, n_obs, "bound", (0.0, 1e-9), "",
                     "observations of SENSOR_LRF vs SIM_NOISE_LRF pairs, by seq"))
    out.append(Check(s.name, "ids as configured", float(bad_ids), 0.0, n_obs, "bound", (0.0, 0.0), "",
                     "known_ids: true ids >= 1, false detections -1" if known else "known_ids false: all -1"))

    # False detections per scan: Poisson(lambda).
    F, N = int(np.sum(false_per_scan)), len(false_per_scan)
    if N:
        out.append(Check(s.name, "false detections per scan", F / N, lam, N, "poisson",
                         lambda a, lam=lam, N=N: (sps.poisson.ppf(a / 2, lam * N) / N,
                                                  sps.poisson.ppf(1 - a / 2, lam * N) / N),
                         "", f"{F} false detections in {N} scans"))

    if rows:
        r = np.array(rows)
        dist, er, eb = r[:, 2], r[:, 4], r[:, 5]
        sig_r = np.sqrt((s0 + k * dist) ** 2 + qr * qr / 12.0)
        sig_b = np.sqrt(sb * sb + qb * qb / 12.0)
        ur = er / sig_r
        n = len(ur)
        out.append(Check(s.name, "range error mean / sigma", float(np.mean(ur)), 0.0, n, "normal",
                         lambda a, n=n: stats.mean_interval(0.0, 1.0, n, a), "", "normalised by sigma0 + k d"))
        median = float(np.median(dist))
        for label, sel in ((f"near (d < {median:.1f} m)", dist < median), (f"far (d >= {median:.1f} m)", dist >= median)):
            m = int(sel.sum())
            if m < 30:
                continue
            designed = float(np.sqrt(np.mean(sig_r[sel] ** 2)))
            ratio = float(np.std(ur[sel], ddof=1))
            out.append(Check(s.name, f"range sigma {label}", designed * ratio, designed, m, "chi2",
                             lambda a, dsg=designed, m=m: tuple(dsg * v for v in stats.sigma_interval(1.0, m, a)),
                             "m", f"sigma_r = {s0:g} + {k:g} d; mean d {np.mean(dist[sel]):.1f} m"))
        if sb > 0:
            out.append(Check(s.name, "bearing sigma", float(np.std(eb, ddof=1)), float(sig_b), n, "chi2",
                             lambda a, sg=float(sig_b), n=n: stats.sigma_interval(sg, n, a), "rad"))
            rr = float(np.corrcoef(ur, eb / sig_b)[0, 1])
            r0 = rho * (s0 + k * dist) * sb / (sig_r * sig_b)
            out.append(Check(s.name, "range-bearing correlation", rr, float(np.mean(r0)), n, "normal",
                             lambda a, r0=float(np.mean(r0)), n=n: _fisher_interval(r0, n, a), "",
                             "off-diagonal term of the observation covariance"))

    # Misses: visibility recomputed from the truth at each scan's measurement time.
    if truth is not None and scans:
        t = np.array([sc["utime"] for sc in scans]) * US
        inside = truth.covers(t)
        at = truth.at(t[inside])
        index = np.where(inside)[0]
        V = D = hidden = 0
        by_scan = {}
        for row in rows:
            by_scan.setdefault(int(row[0]), []).append(row)
        for j, i in enumerate(index):
            ids, rng, brg = visible(scenario, spec, at.position[j, :2], at.attitude[j, 2])
            V += len(ids)
            for row in by_scan.get(int(i), []):
                match = np.abs(rng - row[2]) < 1e-6
                if match.any():
                    D += 1
                else:
                    hidden += 1
        if V:
            out.append(Check(s.name, "miss rate", 1.0 - D / V, p_miss, V, "binomial",
                             lambda a, p=p_miss, V=V: stats.rate_acceptance(p, V, a), "",
                             f"{V - D} of {V} visible landmarks missed; 95% CI {proportion_ci_text(V - D, V)}"))
            out.append(Check(s.name, "detections of hidden landmarks", float(hidden), 0.0, D + hidden,
                             "bound", (0.0, max(1.0, 1e-3 * (D + hidden))), "",
                             "line of sight, field of view and range recomputed from the truth"))
    return out
