"""Message rates and loss per channel, for the launcher's status line.

The launcher subscribes to every channel itself (on the run's LCM URL) and counts;
rates are differences of the counts over a short sliding window, so the status shows
the rate of the last seconds rather than the average since start. Loss is counted by seq
on the channels whose messages number themselves one by one (SeqGaps).
"""
import collections
import struct
import time

# Every new UDP LCM instance sends one of these to itself; it is not run traffic.
SELF_TEST_CHANNEL = "LCM_SELF_TEST"


# kfloc types whose seq counts every message of a sender: truth, the per-instant noise
# annotations, estimates, status and input records. (A SENSOR_* seq numbers sample instants,
# and a designed dropout leaves a gap: not loss.)
CONTIGUOUS_TYPES = ("truth_t", "sensor_noise_t", "estimate_t", "estimator_status_t",
                    "input_order_t")


def contiguous_fingerprints():
    """The 8-byte fingerprints of CONTIGUOUS_TYPES (each has utime, then seq, first), or
    none when the generated types are not importable."""
    try:
        import kfloc
    except ImportError:
        return set()
    return {getattr(kfloc, name)._get_packed_fingerprint() for name in CONTIGUOUS_TYPES
            if hasattr(kfloc, name)}


class SeqGaps:
    """Messages missing inside each channel's seq, for the channels of CONTIGUOUS_TYPES. A
    message that arrives late (behind the newest by less than RESTART_BEHIND) takes back one
    it was counted lost for; seq 0, or a seq far behind, starts a new run (a sender restarted
    from 0); a
    gap also shows the outage of a sender that was restarted on (a driver keeps the seq of
    its sample instants)."""

    def __init__(self, fingerprints=None):
        self.fingerprints = contiguous_fingerprints() if fingerprints is None else fingerprints
        self.last = {}
        self.lost = collections.Counter()

    # A seq this far behind the newest is a restarted sender, closer a late (reordered) one.
    RESTART_BEHIND = 1000

    def count(self, channel, data):
        if len(data) < 24 or data[:8] not in self.fingerprints:
            return
        seq = struct.unpack(">q", data[16:24])[0]
        newest = self.last.get(channel)
        if newest is None or seq > newest:
            if newest is not None:
                self.lost[channel] += seq - newest - 1
            self.last[channel] = seq
        elif seq != 0 and newest - seq < self.RESTART_BEHIND:
            if self.lost[channel] > 0:  # it was counted lost when the later ones came
                self.lost[channel] -= 1
        else:
            self.last[channel] = seq


class RateCounter:
    def __init__(self, window=2.0, gaps=None):
        self.window = window
        self.gaps = gaps if gaps is not None else SeqGaps()
        self.counts = collections.Counter()  # messages per channel since start
        self.bytes = collections.Counter()
        self._snapshots = collections.deque()  # (time, copy of counts)
        self.last_seen = {}  # channel: time.monotonic() of its newest message

    def count(self, channel, size, data=b""):
        self.counts[channel] += 1
        self.bytes[channel] += size
        self.last_seen[channel] = time.monotonic()
        self.gaps.count(channel, data)

    def sample(self, now):
        """Records the counts at `now`; call it at the status rate."""
        self._snapshots.append((now, collections.Counter(self.counts)))
        while len(self._snapshots) > 2 and now - self._snapshots[1][0] >= self.window:
            self._snapshots.popleft()

    def rates(self):
        """{channel: messages per second} over the window (empty before two samples)."""
        if len(self._snapshots) < 2:
            return {}
        (t0, c0), (t1, c1) = self._snapshots[0], self._snapshots[-1]
        if t1 <= t0:
            return {}
        return {ch: (c1[ch] - c0[ch]) / (t1 - t0) for ch in c1}

    def total(self):
        return sum(self.counts.values())


class LcmUrlError(Exception):
    pass


class LcmListener:
    """Subscribes to all channels; `fileno()` goes into the launcher's select loop."""

    def __init__(self, url, counter):
        import lcm  # the wheel's module; imported here so that tests of the rest need none
        try:
            self.lcm = lcm.LCM(url) if url else lcm.LCM()
        except RuntimeError as error:
            raise LcmUrlError(f"cannot open LCM URL {url or '(default)'}: {error}") from None
        self.counter = counter
        self.subscription = self.lcm.subscribe(".*", self._on_message)

    def _on_message(self, channel, data):
        if channel != SELF_TEST_CHANNEL:
            self.counter.count(channel, len(data), data)

    def fileno(self):
        return self.lcm.fileno()

    def handle(self):
        # Drain what is queued without blocking the loop.
        while self.lcm.handle_timeout(0) > 0:
            pass

    def close(self):
        self.lcm.unsubscribe(self.subscription)
