#include "kfloc/scenario/underwater_vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kfloc::scenario {
namespace {
constexpr double kGravity = 9.81;
constexpr double kPitchTimeConstant = 2.0;  // s
constexpr double kRollTimeConstant = 1.0;   // s

double clamp_abs(double value, double bound) { return std::clamp(value, -bound, bound); }
}  // namespace

UnderwaterVehicle::UnderwaterVehicle(MissionSpec mission, double step)
    : mission_(std::move(mission)), step_(step), step_us_(to_utime(step)) {
  if (mission_.waypoints.empty()) throw std::invalid_argument("mission has no waypoints");
  if (!(step > 0.0)) throw std::invalid_argument("simulator step must be > 0");
  state_.position = mission_.start_position;
  state_.attitude = Vec3(0.0, 0.0, mission_.start_yaw);
  update_waypoint();
  decide_rates();
}

void UnderwaterVehicle::update_waypoint() {
  const std::size_t n = mission_.waypoints.size();
  for (std::size_t guard = 0; guard < n; ++guard) {
    if (waypoint_ >= n) return;  // mission done, not repeating: hold the last target
    const Vec3& target = mission_.waypoints[waypoint_];
    const double horizontal = (target.head<2>() - state_.position.head<2>()).norm();
    if (horizontal > mission_.vehicle.acceptance_radius) return;
    ++reached_;
    if (waypoint_ + 1 < n) {
      ++waypoint_;
    } else if (mission_.repeat) {
      waypoint_ = 0;
    } else {
      waypoint_ = n;  // done: keep circling the last waypoint
      return;
    }
  }
}

void UnderwaterVehicle::decide_rates() {
  const VehicleLimits& lim = mission_.vehicle;
  const Vec3& target = mission_.waypoints[std::min(waypoint_, mission_.waypoints.size() - 1)];
  const Vec3& euler = state_.attitude;

  const Vec3 to_target = target - state_.position;
  const double bearing = std::atan2(to_target.y(), to_target.x());
  const double yaw_rate_ref =
      clamp_abs(lim.yaw_gain * wrap_angle(bearing - euler.z()), lim.max_turn_rate);
  const double max_change = lim.max_yaw_accel * step_;
  const double yaw_dot =
      euler_dot_.z() + std::clamp(yaw_rate_ref - euler_dot_.z(), -max_change, max_change);

  // z grows downwards: a target above (z_target < z) asks for pitch up (positive).
  const double pitch_ref =
      clamp_abs(std::atan((state_.position.z() - target.z()) / lim.depth_lookahead),
                lim.max_pitch);
  const double pitch_dot =
      clamp_abs((pitch_ref - euler.y()) / kPitchTimeConstant, lim.max_pitch_rate);

  const double roll_ref = std::atan(lim.speed * yaw_dot / kGravity);
  const double roll_dot = (roll_ref - euler.x()) / kRollTimeConstant;

  euler_dot_ = Vec3(roll_dot, pitch_dot, yaw_dot);
  const Eigen::Matrix3d R = rotation_zyx(euler);
  state_.velocity_world = R * Vec3(lim.speed, 0.0, 0.0) + lim.current;
  state_.velocity_body = R.transpose() * state_.velocity_world;
  state_.angular_rate = body_rates(euler, euler_dot_);
}

void UnderwaterVehicle::step() {
  state_.position += state_.velocity_world * step_;
  state_.attitude += euler_dot_ * step_;
  state_.attitude.x() = wrap_angle(state_.attitude.x());
  state_.attitude.z() = wrap_angle(state_.attitude.z());
  state_.utime += step_us_;
  ++state_.seq;
  update_waypoint();
  decide_rates();
}

}  // namespace kfloc::scenario
