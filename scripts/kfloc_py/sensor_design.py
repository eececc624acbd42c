"""The designed sensor parameters of a scenario, read from SIM_SCENARIO's resolved YAML.

This module is the only place that knows the key names of the scenario's `sensors:`
section (config/underwater.yaml, config/presets/*.yaml, docs/sensors.md); the
verification and the Cramer-Rao bound work on `SensorDesign` only.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import yaml


@dataclasses.dataclass
class SensorDesign:
    name: str
    period: float                     # nominal sample period, s
    jitter_sigma: float = 0.0         # sd of the per-sample period perturbation, s
    latency: float = 0.0              # constant publication delay, s
    sound_speed: float = 0.0          # > 0: acoustic, latency += range / sound_speed
    noise_cov: np.ndarray | None = None   # white Gaussian covariance (n x n)
    correlated_sigma: np.ndarray | None = None  # sd of the t_gap term per channel
    t_gap: float = 0.0
    shared: str | None = None         # name of a correlated term shared by several sensors
    outlier_probability: float = 0.0
    bias_constant: np.ndarray | None = None
    bias_gm_sigma: np.ndarray | None = None   # stationary sd of the Gauss-Markov bias
    bias_gm_tau: float = 0.0
    scale_factor: float = 0.0         # relative, e.g. 0.003 for 0.3 % of the value
    resolution: float = 0.0           # quantization step of the published value
    dropout_probability: float = 0.0
    beacon_position: np.ndarray | None = None  # range sensors: the beacon (NED, m)
    raw: dict = dataclasses.field(default_factory=dict)

    @property
    def dim(self) -> int:
        return 0 if self.noise_cov is None else self.noise_cov.shape[0]


def _get(d: dict, *names, default=None):
    """The first of several accepted spellings of a key."""
    for n in names:
        if isinstance(d, dict) and n in d and d[n] is not None:
            return d[n]
    return default


def _matrix(value, dim_hint: int | None = None) -> np.ndarray | None:
    """A covariance given as a full matrix, a list of sigmas (diagonal) or one sigma."""
    if value is None:
        return None
    a = np.asarray(value, dtype=float)
    if a.ndim == 2:
        return a
    if a.ndim == 1:
        return np.diag(a ** 2)
    n = dim_hint or 1
    return np.eye(n) * float(a) ** 2


def _vector(value, n: int) -> np.ndarray:
    if value is None:
        return np.zeros(n)
    a = np.asarray(value, dtype=float)
    return np.full(n, float(a)) if a.ndim == 0 else a


def _noise_covariance(spec: dict) -> np.ndarray | None:
    noise = _get(spec, "noise", "gaussian", default={})
    if not isinstance(noise, dict):
        return _matrix(noise)
    cov = _get(noise, "covariance", "cov")
    if cov is not None:
        return _matrix(cov)
    return _matrix(_get(noise, "sigma", "sigmas", "std"))


def parse_sensor(name: str, spec: dict, scenario: dict) -> SensorDesign:
    cov = _noise_covariance(spec)
    n = cov.shape[0] if cov is not None else 1
    corr = _get(spec, "correlated", default={}) or {}
    outl = _get(spec, "outliers", "outlier", default={}) or {}
    bias = _get(spec, "bias", default={}) or {}
    gm = _get(bias, "gauss_markov", "markov", default={}) if isinstance(bias, dict) else {}
    lat = _get(spec, "latency", default=0.0)
    sound = 0.0
    if isinstance(lat, dict):
        sound = float(_get(lat, "sound_speed", default=0.0))
        lat = float(_get(lat, "constant", "fixed", "seconds", default=0.0))
    d = SensorDesign(
        name=name,
        period=float(_get(spec, "period", default=float("nan"))),
        jitter_sigma=float(_get(spec, "jitter_sigma", "sigma_t", default=0.0)),
        latency=float(lat),
        sound_speed=float(_get(spec, "sound_speed", default=sound)),
        noise_cov=cov,
        correlated_sigma=_vector(_get(corr, "sigma"), n),
        t_gap=float(_get(corr, "t_gap", default=0.0)),
        shared=_get(corr, "shared"),
        outlier_probability=float(_get(outl, "probability", default=0.0)),
        bias_constant=_vector(_get(bias, "constant") if isinstance(bias, dict) else bias, n),
        bias_gm_sigma=_vector(_get(gm, "sigma") if gm else None, n),
        bias_gm_tau=float(_get(gm, "tau", default=0.0) if gm else 0.0),
        scale_factor=float(_get(spec, "scale_factor", default=0.0)),
        resolution=float(_get(spec, "resolution", default=0.0)),
        dropout_probability=float(_get(spec, "dropout_probability", "dropout", default=0.0)),
        raw=spec)
    beacon = _beacon_position(name, spec, scenario)
    if beacon is not None:
        d.beacon_position = beacon
    return d


def _beacon_position(name: str, spec: dict, scenario: dict):
    pos = _get(spec, "beacon", "beacon_position", "position")
    if pos is not None:
        return np.asarray(pos, dtype=float)
    beacons = _get(scenario, "beacons", default=None)
    if beacons is None or not name.startswith("range"):
        return None
    idx = int(name[len("range"):]) - 1
    if isinstance(beacons, dict):
        b = beacons.get(name) or beacons.get(idx + 1)
    else:
        b = beacons[idx] if 0 <= idx < len(beacons) else None
    if isinstance(b, dict):
        b = _get(b, "position", "ned")
    return None if b is None else np.asarray(b, dtype=float)


def parse_scenario(resolved_yaml: str) -> dict:
    return yaml.safe_load(resolved_yaml) or {}


def sensor_designs(scenario: dict) -> dict:
    """name -> SensorDesign for every sensor of the scenario's `sensors:` mapping."""
    sensors = scenario.get("sensors") or {}
    out = {}
    for name, spec in sensors.items():
        if isinstance(spec, dict) and spec.get("enabled", True):
            out[str(name)] = parse_sensor(str(name), spec, scenario)
    return out


def estimator_process_noise(scenario: dict):
    """White-acceleration spectral density sigma (m/s^2/sqrt(Hz)) of the underwater
    estimator's velocity random walk, if the scenario names one."""
    for key in ("estimator", "estimators", "filters"):
        sec = scenario.get(key)
        cands = sec.values() if isinstance(sec, dict) and "process_noise" not in sec else [sec]
        for c in cands if sec else []:
            if isinstance(c, dict):
                pn = c.get("process_noise")
                if isinstance(pn, dict):
                    v = _get(pn, "acceleration_sigma", "accel_sigma", "velocity_random_walk", "sigma_a")
                    if v is not None:
                        return float(v)
                elif pn is not None:
                    return float(pn)
    return None
