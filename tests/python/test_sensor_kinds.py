"""The table of sensor kinds (kfloc_py/sensors/kinds.py): names map to kinds as the C++
drivers map them, the table agrees with what the drivers write into a log, and the
Cramer-Rao bound refuses a sensor it does not model instead of leaving it out."""
import subprocess

import numpy as np
import pytest
import yaml

import kfloc
from kfloc_py.evaluation import crlb, evaluate
from kfloc_py.logs import reader, synthetic
from kfloc_py.sensors import kinds


def test_sensor_names_map_to_kinds():
    assert kinds.kind_of("range1").name == "range" and kinds.beacon_id("range12") == 12
    assert [kinds.kind_of(n).name for n in ("dvl", "ahrs", "depth", "usbl", "odometry", "lrf")] == \
        ["dvl", "ahrs", "depth", "usbl", "odometry", "lrf"]
    for not_a_sensor in ("range", "range0", "range01", "rangex", "usbl1", "sonar", "DVL"):
        assert kinds.find_kind(not_a_sensor) is None, not_a_sensor
        assert kinds.beacon_id(not_a_sensor) is None, not_a_sensor
        with pytest.raises(kinds.UnknownSensorKind, match="unknown sensor"):
            kinds.kind_of(not_a_sensor)
    assert kinds.sensor_channel("range3") == "SENSOR_RANGE3"
    assert kinds.noise_channel("lrf") == "SIM_NOISE_LRF"


@pytest.mark.parametrize("scenario", ["underwater", "indoor"])
def test_table_agrees_with_the_drivers(scenario, root, build_dir, tmp_path):
    """Channel names, message type and environment of every sensor a generated log has."""
    log_path = tmp_path / f"{scenario}.lcmlog"
    subprocess.run([str(build_dir / "bin" / "kfloc-batch-generate"), "--config",
                    str(root / "config" / f"{scenario}.yaml"), "--seed", "1", "--duration", "2",
                    "--out", str(log_path), "--log-level", "warn"], check=True)
    log = reader.read_log(log_path)
    resolved = yaml.safe_load(log.channel("SIM_SCENARIO").messages[0].resolved_yaml)
    sensors = {n: s for n, s in resolved["sensors"].items() if isinstance(s, dict) and "channels" in s}
    assert sensors
    for name, spec in sensors.items():
        kind = kinds.kind_of(name)
        assert kind.channel_names == tuple(spec["channels"]), name
        assert kind.indoor == (scenario == "indoor"), name
        assert log.channel(kinds.sensor_channel(name)).type_name == kind.message_type, name
        assert log.channel(kinds.noise_channel(name)) is not None, name


def test_crlb_models_the_kinds_the_table_gives_it():
    covered = [k for k in kinds.KINDS.values() if k.crlb_measurement]
    assert {k.name for k in covered} == {"range", "depth", "dvl", "usbl"}
    for k in covered:
        H = crlb.measurement_jacobian(k.name, np.array([1.0, 2.0, 3.0]), beacon=[0.0, 0.0, 0.0])
        assert H.shape == (k.dimension, 6), k.name


def test_crlb_refuses_a_sensor_it_does_not_model():
    assert crlb.bound_sensors(["ahrs", "depth", "dvl", "lrf", "odometry", "range1", "range4"]) == \
        ["depth", "dvl", "range1", "range4"]
    with pytest.raises(kinds.UnknownSensorKind, match="sonar.*--no-crlb"):
        crlb.bound_sensors(["depth", "sonar"])
    with pytest.raises(ValueError, match="ahrs measurements are not in the model"):
        crlb.measurement_list({"ahrs": np.array([0.1])}, {})


def test_evaluate_stops_at_a_sensor_of_no_known_kind(tmp_path, capsys):
    def sonar(w, truth, samples):  # a sensor the tools do not know, publishing ranges
        for k in range(1, 50):
            m = kfloc.range_t()
            m.utime, m.seq, m.beacon_id, m.range = k * 100000, k, 1, 10.0
            w.add(m.utime, "SENSOR_SONAR", m)
    path = tmp_path / "sonar.lcmlog"
    synthetic.write_sensor_log(path, duration=10.0, seed=3, extra=synthetic.combine_extras(
        synthetic.estimator_channels("ekf", "ekf", seed=4), sonar))
    assert evaluate.main([str(path)]) == 2
    assert "unknown sensor 'sonar'" in capsys.readouterr().err
    assert evaluate.main([str(path), "--no-crlb"]) == 0


def test_crlb_usbl_jacobian_is_the_numeric_one_of_its_channels():
    """The bound's USBL rows are the derivatives of (slant range, azimuth, elevation), the
    channels the driver draws its noise on, with respect to the position."""
    transceiver = np.array([50.0, -40.0, 3.0])
    p = np.array([20.0, 35.0, 12.0])
    H = crlb.measurement_jacobian("usbl", p, beacon=transceiver)
    step = 1e-6
    numeric = np.stack([(kinds.usbl_spherical(p + step * e - transceiver) -
                         kinds.usbl_spherical(p - step * e - transceiver)) / (2 * step)
                        for e in np.eye(3)], axis=1)
    np.testing.assert_allclose(H[:, :3], numeric, atol=1e-9)
    assert not H[:, 3:].any()
