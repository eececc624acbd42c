"""What each sensor's messages became in an estimator: fused, or rejected under its own reason
(docs/estimator-inputs.md), from the counts of the estimator's last STATUS_<name>."""
from __future__ import annotations

# aiding_status_t field -> the name in the evaluation's JSON and table.
REASONS = {
    "fused_count": "fused",
    "rejected_gate": "gate",
    "rejected_invalid": "invalid",
    "rejected_out_of_range": "out_of_range",  # also in invalid
    "rejected_late": "late",
    "rejected_future": "future",
    "rejected_duplicate": "duplicate",
    "rejected_unknown_id": "unknown_id",
    "rejected_numeric": "numeric",
}


def input_counts(status_channel) -> dict:
    """{sensor: {"received", "fused", "gate", ...}} of the last status, {} without one."""
    if status_channel is None or not status_channel.messages:
        return {}
    last = status_channel.messages[-1]
    out = {}
    for a in last.sensors:
        c = {"received": int(a.received),
             **{name: int(getattr(a, field)) for field, name in REASONS.items()}}
        # The rest went to the process model (AHRS, odometry) or to initialisation. Not
        # defined where messages and outcomes differ in number: an LRF scan is one message of
        # many observations, and a malformed message is invalid without being received.
        rest = c["received"] - sum(v for k, v in c.items() if k not in ("received", "out_of_range"))
        c["input_or_init"] = rest if rest >= 0 and not a.sensor.startswith("lrf") else None
        out[a.sensor] = c
    return out
