#include "kfloc/scenario/diff_drive_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kfloc/scenario/rotation.hpp"

namespace kfloc::scenario {
namespace {
double clamp_abs(double value, double bound) { return std::clamp(value, -bound, bound); }
// Approach `target` from `value` by at most `max_change`.
double slew(double value, double target, double max_change) {
  return value + clamp_abs(target - value, max_change);
}
}  // namespace

DiffDriveRobot::DiffDriveRobot(RouteSpec route, RobotSpec robot, double step, KidnapSpec kidnap)
    : route_(std::move(route)),
      robot_(robot),
      kidnap_(kidnap),
      step_(step),
      step_us_(to_utime(step)) {
  if (route_.expanded.empty()) throw std::invalid_argument("route has no waypoints");
  if (!(step > 0.0)) throw std::invalid_argument("simulator step must be > 0");
  state_.position = Vec3(route_.start.x(), route_.start.y(), 0.0);
  state_.attitude = Vec3(0.0, 0.0, route_.start_heading);
  update_waypoint();
  decide_rates();
}

void DiffDriveRobot::update_waypoint() {
  const double now = to_seconds(state_.utime);
  if (finished()) return;
  if (dwell_until_ >= 0.0) {  // stopping at a waypoint
    if (braking_) {
      if (v_ != 0.0 || omega_ != 0.0) return;
      braking_ = false;
      dwell_until_ = now + route_.expanded[waypoint_].stop;
    }
    if (now < dwell_until_) return;
    dwell_until_ = -1.0;
  } else {
    const RouteWaypoint& w = route_.expanded[waypoint_];
    const double d = (w.at - state_.position.head<2>()).norm();
    if (d > robot_.acceptance_radius) return;
    ++reached_;
    if (w.stop > 0.0) {  // brake, then stand; the next waypoint comes after the stop
      braking_ = true;
      dwell_until_ = now;
      return;
    }
  }
  if (waypoint_ + 1 < route_.expanded.size()) {
    ++waypoint_;
  } else if (route_.repeat) {
    waypoint_ = 0;
  } else {
    waypoint_ = route_.expanded.size();  // done: stand still
  }
}

void DiffDriveRobot::decide_rates() {
  double v_ref = 0.0, omega_ref = 0.0;
  if (!finished() && dwell_until_ < 0.0) {
    const RouteWaypoint& w = route_.expanded[waypoint_];
    const Vec2 to = w.at - state_.position.head<2>();
    const double d = to.norm();
    const double e = wrap_angle(std::atan2(to.y(), to.x()) - state_.attitude.z());
    omega_ref = clamp_abs(robot_.heading_gain * e, robot_.max_turn_rate);
    const double c = std::max(std::cos(e), 0.0);
    v_ref = robot_.speed * c * c;
    const double s = std::fabs(std::sin(e));
    if (s > 1e-9) v_ref = std::min(v_ref, robot_.max_turn_rate * d / (2.0 * s));
    if (w.stop > 0.0) v_ref = std::min(v_ref, std::sqrt(2.0 * robot_.max_accel * d));
  }
  v_ = slew(v_, v_ref, robot_.max_accel * step_);
  omega_ = slew(omega_, omega_ref, robot_.max_turn_accel * step_);
  set_state_rates();
}

void DiffDriveRobot::set_state_rates() {
  const double theta = state_.attitude.z();
  state_.velocity_world = Vec3(v_ * std::cos(theta), v_ * std::sin(theta), 0.0);
  state_.velocity_body = Vec3(v_, 0.0, 0.0);
  state_.angular_rate = Vec3(0.0, 0.0, omega_);
}

void DiffDriveRobot::step() {
  state_.position += state_.velocity_world * step_;
  state_.attitude.z() = wrap_angle(state_.attitude.z() + omega_ * step_);
  state_.utime += step_us_;
  ++state_.seq;
  if (kidnap_.enabled && !kidnapped_ && state_.utime >= to_utime(kidnap_.time)) {
    state_.position.head<2>() += kidnap_.offset;
    state_.attitude.z() = wrap_angle(state_.attitude.z() + kidnap_.rotation);
    kidnapped_ = true;
  }
  update_waypoint();
  decide_rates();
}

}  // namespace kfloc::scenario
