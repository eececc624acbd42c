// Depth sensor: d = z (world z, positive down).
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/depth_t.hpp"
#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors::kinds {
namespace {

Eigen::VectorXd clean(const scenario::TruthState& s, const Eigen::Vector3d&) {
  return Eigen::VectorXd::Constant(1, s.position.z());
}

std::vector<std::uint8_t> encode_depth(const Measurement& m) {
  auto msg = stamped<depth_t>(m);
  msg.depth = m.noise.measured[0];
  return encode(msg);
}

}  // namespace

const SensorKindModel& depth() {
  static constexpr SensorKindModel row{clean, encode_depth, nullptr};
  return row;
}

}  // namespace kfloc::sensors::kinds
