#pragma once
// The indoor differential-drive robot following its route: a kinematic unicycle
//   x' = v cos(theta),  y' = v sin(theta),  theta' = omega
// with bounded acceleration |v'| <= max_accel and turn acceleration |omega'| <=
// max_turn_accel, |omega| <= max_turn_rate, integrated at the simulator step with the
// rates held over the step (the same rule as propagate(), so propagating a published
// state by one step gives the next one). Guidance, every step, towards the current
// waypoint at distance d and heading error e = wrap(bearing - theta):
//   omega_ref = clamp(heading_gain e, +-max_turn_rate)
//   v_ref     = speed * max(cos e, 0)^2               slow down (turn on the spot) for large e
//   v_ref    <= max_turn_rate d / (2 |sin e|)          the turn circle fits: no orbiting
//   v_ref    <= sqrt(2 max_accel d)                    brake into a waypoint with a stop
// Reaching a waypoint (d < acceptance_radius): drive on to the next one, or for a stop
// brake to standstill and stand `stop` seconds. The wheels: v_l,r = v -+ omega track / 2.
//
// truth_t of the indoor robot: position [x, y, 0], attitude [0, 0, theta],
// velocity_world [v cos, v sin, 0], velocity_body [v, 0, 0], angular_rate [0, 0, omega].
//
// Kidnapping (kidnap.hpp): at the first step whose time reaches kidnap.time the pose jumps
// by the offset and rotation; speed and turn rate are kept, so the wheels do not notice.

#include <cstddef>

#include "kfloc/scenario/kidnap.hpp"
#include "kfloc/scenario/route.hpp"
#include "kfloc/scenario/truth_world.hpp"

namespace kfloc::scenario {

class DiffDriveRobot : public TruthWorld {
 public:
  static constexpr double kDefaultStep = 0.01;  // s

  DiffDriveRobot(RouteSpec route, RobotSpec robot, double step = kDefaultStep,
                 KidnapSpec kidnap = {});

  const TruthState& state() const override { return state_; }
  void step() override;
  std::string vehicle() const override { return "indoor"; }
  std::size_t waypoint_index() const override { return waypoint_; }

  double speed() const { return v_; }
  double turn_rate() const { return omega_; }
  std::size_t waypoints_reached() const { return reached_; }
  bool stopped_at_waypoint() const { return dwell_until_ >= 0.0; }
  bool finished() const { return waypoint_ >= route_.expanded.size(); }
  bool kidnapped() const { return kidnapped_; }

 private:
  void update_waypoint();
  void decide_rates();
  void set_state_rates();

  RouteSpec route_;
  RobotSpec robot_;
  KidnapSpec kidnap_;
  bool kidnapped_ = false;
  double step_;
  Utime step_us_;
  TruthState state_;
  double v_ = 0.0;
  double omega_ = 0.0;
  std::size_t waypoint_ = 0;
  std::size_t reached_ = 0;
  double dwell_until_ = -1.0;  // s; >= 0 while stopping or standing at a waypoint
  bool braking_ = false;       // reached a stop waypoint, not yet at standstill
};

}  // namespace kfloc::scenario
