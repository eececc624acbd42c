// The pressure depth (m, positive down), fused with its noise policy through the scalar
// gate.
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

void read_keys(const Config& s, const Config&, int index, SensorSpec&,
               UnderwaterSensorSettings& out) {
  out.sensors[static_cast<std::size_t>(index)].noise = read_noise<1>(s.child("noise"));
}

}  // namespace

template <class Filter>
void depth_update(UnderwaterFuser<Filter>& fuser, const UnderwaterSensor& sensor,
                  const Measurement& m, UpdateRecord& out) {
  const models::DepthT<Filter::ProcessModel::N> depth;
  const filter::Vector<1> z(m.z[DepthZ::depth]);
  fuser.fuse(depth, z, sensor.noise_of<1>().covariance_for(depth, fuser.filter().state()), out);
}
KFLOC_UNDERWATER_UPDATE_INSTANCES(depth)

const SensorKindInfo& depth() {
  // m, positive down; a little above the surface is noise
  static constexpr SensorKindInfo row{SensorKind::Depth, "depth", "underwater", 1,
                                      {{-20.0}, {11000.0}}, decode_depth, read_keys, {}};
  return row;
}

}  // namespace kfloc::estimator::kinds
