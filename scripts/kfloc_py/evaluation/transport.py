"""Transport delay per sensor: when the estimator received each of its inputs (its
INPUTS_<name>, LCM's receive time) minus when lcm-logger received the same message (the log
event's timestamp). Both are wall-clock epoch microseconds. With the logger on the sending
host (and the hosts' clocks synchronised) this is the delay of the link; with both on one
host it is the difference between two receivers of the same packet, about zero. A replay's
output has no INPUTS of its own (kfloc-replay does not record them)."""
from __future__ import annotations

import collections

from ..common import stats


def transport_delay(log, name) -> dict:
    """{sensor: percentiles of the delay in seconds} for the estimator `name`, {} without
    INPUTS_<name> in the log."""
    batches = log.channel("INPUTS_" + name)
    if batches is None or not batches.messages:
        return {}
    received = {}
    for b in batches.messages:
        for k in range(b.n):
            if not 0 <= b.channel[k] < len(b.channels):
                continue  # a corrupt record: nothing to match it with
            key = (b.channels[b.channel[k]], b.message_utime[k], b.message_seq[k])
            received.setdefault(key, b.receive_utime[k])  # a copy: the first one counts
    delays = collections.defaultdict(list)
    for channel in {c for c, _, _ in received}:
        ch = log.channel(channel)
        if ch is None:
            continue
        c = ch.columns()
        for utime, seq, logged in zip(c["utime"].tolist(), c["seq"].tolist(), c["receive_us"].tolist()):
            at = received.get((channel, utime, seq))
            if at is not None:
                delays[channel].append((at - int(logged)) * 1e-6)
    return {c.removeprefix("SENSOR_").lower(): stats.percentiles(d)
            for c, d in sorted(delays.items())}
