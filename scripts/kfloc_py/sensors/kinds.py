"""The kinds of sensor kfloc simulates and every fact about a kind that the Python tools
use, in one table. The C++ side has the same facts in scenario/src/sensor_params.cpp
(kind_of, channel_names, angle_channels, is_indoor); the two must agree.

A sensor's name says its kind: `dvl`, `ahrs`, `depth`, `odometry`, `lrf`, and `range<k>`
(k >= 1, the id of its beacon) for the acoustic ranges. It publishes its measurements on
SENSOR_<NAME>, and its driver annotates what it injected on SIM_NOISE_<NAME>.
"""
from __future__ import annotations

import dataclasses
from typing import Callable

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

    @property
    def dimension(self) -> int:
        return len(self.channel_names)


def _ahrs_values(m, n):
    # Older logs annotate the attitude alone (3 values); now the rates follow (6).
    return list(m.attitude) + (list(m.angular_rate) if n == 6 else [])


KINDS = {k.name: k for k in (
    SensorKind("dvl", "dvl_t", ("u", "v", "w"), (), indoor=False, crlb_measurement=True,
               published_values=lambda m, n: list(m.velocity)),
    SensorKind("ahrs", "ahrs_t", ("roll", "pitch", "yaw", "p", "q", "r"), (0, 1, 2), indoor=False,
               crlb_measurement=False, published_values=_ahrs_values),
    SensorKind("depth", "depth_t", ("depth",), (), indoor=False, crlb_measurement=True,
               published_values=lambda m, n: [m.depth]),
    SensorKind("range", "range_t", ("range",), (), indoor=False, crlb_measurement=True,
               published_values=lambda m, n: [m.range]),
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
                                "range2, ..., odometry, lrf; kfloc_py/sensors/kinds.py)")
    return kind


def kind_of_message(msg) -> SensorKind | None:
    """The kind whose measurements are messages of this type, or None."""
    return _BY_MESSAGE_TYPE.get(type(msg).__name__)


def sensor_channel(sensor_name: str) -> str:
    return SENSOR_PREFIX + sensor_name.upper()


def noise_channel(sensor_name: str) -> str:
    return NOISE_PREFIX + sensor_name.upper()
