// Writes one encoded message of several kinds into DIR/<type>.bin, with values that the
// Python and Java decoders (tests/python/test_types_roundtrip.py) check exactly.
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "kfloc/estimate_t.hpp"
#include "kfloc/estimator_status_t.hpp"
#include "kfloc/lrf_scan_t.hpp"
#include "kfloc/range_t.hpp"
#include "kfloc/truth_t.hpp"

template <typename T>
static bool write(const std::string& path, const T& msg) {
  std::vector<char> buf(msg.getEncodedSize());
  if (msg.encode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size()))
    return false;
  std::ofstream out(path, std::ios::binary);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  return static_cast<bool>(out);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: kfloc_encode_samples DIR\n";
    return 2;
  }
  const std::string dir = argv[1];

  kfloc::truth_t truth{};
  truth.utime = 1234567890123;
  truth.seq = 42;
  truth.vehicle = "underwater";
  for (int i = 0; i < 3; ++i) {
    truth.position[i] = 1.5 * (i + 1);
    truth.attitude[i] = -0.25 * (i + 1);
    truth.velocity_world[i] = 0.125 * i;
    truth.velocity_body[i] = -2.0 + i;
    truth.angular_rate[i] = 1e-3 * (i + 1);
  }

  kfloc::range_t range{};
  range.utime = 99;
  range.seq = 7;
  range.beacon_id = 3;
  range.range = 123.456;

  kfloc::estimate_t est{};
  est.utime = 5000000;
  est.seq = 3;
  est.filter = "ukf";
  est.algorithm = "ukf";
  est.model = "underwater";
  est.after_update = true;
  est.n = 2;
  est.state_names = {"n", "e"};
  est.state = {10.0, -20.0};
  est.covariance = {{0.5, 0.1}, {0.1, 0.25}};
  for (int i = 0; i < 3; ++i) {
    est.position[i] = i - 1.0;
    for (int j = 0; j < 3; ++j) est.position_covariance[i][j] = (i == j) ? 1.0 + i : 0.01;
  }

  kfloc::lrf_scan_t scan{};
  scan.utime = 77;
  scan.seq = 1;
  scan.num_observations = 2;
  scan.observations.resize(2);
  scan.observations[0] = {5, 12.5, 0.5};
  scan.observations[1] = {-1, 3.25, -1.0};

  kfloc::estimator_status_t status{};
  status.utime = 11;
  status.filter = "ekf";
  status.algorithm = "ekf";
  status.health = kfloc::estimator_status_t::HEALTH_DEGRADED;
  status.message = "range3 stale";
  status.num_sensors = 1;
  status.sensors.resize(1);
  auto& aid = status.sensors[0];
  aid.sensor = "range3";
  aid.nz = 1;
  aid.innovation = {0.05};
  aid.innovation_variance = {0.0125};
  aid.test_ratio = 0.2;
  aid.fused = true;
  aid.fused_count = 100;
  aid.rejected_gate = 2;
  aid.rejected_unknown_id = 3;
  aid.rejected_numeric = 1;
  aid.last_fused_utime = 10;
  aid.stale = true;

  const bool ok = write(dir + "/truth_t.bin", truth) && write(dir + "/range_t.bin", range) &&
                  write(dir + "/estimate_t.bin", est) && write(dir + "/lrf_scan_t.bin", scan) &&
                  write(dir + "/estimator_status_t.bin", status);
  return ok ? 0 : 1;
}
