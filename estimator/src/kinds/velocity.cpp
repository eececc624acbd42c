// The DVL's body velocity: decoded only with bottom lock; its noise policy is the
// underwater fuser's `dvl_noise`.
#include "kfloc/dvl_t.hpp"
#include "kfloc/estimator/noise_config.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"

namespace kfloc::estimator::kinds {
namespace {

Decoded decode_dvl(const SensorSpec&, const void* data, int size, Measurement& m,
                   DecodedMessage& out) {
  dvl_t msg{};
  if (!decode_stamped(data, size, msg, m)) return Decoded::Malformed;
  if (!msg.bottom_lock) return Decoded::NoFix;  // no valid velocity without bottom lock
  for (std::size_t k = 0; k < 3; ++k) m.z[VelocityZ::u + k] = msg.velocity[k];
  out.parts.push_back(m);
  return Decoded::Ok;
}

void read_keys(const Config& s, const Config&, int, SensorSpec&, UnderwaterSensorSettings& out) {
  out.dvl_noise = read_noise<3>(s.child("noise"));
}

}  // namespace

const SensorKindInfo& velocity() {
  // u, v, w (m/s): DVLs track to about 9 m/s
  static constexpr SensorKindInfo row{SensorKind::Velocity, "velocity", "underwater", 3,
                                      {{-10.0, -10.0, -10.0}, {10.0, 10.0, 10.0}},
                                      decode_dvl, read_keys};
  return row;
}

}  // namespace kfloc::estimator::kinds
