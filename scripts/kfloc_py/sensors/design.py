"""The designed sensor parameters of a scenario, read from SIM_SCENARIO's resolved YAML.

This module is the only place that knows the key names of the scenario's `sensors:`
section (config/underwater.yaml, config/presets/*.yaml, docs/sensors.md) that all sensors
share; the verification and the Cramer-Rao bound work on `SensorDesign`. The keys of the
indoor sensors alone (wheel errors, slip, LRF visibility) are read by the indoor checks
from `SensorDesign.raw`.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import yaml

from . import kinds


@dataclasses.dataclass
class SensorDesign:
    name: str
    period: float                     # nominal sample period, s
    jitter_sigma: float = 0.0         # sd of the per-sample period perturbation, s
    latency: float = 0.0              # constant publication delay, s
    sound_speed: float = 0.0          # > 0: acoustic, latency += range / sound_speed
    noise_cov: np.ndarray | None = None   # white Gaussian covariance (n x n)
    relative_sigma: float = 0.0       # + N(0, (k |clean|)^2) per channel, |clean| the vector norm
    correlated_sigma: np.ndarray | None = None  # sd of the t_gap term per channel
    t_gap: float = 0.0
    shared: str | None = None         # group whose sensors share one correlated draw
    outlier_probability: float = 0.0
    bias_constant: np.ndarray | None = None   # the mean of the unit's constant bias
    bias_constant_sigma: np.ndarray | None = None  # its sd over units, drawn once per run
    bias_gm_sigma: np.ndarray | None = None   # stationary sd of the Gauss-Markov bias
    bias_gm_tau: float = 0.0
    scale_factor: float = 0.0         # relative, e.g. 0.003 for 0.3 % of the value (mean)
    scale_factor_sigma: float = 0.0   # sd over units of the scale factor, drawn once per run
    resolution: np.ndarray | None = None  # quantization step per channel, 0 = none
    dropout_probability: float = 0.0
    beacon_position: np.ndarray | None = None  # ranges: the beacon; usbl: the transceiver (NED, m)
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


def _noise_covariance(spec: dict, dim: int | None = None) -> np.ndarray | None:
    """`dim`: the sensor's number of channels, which a single sigma applies to each of (the
    datasheet DVL's `sigma: 0.0085` is 0.0085 on u, v and w)."""
    noise = _get(spec, "noise", "gaussian", default={})
    if not isinstance(noise, dict):
        return _matrix(noise, dim)
    cov = _get(noise, "covariance", "cov")
    if cov is not None:
        return _matrix(cov, dim)
    return _matrix(_get(noise, "sigma", "sigmas", "std"), dim)


def parse_sensor(name: str, spec: dict, scenario: dict) -> SensorDesign:
    """One sensor section as the drivers write it into the resolved scenario
    (scenario/src/sensor_params.cpp `to_yaml`, docs/sensors.md)."""
    noise = _get(spec, "noise", default={}) or {}
    kind = kinds.find_kind(name)
    cov = _noise_covariance(spec, kind.dimension if kind is not None else None)
    n = cov.shape[0] if cov is not None else len(_get(spec, "channels", default=[0]))
    corr = _get(spec, "correlated", default={}) or {}
    outl = _get(spec, "outliers", default={}) or {}
    bias = _get(spec, "bias", default={}) or {}
    time_of_flight = bool(_get(spec, "time_of_flight", default=False))
    shared = None
    if _get(corr, "shared", default=False):
        # the drivers' default group: the kind (all ranges share one)
        shared = str(_get(corr, "group", default=kind.name if kind else name))
    d = SensorDesign(
        name=name,
        period=float(_get(spec, "period", default=float("nan"))),
        jitter_sigma=float(_get(spec, "jitter_sigma", default=0.0)),
        latency=float(_get(spec, "latency", default=0.0)),
        sound_speed=float(_get(scenario, "sound_speed", default=1500.0)) if time_of_flight else 0.0,
        noise_cov=cov,
        relative_sigma=float(_get(noise, "relative_sigma", default=0.0)) if isinstance(noise, dict) else 0.0,
        correlated_sigma=_vector(_get(corr, "sigma"), n),
        t_gap=float(_get(corr, "t_gap", default=1.0)),
        shared=shared,
        outlier_probability=float(_get(outl, "probability", default=0.0)),
        bias_constant=_vector(_get(bias, "constant"), n),
        bias_constant_sigma=_vector(_get(bias, "constant_sigma"), n),
        bias_gm_sigma=_vector(_get(bias, "gauss_markov_sigma"), n),
        bias_gm_tau=float(_get(bias, "gauss_markov_tau", default=0.0)),
        scale_factor=float(_get(spec, "scale_factor", default=0.0)),
        scale_factor_sigma=float(_get(spec, "scale_factor_sigma", default=0.0)),
        resolution=_vector(_get(spec, "resolution"), n),
        dropout_probability=float(_get(spec, "dropout_probability", default=0.0)),
        raw=spec)
    d.beacon_position = _beacon_position(name, scenario)
    return d


def _beacon_position(name: str, scenario: dict):
    """The fixed point the sensor measures from (a range's beacon, the USBL's transceiver:
    sensors/kinds.py), None for a sensor measured from nothing fixed or not found."""
    kind = kinds.find_kind(name)
    return None if kind is None or kind.anchor is None else kind.anchor(name, scenario)


def parse_scenario(resolved_yaml: str) -> dict:
    return yaml.safe_load(resolved_yaml) or {}


def sensor_designs(scenario: dict) -> dict:
    """name -> SensorDesign for every sensor of the scenario's `sensors:` mapping."""
    sensors = scenario.get("sensors") or {}
    out = {}
    for name, spec in sensors.items():  # also holds preset, resolved_from, outliers: skip
        if isinstance(spec, dict) and "period" in spec:
            out[str(name)] = parse_sensor(str(name), spec, scenario)
    return out


def sensor_preset(scenario: dict) -> str:
    """The scenario's sensor preset (`sensors.preset`, or `sensors.resolved_from` in a
    resolved scenario), "" when it names none."""
    sensors = scenario.get("sensors") if isinstance(scenario.get("sensors"), dict) else {}
    preset = str(sensors.get("preset") or "")
    return str(sensors.get("resolved_from") or "") if preset == "none" else preset


def estimator_section(scenario: dict) -> str:
    """The estimator section that runs by default (as the C++ choose_estimator_section):
    the one whose `tuned_for` names the sensor preset, else `estimator`."""
    preset = sensor_preset(scenario)
    for key, section in scenario.items():
        if (preset and isinstance(section, dict) and "model" in section
                and section.get("tuned_for") == preset):
            return str(key)
    return "estimator"


def estimator_process_noise(scenario: dict):
    """The underwater estimator's white-acceleration spectral density Sa (3x3, body
    axes, m^2/s^3) from `process.acceleration_noise` of the estimator section that runs
    (estimator_section; a list of sigmas or a matrix, like every covariance in the
    configuration), or None."""
    est = scenario.get(estimator_section(scenario))
    if not isinstance(est, dict):
        return None
    proc = est.get("process")
    if not isinstance(proc, dict) or proc.get("acceleration_noise") is None:
        return None
    return _matrix(proc["acceleration_noise"], 3)


def estimator_turn_noise(scenario: dict) -> np.ndarray:
    """`process.turn_noise` k (m/s^(1/2)) per body axis of the estimator section that runs (a
    scalar is the same k on every axis), zeros without one: the turn term
    K (|w|^2 I - w w') K, K = diag(k), of its acceleration density (docs/models.md)."""
    est = scenario.get(estimator_section(scenario))
    proc = est.get("process") if isinstance(est, dict) else None
    if not isinstance(proc, dict) or proc.get("turn_noise") is None:
        return np.zeros(3)
    return np.broadcast_to(np.asarray(proc["turn_noise"], dtype=float), (3,)).copy()
