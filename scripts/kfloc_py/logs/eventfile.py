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


def scan(data) -> dict:
    """{channel: ChannelEvents} of every complete event in `data` (bytes or mmap), in order of
    first appearance."""
    offset, length, timestamp, name_at, name_len = _events(data)
    out = {}
    if len(offset) == 0:
        return out
    ids, first = _channel_ids(data, name_at, name_len)
    for k in np.argsort(first, kind="stable"):
        w = ids == k
        i = first[k]
        name = bytes(data[name_at[i]:name_at[i] + name_len[i]]).decode("utf-8", "replace")
        out[name] = ChannelEvents(name, offset[w], length[w], timestamp[w])
    return out


def _channel_ids(data, at: np.ndarray, n: np.ndarray):
    """(id of every event's channel name, index of the first event of each id)."""
    width = int(n.max())
    buf = np.frombuffer(data, dtype=np.uint8)
    idx = np.minimum(at[:, None] + np.arange(width), len(buf) - 1)
    raw = np.where(np.arange(width) < n[:, None], buf[idx], 0).astype(np.uint8)
    # A row per event: the name's bytes, zero-padded, and its length (< 1000: two bytes).
    rows = np.ascontiguousarray(np.column_stack([raw, (n >> 8).astype(np.uint8), (n & 255).astype(np.uint8)]))
    rows = rows.view(np.dtype((np.void, width + 2))).reshape(-1)
    _, first, ids = np.unique(rows, return_index=True, return_inverse=True)
    return ids.reshape(-1), first


def _events(data):
    """(data offset, data length, timestamp, channel offset, channel length) per event."""
    buf = np.frombuffer(data, dtype=np.uint8)
    start, parts = 0, []
    while start is not None and start < len(buf):
        found, start = _chain(buf, start)
        parts.append(found)
        if start is not None:   # corruption or junk: LCM's byte-wise resynchronisation
            start, one = _one_event(data, start)
            if one is not None:
                parts.append(one)
    cols = [np.concatenate([p[i] for p in parts]) if parts else np.zeros(0, np.int64) for i in range(5)]
    return tuple(c.astype(np.int64) for c in cols)


def _chain(buf: np.ndarray, start: int):
    """The events that follow each other from `start` while every header is sound,
    found without a loop per event: every sync word after `start` is a candidate header,
    each candidate's successor is the candidate at its end, and the chain from `start` is
    enumerated by pointer doubling. Returns (events, where to go on: None at a clean end)."""
    end = len(buf)
    ed = np.flatnonzero(buf[start:end - 3] == 0xED) + start
    cand = ed[(buf[ed + 1] == 0xA1) & (buf[ed + 2] == 0xDA) & (buf[ed + 3] == 0x01)]
    cand = cand[cand + _HEADER.size <= end]
    empty = tuple(np.zeros(0, np.int64) for _ in range(5))
    if len(cand) == 0 or cand[0] != start:
        return empty, (start if start < end else None)
    head = buf[cand[:, None] + np.arange(_HEADER.size)].view(">i4")   # (n, 7) words
    ts = buf[cand[:, None] + np.arange(12, 20)].view(">i8")[:, 0]
    clen, dlen = head[:, 5].astype(np.int64), head[:, 6].astype(np.int64)
    sound = (clen > 0) & (clen < MAX_CHANNEL_LENGTH) & (dlen >= 0)
    nxt = cand + _HEADER.size + clen + dlen
    fits = sound & (nxt <= end)
    j = np.searchsorted(cand, nxt)
    n = len(cand)
    succ = np.where(fits & (j < n) & (cand[np.minimum(j, n - 1)] == nxt), j, n)   # n: the chain stops
    succ = np.append(succ, n)
    path = np.array([0])
    jump = succ
    while path[-1] != n:
        path = np.concatenate([path, jump[path]])
        jump = jump[jump]
    path = path[:np.argmax(path == n)]
    # The chain's last event: complete (then the file ends there, or the next header is not
    # where it says), or cut off or unsound (then LCM's reader goes on byte by byte).
    last = path[-1]
    good = path if fits[last] else path[:-1]
    events = (cand[good] + _HEADER.size + clen[good], dlen[good], ts[good],
              cand[good] + _HEADER.size, clen[good])
    after = int(nxt[last]) if fits[last] else int(cand[last])
    if fits[last] and after == end:
        return events, None
    if not sound[last]:
        return events, None   # LCM's reader stops at an impossible channel length
    if not fits[last]:
        return events, None   # cut off by the end of the file
    return events, after


def _one_event(data, pos: int):
    """LCM's reader at `pos`: skip to the next sync word, read one event. Returns (position
    after it or None at the end, its columns or None)."""
    end = len(data)
    if pos + 4 > end or data[pos:pos + 4] != SYNC:
        pos = data.find(SYNC, pos + 1)
        if pos < 0:
            return None, None
    if pos + _HEADER.size > end:
        return None, None
    _, _, ts, clen, dlen = _HEADER.unpack_from(data, pos)
    if clen <= 0 or clen >= MAX_CHANNEL_LENGTH or dlen < 0:
        return None, None
    start = pos + _HEADER.size + clen
    if start + dlen > end:
        return None, None
    col = lambda v: np.array([v], dtype=np.int64)
    return start + dlen, (col(start), col(dlen), col(ts), col(pos + _HEADER.size), col(clen))
