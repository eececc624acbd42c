"""The evaluation's table of what each sensor's messages became: every aiding_status_t reason
lands under its own name, and what no reason claims is the model's input or initialisation."""
from types import SimpleNamespace

from kfloc_py.evaluation import inputs


def aiding(sensor, **counts):
    import kfloc
    a = kfloc.aiding_status_t()
    a.sensor = sensor
    for field, value in counts.items():
        setattr(a, field, value)
    return a


def test_each_reason_under_its_own_name_from_the_last_status():
    import kfloc
    first, last = kfloc.estimator_status_t(), kfloc.estimator_status_t()
    first.sensors = [aiding("range1", received=1)]
    last.sensors = [aiding("range1", received=100, fused_count=80, rejected_gate=5,
                           rejected_invalid=4, rejected_out_of_range=3, rejected_late=2,
                           rejected_future=1, rejected_duplicate=6, rejected_unknown_id=1,
                           rejected_numeric=1),
                    aiding("ahrs", received=50)]
    last.num_sensors = 2
    # Through the wire format, as the evaluation reads a log.
    last = kfloc.estimator_status_t.decode(last.encode())
    counts = inputs.input_counts(SimpleNamespace(messages=[first, last]))
    assert counts["range1"] == {"received": 100, "fused": 80, "gate": 5, "invalid": 4,
                                "out_of_range": 3, "late": 2, "future": 1, "duplicate": 6,
                                "unknown_id": 1, "numeric": 1, "input_or_init": 0}
    assert counts["ahrs"]["input_or_init"] == 50
    assert inputs.input_counts(None) == {}


def test_a_scan_has_no_input_or_init_count():
    import kfloc
    s = kfloc.estimator_status_t()
    # One scan message of many observations: outcomes outnumber messages.
    s.sensors = [aiding("lrf", received=10, fused_count=35, rejected_gate=4)]
    s.num_sensors = 1
    s = kfloc.estimator_status_t.decode(s.encode())
    counts = inputs.input_counts(SimpleNamespace(messages=[s]))
    assert counts["lrf"]["fused"] == 35 and counts["lrf"]["input_or_init"] is None
