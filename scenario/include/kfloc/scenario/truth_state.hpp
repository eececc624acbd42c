#pragma once
// The true state of the vehicle at one instant, and the kinematic motion model that
// carries it forward over a short interval (thesis Table 2.6: a measurement between two
// simulator steps uses the last true state propagated by the motion model).

#include <cstdint>

#include "kfloc/common/clock.hpp"
#include "kfloc/scenario/rotation.hpp"

namespace kfloc::scenario {

struct TruthState {
  Utime utime = 0;          // simulated time, us since mission start
  std::int64_t seq = 0;     // simulator step index
  Vec3 position = Vec3::Zero();        // world NED, m
  Vec3 attitude = Vec3::Zero();        // roll, pitch, yaw (ZYX), rad
  Vec3 velocity_world = Vec3::Zero();  // m/s
  Vec3 velocity_body = Vec3::Zero();   // m/s, = R^T velocity_world
  Vec3 angular_rate = Vec3::Zero();    // body rates p, q, r, rad/s

  bool finite() const;
};

// Constant world velocity and constant body rates for `dt` seconds (dt >= 0, short):
//   p(t+dt) = p + v_world dt,  euler(t+dt) = euler + E(euler) omega dt,
//   v_body(t+dt) = R(euler(t+dt))^T v_world.
// This is exactly the integration step of the simulator, so propagating a sample by one
// step reproduces the next sample.
TruthState propagate(const TruthState& state, double dt);

}  // namespace kfloc::scenario
