"""bench/replay_difference.py: how far two replays of a log are apart (the check behind the
"same results" claims of docs/benchmarks.md)."""
import importlib.util
import pathlib

import lcm

import kfloc

ROOT = pathlib.Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("replay_difference",
                                               ROOT / "bench" / "replay_difference.py")
replay_difference = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(replay_difference)


def write_replay(path, shift=0.0, flip_gate_at=None):
    """Ten estimates and ten innovations; the state's north shifted by `shift` m and one
    gate decision flipped on request."""
    log = lcm.EventLog(str(path), "w", overwrite=True)
    for k in range(10):
        est = kfloc.estimate_t()
        est.utime = 1000 * k
        est.filter, est.algorithm, est.model, est.frame = "ekf", "ekf", "underwater", "ned"
        est.n = 2
        est.state_names = ["n", "e"]
        est.state = [0.1 * k + shift, -0.2 * k]
        est.covariance = [[0.01, 0.001], [0.001, 0.02]]
        log.write_event(est.utime, "EST_EKF", est.encode())
        inn = kfloc.innovation_t()
        inn.utime = est.utime
        inn.filter, inn.sensor = "ekf", "range1"
        inn.nz = 1
        inn.measurement, inn.innovation, inn.innovation_covariance = [5.0], [0.1], [[0.04]]
        inn.nis, inn.gate = 0.25, 10.8
        inn.fused = k != flip_gate_at
        log.write_event(inn.utime, "INNOV_EKF", inn.encode())
    log.close()


def run(tmp_path, capsys, monkeypatch, **after):
    write_replay(tmp_path / "a.lcmlog")
    write_replay(tmp_path / "b.lcmlog", **after)
    monkeypatch.setattr("sys.argv", ["replay_difference", str(tmp_path / "a.lcmlog"),
                                     str(tmp_path / "b.lcmlog")])
    status = replay_difference.main()
    return status, capsys.readouterr().out


def test_the_same_replay_is_the_same_bit_for_bit(tmp_path, capsys, monkeypatch):
    status, out = run(tmp_path, capsys, monkeypatch)
    assert status == 0
    assert "EST_EKF: 10 messages, times equal True, max |d position| 0 m" in out
    assert "bit for bit True" in out
    assert "INNOV_EKF: 10 messages, times equal True, gate decisions equal True" in out


def test_a_rounding_difference_is_measured_not_a_failure(tmp_path, capsys, monkeypatch):
    status, out = run(tmp_path, capsys, monkeypatch, shift=3e-12)
    assert status == 0
    assert "max |d position| 3e-12 m" in out
    assert "bit for bit False" in out


def test_a_changed_gate_decision_fails(tmp_path, capsys, monkeypatch):
    status, out = run(tmp_path, capsys, monkeypatch, flip_gate_at=4)
    assert status == 1
    assert "gate decisions equal False" in out
