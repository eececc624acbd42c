"""Decoding all messages of one LCM type at once into numpy columns.

The generated Python classes decode one message at a time (a struct.unpack per field and a
Python object per message: about 0.3 ms for an 11-state estimate_t). Messages of one channel
almost always share one byte layout: the same state dimension, the same filter and sensor
names. This module reads that layout from the bytes of one message (walking the type's
fields as lcm-gen describes them: __slots__, __typenames__, __dimensions__), turns it into a
numpy structured dtype, and views every message of that length whose variable parts (string
lengths, array dimensions) agree as one record array. Messages of another layout (an
innovation of 3 values beside those of 1) form a group of their own.

The values are the bytes the generated decoder reads, so they are exactly its values:
integers as int64, float and double as float64, boolean as bool (non-zero byte), strings
as the generated decoder makes them (the bytes less the terminating one, UTF-8 with
replacement). Types with nested structs (estimator_status_t, lrf_scan_t) and byte arrays are
not handled here (NotFlat): the caller decodes them message by message.
"""
from __future__ import annotations

import dataclasses
import math
import struct

import numpy as np

# LCM primitive -> (big-endian numpy format, size, column dtype)
_PRIMITIVE = {
    "int8_t": ("i1", 1, np.int64), "int16_t": (">i2", 2, np.int64), "int32_t": (">i4", 4, np.int64),
    "int64_t": (">i8", 8, np.int64), "float": (">f4", 4, np.float64), "double": (">f8", 8, np.float64),
    "boolean": ("i1", 1, bool),
}
_STRUCT = {"int8_t": ">b", "int16_t": ">h", "int32_t": ">i", "int64_t": ">q"}   # a dimension's type


class NotFlat(Exception):
    """The type has a field this decoder does not lay out (a nested struct, a byte array)."""


class NoLayout(Exception):
    """This message's bytes end before its layout does (or have a negative dimension)."""


@dataclasses.dataclass
class Layout:
    dtype: np.dtype
    size: int
    checks: list      # (record field, value) that every message of this layout has
    fields: list      # (name, kind, record fields, shape, column dtype) per message field


def flat_type(cls) -> bool:
    return all(t in _PRIMITIVE or t == "string" for t in cls.__typenames__)


def layout_of(cls, data: bytes) -> Layout:
    """The layout of one encoded message (fingerprint included)."""
    if not flat_type(cls):
        raise NotFlat(cls.__name__)
    rec, checks, fields = [("fp", ">u8")], [], []
    pos, values = 8, {}
    used_as_dim = {d for dims in cls.__dimensions__ for d in (dims or ()) if isinstance(d, str)}
    for name, tn, dims in zip(cls.__slots__, cls.__typenames__, cls.__dimensions__):
        shape = tuple(d if isinstance(d, int) else values[d] for d in (dims or ()))
        if any(s < 0 for s in shape):
            raise NoLayout(f"{name}: negative dimension")
        count = math.prod(shape)
        if tn == "string":
            parts = []
            for i in range(count):
                if pos + 4 > len(data):
                    raise NoLayout(name)
                (n,) = struct.unpack_from(">I", data, pos)
                if n == 0:   # no terminating byte: the generated decoder's "" (irregular here)
                    raise NoLayout(f"{name}: zero string length")
                rec.append((f"{name}#{i}#len", ">u4"))
                checks.append((f"{name}#{i}#len", n))
                rec.append((f"{name}#{i}", f"V{n}"))
                parts.append(f"{name}#{i}")
                pos += 4 + n
            fields.append((name, "string", parts, shape, None))
        else:
            fmt, size, out = _PRIMITIVE[tn]
            if pos + size * count > len(data):
                raise NoLayout(name)
            rec.append((name, fmt, shape) if shape else (name, fmt))
            if not shape and name in used_as_dim:
                (values[name],) = struct.unpack_from(_STRUCT[tn], data, pos)
                checks.append((name, values[name]))
            fields.append((name, "number", [name], shape, out))
            pos += size * count
        if pos > len(data):
            raise NoLayout(name)
    return Layout(np.dtype(rec), pos, checks, fields)


def _strings(raw: np.ndarray) -> np.ndarray:
    """Void column -> str column, decoded as the generated decoder does (bytes[:-1])."""
    if len(raw) == 0:
        return np.zeros(0, dtype="<U1")
    b = np.ascontiguousarray(raw).view(np.uint8).reshape(len(raw), -1)
    if (b == b[0]).all():   # the usual case: one name in every message (no sort needed)
        return np.full(len(raw), bytes(raw[0])[:-1].decode("utf-8", "replace"))
    uniq, inverse = np.unique(raw, return_inverse=True)
    text = np.asarray([bytes(u)[:-1].decode("utf-8", "replace") for u in uniq])
    return text[inverse.reshape(-1)]


def columns_of(layout: Layout, records: np.ndarray) -> dict:
    """{field: array} of records of one layout: a row per message."""
    out = {}
    for name, kind, parts, shape, dtype in layout.fields:
        if kind == "number":
            col = records[name]
            out[name] = (col != 0) if dtype is bool else col.astype(dtype)
        else:
            cols = [_strings(records[p]) for p in parts]
            if not shape:
                out[name] = cols[0]
            elif cols and all(c[0] == c[-1] and (c == c[0]).all() for c in cols):   # the usual case
                out[name] = np.broadcast_to(np.array([c[0] for c in cols]).reshape(shape),
                                            (len(records),) + shape).copy()
            elif cols:
                out[name] = np.stack(cols, axis=1).reshape((len(records),) + shape)
            else:
                out[name] = np.zeros((len(records),) + shape, dtype="<U1")
    return out


def _gather(data: bytes, offset: np.ndarray, size: int) -> np.ndarray:
    """(n, size) uint8: `size` bytes from each offset (one join: no index array of n x size)."""
    return np.frombuffer(b"".join([data[o:o + size] for o in offset.tolist()]),
                         dtype=np.uint8).reshape(len(offset), size)


def decode_groups(cls, data: bytes, offset: np.ndarray, length: np.ndarray):
    """Decodes the messages at data[offset[i]:offset[i] + length[i]].

    Returns (groups, failed, irregular): groups is a list of (rows, columns) with rows the
    indices i of one layout; failed the indices the generated decoder cannot decode either
    (another type's fingerprint, cut off); irregular the indices it decodes but that have no
    layout here (a string running past the end of a message): the caller decodes those
    itself."""
    fp = np.frombuffer(cls._get_packed_fingerprint(), dtype=">u8")[0]
    n = len(offset)
    ok8 = length >= 8
    head = np.zeros(n, dtype=np.uint64)
    if ok8.any():
        head[ok8] = _gather(data, offset[ok8], 8).view(">u8").reshape(-1)
    mine = ok8 & (head == fp)
    failed = list(np.flatnonzero(~mine))
    remaining = np.flatnonzero(mine)
    groups, irregular = [], []
    while len(remaining):
        r = remaining[0]
        one = data[offset[r]:offset[r] + length[r]]
        try:
            lay = layout_of(cls, one)
        except NoLayout:
            try:
                cls.decode(one)
                irregular.append(r)
            except Exception:
                failed.append(r)
            remaining = remaining[1:]
            continue
        cand = remaining[length[remaining] >= lay.size]
        rec = _gather(data, offset[cand], lay.size).view(lay.dtype).reshape(-1)
        match = np.ones(len(cand), dtype=bool)
        for field, value in lay.checks:
            match &= rec[field] == value
        members = cand[match]
        if len(members) == 0 or members[0] != r:   # cannot happen: r has its own layout
            raise AssertionError(f"{cls.__name__}: message {r} does not match its own layout")
        groups.append((members, columns_of(lay, rec[match])))
        remaining = remaining[~np.isin(remaining, members, assume_unique=True)]
    return groups, sorted(int(i) for i in failed), sorted(int(i) for i in irregular)


def merge(groups: list, fields) -> dict:
    """Columns of all groups in row order: one array per field where every group has the
    same shape per row, else an object array holding each row's value."""
    if len(groups) == 1:   # one layout: its rows are already in order
        return {f: groups[0][1][f] for f in fields}
    order = np.concatenate([g[0] for g in groups]) if groups else np.zeros(0, np.int64)
    where = np.searchsorted(np.sort(order), order)   # output position of each concatenated row
    out = {}
    for f in fields:
        parts = [g[1][f] for g in groups]
        if not parts:
            out[f] = np.zeros(0)
            continue
        if all(p.shape[1:] == parts[0].shape[1:] for p in parts) and \
                len({p.dtype.kind for p in parts}) == 1:
            cat = np.concatenate(parts)
            col = np.empty_like(cat)
        else:
            cat = np.empty(len(order), dtype=object)
            for i, row in enumerate(row for p in parts for row in p):
                cat[i] = row
            col = np.empty(len(order), dtype=object)
        col[where] = cat
        out[f] = col
    return out
