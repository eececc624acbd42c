"""A message encoded in C++ decodes in Python and in Java with the same values."""
import pathlib
import shutil
import subprocess

import pytest

import kfloc  # generated Python types (build/lcmtypes)


@pytest.fixture(scope="module")
def samples(build_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("samples")
    subprocess.run([str(build_dir / "tests" / "kfloc_encode_samples"), str(out)], check=True)
    return out


def read(samples, name):
    return (samples / f"{name}.bin").read_bytes()


def test_python_decodes_cpp_messages(samples):
    truth = kfloc.truth_t.decode(read(samples, "truth_t"))
    assert truth.utime == 1234567890123 and truth.seq == 42
    assert truth.vehicle == "underwater"
    assert list(truth.position) == [1.5, 3.0, 4.5]
    assert list(truth.attitude) == [-0.25, -0.5, -0.75]
    assert list(truth.velocity_body) == [-2.0, -1.0, 0.0]

    rng = kfloc.range_t.decode(read(samples, "range_t"))
    assert (rng.utime, rng.seq, rng.beacon_id, rng.range) == (99, 7, 3, 123.456)

    est = kfloc.estimate_t.decode(read(samples, "estimate_t"))
    assert est.filter == "ukf" and est.model == "underwater" and est.after_update
    assert est.n == 2 and list(est.state_names) == ["n", "e"]
    assert [list(r) for r in est.covariance] == [[0.5, 0.1], [0.1, 0.25]]
    assert est.position_covariance[2][2] == 3.0 and est.position_covariance[0][1] == 0.01

    scan = kfloc.lrf_scan_t.decode(read(samples, "lrf_scan_t"))
    assert scan.num_observations == 2
    assert (scan.observations[0].landmark_id, scan.observations[0].range,
            scan.observations[0].bearing) == (5, 12.5, 0.5)
    assert scan.observations[1].landmark_id == -1

    status = kfloc.estimator_status_t.decode(read(samples, "estimator_status_t"))
    assert status.health == kfloc.estimator_status_t.HEALTH_DEGRADED
    assert status.message == "range3 stale"
    aid = status.sensors[0]
    assert (aid.sensor, aid.nz, aid.fused_count, aid.rejected_gate, aid.rejected_unknown_id,
            aid.rejected_numeric, aid.stale) == ("range3", 1, 100, 2, 3, 1, True)
    assert list(aid.innovation_variance) == [0.0125]


def test_python_reencodes_identically(samples):
    for name in ["truth_t", "range_t", "estimate_t", "lrf_scan_t", "estimator_status_t"]:
        data = read(samples, name)
        assert getattr(kfloc, name).decode(data).encode() == data, name


def test_java_decodes_cpp_messages(samples, build_dir, root, tmp_path):
    if shutil.which("javac") is None:
        pytest.fail("javac missing: scripts/setup installs default-jdk-headless")
    import lcm
    lcm_jar = pathlib.Path(lcm.__file__).resolve().parents[1] / "share" / "java" / "lcm.jar"
    types_jar = build_dir / "java" / "kfloc-types.jar"
    assert lcm_jar.is_file() and types_jar.is_file()
    cp = f"{lcm_jar}:{types_jar}"
    subprocess.run(["javac", "-cp", cp, "-d", str(tmp_path),
                    str(root / "tests" / "java" / "DecodeSamples.java")], check=True)
    out = subprocess.run(["java", "-cp", f"{cp}:{tmp_path}", "DecodeSamples", str(samples)],
                         check=True, capture_output=True, text=True).stdout
    values = dict(line.split("=", 1) for line in out.strip().splitlines())
    assert values == {
        "truth.utime": "1234567890123", "truth.seq": "42", "truth.vehicle": "underwater",
        "truth.position2": "4.5", "truth.attitude1": "-0.5",
        "range.beacon_id": "3", "range.range": "123.456",
        "estimate.filter": "ukf", "estimate.n": "2", "estimate.state_names1": "e",
        "estimate.covariance01": "0.1", "estimate.position_covariance22": "3.0",
        "scan.num_observations": "2", "scan.obs1.landmark_id": "-1", "scan.obs0.range": "12.5",
        "status.health": "2", "status.sensor0": "range3", "status.fused_count0": "100",
    }
