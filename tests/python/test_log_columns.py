"""Channel.columns() (bulk decoding, logs/columns.py) gives the values of the generated
decoder's messages, and the file scan (logs/eventfile.py) finds what lcm.EventLog finds."""
import lzma

import lcm
import numpy as np
import pytest

import kfloc
from kfloc_py.logs import eventfile, reader

from test_evaluate_reference import DATA, LOGS


@pytest.fixture(scope="module", params=LOGS)
def log_path(request, tmp_path_factory):
    path = tmp_path_factory.mktemp("columns") / request.param
    path.write_bytes(lzma.decompress((DATA / f"{request.param}.xz").read_bytes()))
    return path


def same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind in "US" or b.dtype.kind in "US":
        return a.shape == b.shape and (a == b).all()
    return a.shape == b.shape and a.astype(float).tobytes() == b.astype(float).tobytes()


def test_every_column_holds_the_decoded_messages_values(log_path):
    log = reader.read_log(log_path)
    events = {}
    for e in lcm.EventLog(str(log_path), "r"):
        events.setdefault(e.channel, []).append(e.timestamp)
    assert set(log.channels) == set(events)
    for name, ch in log.channels.items():
        cols = ch.columns()
        msgs = ch.messages
        assert cols["receive_us"].tolist() == events[name] and len(msgs) == len(events[name])
        for field in ch._cls.__slots__:
            if field == "sensors" or field == "observations":   # nested structs: the objects
                assert all(c == getattr(m, field) for c, m in zip(cols[field], msgs))
                continue
            for k, m in enumerate(msgs):
                assert same(getattr(m, field), cols[field][k]), (name, field, k)


def test_corrupt_and_foreign_messages_are_counted_once(tmp_path):
    path = tmp_path / "bad.lcmlog"
    out = lcm.EventLog(str(path), "w", overwrite=True)
    good = []
    for k in range(5):
        m = kfloc.range_t()
        m.utime, m.seq, m.beacon_id, m.range = 1000 * k, k, 1, 10.0 + k
        good.append(m)
    d = kfloc.depth_t()
    out.write_event(0, "SENSOR_RANGE1", b"\x01" * 8 + b"unknown type")     # before the first known
    out.write_event(1, "SENSOR_RANGE1", good[0].encode())
    out.write_event(2, "SENSOR_RANGE1", good[1].encode()[:-3])             # cut short
    out.write_event(3, "SENSOR_RANGE1", d.encode())                         # another known type
    for m in good[2:]:
        out.write_event(4 + m.seq, "SENSOR_RANGE1", m.encode() + b"tail")  # trailing bytes ignored
    out.close()
    log = reader.read_log(path)
    ch = log.channel("SENSOR_RANGE1")
    cols = ch.columns()
    assert cols["seq"].tolist() == [0, 2, 3, 4] and cols["range"].tolist() == [10.0, 12.0, 13.0, 14.0]
    assert [m.seq for m in ch.messages] == [0, 2, 3, 4]
    assert log.undecodable == {"SENSOR_RANGE1": 3}   # unknown at reading, 2 when decoded: once


def test_scan_stops_at_an_event_cut_off_by_the_end_and_resyncs_after_junk(tmp_path):
    path = tmp_path / "cut.lcmlog"
    out = lcm.EventLog(str(path), "w", overwrite=True)
    for k in range(3):
        m = kfloc.depth_t()
        m.utime, m.seq, m.depth = k, k, float(k)
        out.write_event(k, "SENSOR_DEPTH", m.encode())
    out.close()
    data = path.read_bytes()
    one = len(data) // 3
    junk = data[:one] + b"\x00junk\x00" + data[one:-5]   # bytes between events; last one cut
    ev = eventfile.scan(junk)["SENSOR_DEPTH"]
    assert ev.timestamp.tolist() == [0, 1]
    assert [e.timestamp for e in lcm.EventLog(str(path), "r")] == [0, 1, 2]
