#include "kfloc/scenario/truth_state.hpp"

namespace kfloc::scenario {

bool TruthState::finite() const {
  return position.allFinite() && attitude.allFinite() && velocity_world.allFinite() &&
         velocity_body.allFinite() && angular_rate.allFinite();
}

TruthState propagate(const TruthState& s, double dt) {
  TruthState out = s;
  out.utime = s.utime + to_utime(dt);
  out.position = s.position + s.velocity_world * dt;
  out.attitude = s.attitude + euler_rates(s.attitude, s.angular_rate) * dt;
  out.attitude.x() = wrap_angle(out.attitude.x());
  out.attitude.z() = wrap_angle(out.attitude.z());
  out.velocity_body = rotation_zyx(out.attitude).transpose() * s.velocity_world;
  return out;
}

}  // namespace kfloc::scenario
