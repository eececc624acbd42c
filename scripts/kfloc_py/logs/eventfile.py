"""The events of an lcm-log file, found by one pass over its bytes (no decoding).

LCM's own reader (lcm.EventLog) builds a Python event object per event, which is most of
the time of reading a long log whose channels are then decoded in bulk (logs/columns.py).
This scan reads the file format directly: per event a 28-byte big-endian header (sync word
0xEDA1DA01, event number i64, timestamp i64, channel length i32, data length i32), the
channel name and the data. As LCM's reader it skips bytes up to the next sync word when a
header does not start with one, and it stops at an event cut off by the end of the file
(a logger that crashed) or with an impossible channel length.
"""
from __future__ import annotations

import dataclasses
import struct

import numpy as np

SYNC = b"\xed\xa1\xda\x01"
_HEADER = struct.Struct(">Iqqii")
MAX_CHANNEL_LENGTH = 1000   # LCM's reader refuses longer channel names as corruption


@dataclasses.dataclass
class ChannelEvents:
    """Where one channel's events are in the file: data offsets and lengths, event
    timestamps (us), all in log order."""
    name: str
    offset: np.ndarray
    length: np.ndarray
    timestamp: np.ndarray


def scan(data: bytes) -> dict:
    """{channel: ChannelEvents} of every complete event in `data`, in order of first
    appearance."""
    per = {}   # channel bytes -> ([offsets], [lengths], [timestamps])
    pos, end = 0, len(data)
    unpack, hsize = _HEADER.unpack_from, _HEADER.size
    while pos + hsize <= end:
        sync, _, ts, clen, dlen = unpack(data, pos)
        if sync != 0xEDA1DA01:
            pos = data.find(SYNC, pos + 1)
            if pos < 0:
                break
            continue
        if clen <= 0 or clen >= MAX_CHANNEL_LENGTH or dlen < 0:
            break
        start = pos + hsize + clen
        if start + dlen > end:
            break   # cut off by the end of the file
        key = data[pos + hsize:start]
        lists = per.get(key)
        if lists is None:
            lists = per[key] = ([], [], [])
        lists[0].append(start)
        lists[1].append(dlen)
        lists[2].append(ts)
        pos = start + dlen
    return {k.decode("utf-8", "replace"): ChannelEvents(
                k.decode("utf-8", "replace"), np.array(o, dtype=np.int64), np.array(n, dtype=np.int64),
                np.array(t, dtype=np.int64))
            for k, (o, n, t) in per.items()}
