"""The kinds of sensor kfloc simulates and every fact about a kind that the Python tools
use, in one table: names, message, channels, and the kind's measurement model at the truth
(for the generator check) and its Jacobian (for the Cramer-Rao bound), so that no other
module branches on the kind. The C++ side has the same facts in its table of kinds,
scenario/include/kfloc/scenario/sensor_kinds.hpp (names, channels, angles, indoor); the two
must agree.

A sensor's name says its kind: `dvl`, `ahrs`, `depth`, `usbl`, `odometry`, `lrf`, and
`range<k>` (k >= 1, the id of its beacon) for the acoustic ranges. It publishes its measurements on
SENSOR_<NAME>, and its driver annotates what it injected on SIM_NOISE_<NAME>.
"""
from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np

SENSOR_PREFIX = "SENSOR_"
NOISE_PREFIX = "SIM_NOISE_"


@dataclasses.dataclass(frozen=True)
class SensorKind:
    name: str
    message_type: str              # the lcmtypes struct on SENSOR_<NAME>
    channel_names: tuple           # the values of one measurement (of one observation: LRF)
    angle_channels: tuple          # indices of the angles among them (wrapped to (-pi, pi])
    indoor: bool                   # a sensor of the indoor robot (else of the underwater vehicle)
    # The Cramer-Rao bound (evaluation/crlb.py) is of the underwater model: it updates with
    # the range, depth and DVL measurements and takes the attitude from truth, so the AHRS is
    # in its model without being one of its measurements; the indoor sensors are not in it.
    crlb_measurement: bool
    # The published value of one message as a flat list of n values; None for the LRF,
    # whose scan holds a varying number of observations (sensors/indoor_checks.py reads it).
    published_values: Callable | None
    # The noise-free channels at the truth (sensors/src/kinds/<name>.cpp): f(truth states,
    # anchor, n) -> (N, n), the anchor the range's beacon or the USBL's transceiver; None for
    # the indoor kinds (sensors/indoor_checks.py has their models).
    truth_model: Callable | None = None
    # Where the fixed point a sensor of the kind measures from is in the resolved scenario:
    # f(sensor name, scenario dict) -> (3,) or None when it is not there; None for a kind
    # measured from nothing fixed.
    anchor: Callable | None = None
    # The bound's H over the vehicle state [p, v_b]: f(position (3,), anchor) -> (n, 6);
    # None where crlb_measurement is False.
    bound_jacobian: Callable | None = None

    @property
    def dimension(self) -> int:
        return len(self.channel_names)


def usbl_spherical(offset):
    """(slant range, azimuth, elevation) of NED offsets (..., 3) from the transceiver, the
    USBL's channels (sensors/src/kinds/usbl.cpp: its clean model)."""
    d = np.asarray(offset, dtype=float)
    return np.stack([np.linalg.norm(d, axis=-1), np.arctan2(d[..., 1], d[..., 0]),
                     np.arctan2(d[..., 2], np.linalg.norm(d[..., :2], axis=-1))], axis=-1)


def _usbl_values(m, n):
    # The message holds the fix; its channels are the spherical values it was made from.
    offset = [p - t for p, t in zip(m.position, m.transceiver)]
    return [float(v) for v in usbl_spherical(offset)]


def _beacon_of(name, scenario):
    """The `beacons:` entry with id k of a range sensor `range<k>`."""
    k = beacon_id(name)
    for b in scenario.get("beacons") or []:
        if isinstance(b, dict) and int(b.get("id", -1)) == k:
            return np.asarray(b["position"], dtype=float)
    return None


def _transceiver_of(name, scenario):
    t = (scenario.get("usbl") or {}).get("transceiver")
    return None if t is None else np.asarray(t, dtype=float)


def _unit_rows(n, columns):
    H = np.zeros((len(columns), n))
    H[np.arange(len(columns)), columns] = 1.0
    return H


def _range_jacobian(position, beacon):
    b = np.asarray(beacon, dtype=float)
    d = position[: len(b)] - b
    H = np.zeros((1, 6))
    H[0, : len(b)] = d / np.linalg.norm(d)
    return H


def _usbl_jacobian(position, transceiver):
    """Rows d(slant range, azimuth, elevation)/dp."""
    dn, de, dd = position - np.asarray(transceiver, dtype=float)
    h2 = dn * dn + de * de
    r2, h = h2 + dd * dd, np.sqrt(h2)
    H = np.zeros((3, 6))
    H[0, :3] = np.array([dn, de, dd]) / np.sqrt(r2)
    H[1, :2] = np.array([-de, dn]) / h2
    H[2, :3] = np.array([-dd * dn / h, -dd * de / h, h]) / r2
    return H


def _ahrs_values(m, n):
    # Older logs annotate the attitude alone (3 values); now the rates follow (6).
    return list(m.attitude) + (list(m.angular_rate) if n == 6 else [])


KINDS = {k.name: k for k in (
    SensorKind("dvl", "dvl_t", ("u", "v", "w"), (), indoor=False, crlb_measurement=True,
               published_values=lambda m, n: list(m.velocity),
               truth_model=lambda tr, anchor, n: tr.velocity_body,
               bound_jacobian=lambda p, anchor: _unit_rows(6, [3, 4, 5])),
    SensorKind("ahrs", "ahrs_t", ("roll", "pitch", "yaw", "p", "q", "r"), (0, 1, 2), indoor=False,
               crlb_measurement=False, published_values=_ahrs_values,
               truth_model=lambda tr, anchor, n: tr.attitude if n == 3 else
               np.hstack([tr.attitude, tr.angular_rate])),
    SensorKind("depth", "depth_t", ("depth",), (), indoor=False, crlb_measurement=True,
               published_values=lambda m, n: [m.depth],
               truth_model=lambda tr, anchor, n: tr.position[:, 2:3],
               bound_jacobian=lambda p, anchor: _unit_rows(6, [2])),
    SensorKind("range", "range_t", ("range",), (), indoor=False, crlb_measurement=True,
               published_values=lambda m, n: [m.range],
               truth_model=lambda tr, b, n: np.linalg.norm(tr.position[:, : len(b)] - b, axis=1)[:, None],
               anchor=_beacon_of, bound_jacobian=_range_jacobian),
    SensorKind("usbl", "usbl_t", ("range", "azimuth", "elevation"), (1, 2), indoor=False,
               crlb_measurement=True, published_values=_usbl_values,
               truth_model=lambda tr, t, n: usbl_spherical(tr.position - t),
               anchor=_transceiver_of, bound_jacobian=_usbl_jacobian),
    SensorKind("odometry", "wheel_odometry_t", ("left", "right"), (), indoor=True, crlb_measurement=False,
               published_values=lambda m, n: [m.delta_left, m.delta_right]),
    SensorKind("lrf", "lrf_scan_t", ("range", "bearing"), (1,), indoor=True, crlb_measurement=False,
               published_values=None),
)}
_BY_MESSAGE_TYPE = {k.message_type: k for k in KINDS.values()}


class UnknownSensorKind(ValueError):
    pass


def beacon_id(sensor_name: str) -> int | None:
    """k of a range sensor `range<k>` (k >= 1, no leading zero); None for any other name."""
    digits = sensor_name[len("range"):]
    if sensor_name.startswith("range") and digits.isdigit() and digits[0] != "0":
        return int(digits)
    return None


def find_kind(sensor_name: str) -> SensorKind | None:
    """The kind of a sensor name, or None when no kind has names like it."""
    if beacon_id(sensor_name) is not None:
        return KINDS["range"]
    return KINDS.get(sensor_name) if sensor_name != "range" else None


def kind_of(sensor_name: str) -> SensorKind:
    """The kind of a sensor name; UnknownSensorKind for a name of no kind."""
    kind = find_kind(sensor_name)
    if kind is None:
        raise UnknownSensorKind(f"unknown sensor '{sensor_name}' (sensors: dvl, ahrs, depth, range1, "
                                "range2, ..., usbl, odometry, lrf; kfloc_py/sensors/kinds.py)")
    return kind


def kind_of_message(msg) -> SensorKind | None:
    """The kind whose measurements are messages of this type, or None."""
    return _BY_MESSAGE_TYPE.get(type(msg).__name__)


def sensor_channel(sensor_name: str) -> str:
    return SENSOR_PREFIX + sensor_name.upper()


def noise_channel(sensor_name: str) -> str:
    return NOISE_PREFIX + sensor_name.upper()
