// Acoustic range: r_k = |B_k - p|, the 3-D slant range to beacon k (thesis Table 2.6 with
// Bz); the message carries the beacon's id.
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/range_t.hpp"
#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors::kinds {
namespace {

Eigen::VectorXd clean(const scenario::TruthState& s, const Eigen::Vector3d& beacon) {
  return Eigen::VectorXd::Constant(1, (beacon - s.position).norm());
}

std::vector<std::uint8_t> encode_range(const Measurement& m) {
  auto msg = stamped<range_t>(m);
  msg.beacon_id = m.params->beacon_id;
  msg.range = m.noise.measured[0];
  return encode(msg);
}

}  // namespace

const SensorKindModel& range() {
  static constexpr SensorKindModel row{clean, encode_range, nullptr};
  return row;
}

}  // namespace kfloc::sensors::kinds
