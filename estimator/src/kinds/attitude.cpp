// The AHRS attitude: roll, pitch, yaw and the body rates, an input to the underwater
// process model (held between samples), not a measurement update.
#include <cmath>

#include "kfloc/ahrs_t.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"

namespace kfloc::estimator::kinds {
namespace {

Decoded decode_ahrs(const SensorSpec&, const void* data, int size, Measurement& m,
                    DecodedMessage& out) {
  ahrs_t msg{};
  if (!decode_stamped(data, size, msg, m)) return Decoded::Malformed;
  for (std::size_t k = 0; k < 3; ++k) {
    m.z[AttitudeZ::roll + k] = msg.attitude[k];
    m.z[AttitudeZ::p + k] = msg.angular_rate[k];
  }
  out.parts.push_back(m);
  return Decoded::Ok;
}

constexpr double kPi = M_PI;
constexpr double kEps = 1e-9;

}  // namespace

const SensorKindInfo& attitude() {
  // roll, pitch, yaw (rad), body rates p, q, r (rad/s)
  static constexpr SensorKindInfo row{
      SensorKind::Attitude, "attitude", "underwater", 6,
      {{-kPi - kEps, -kPi / 2 - kEps, -2 * kPi, -35.0, -35.0, -35.0},
       {kPi + kEps, kPi / 2 + kEps, 2 * kPi, 35.0, 35.0, 35.0}},
      decode_ahrs, nullptr, {}};
  return row;
}

}  // namespace kfloc::estimator::kinds
