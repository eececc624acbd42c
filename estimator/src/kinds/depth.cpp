// The pressure depth (m, positive down); its noise policy is the underwater fuser's
// `depth_noise`.
#include "kfloc/depth_t.hpp"
#include "kfloc/estimator/noise_config.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"

namespace kfloc::estimator::kinds {
namespace {

Decoded decode_depth(const SensorSpec&, const void* data, int size, Measurement& m,
                     DecodedMessage& out) {
  depth_t msg{};
  if (!decode_stamped(data, size, msg, m)) return Decoded::Malformed;
  m.z[DepthZ::depth] = msg.depth;
  out.parts.push_back(m);
  return Decoded::Ok;
}

void read_keys(const Config& s, const Config&, int, SensorSpec&, UnderwaterSensorSettings& out) {
  out.depth_noise = read_noise<1>(s.child("noise"));
}

}  // namespace

const SensorKindInfo& depth() {
  // m, positive down; a little above the surface is noise
  static constexpr SensorKindInfo row{SensorKind::Depth, "depth", "underwater", 1,
                                      {{-20.0}, {11000.0}}, decode_depth, read_keys};
  return row;
}

}  // namespace kfloc::estimator::kinds
