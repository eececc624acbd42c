#pragma once
// Kinematic underwater vehicle following a mission: the ground truth of the simulation.
//
// The vehicle moves along its body x axis at the surge speed (no sideslip or angle of
// attack through the water), plus the water current. Guidance, every step:
//   heading: yaw_dot -> clamp(k_yaw * wrap(bearing to waypoint - yaw), +-max_turn_rate),
//            approached with |yaw acceleration| <= max_yaw_accel (smooth turns);
//   depth:   pitch_ref = clamp(atan((z - z_wp) / lookahead), +-max_pitch) (pitch up to rise),
//            pitch_dot = clamp((pitch_ref - pitch) / 2 s, +-max_pitch_rate);
//   roll:    the coordinated-turn bank roll_ref = atan(U yaw_dot / g), first order (1 s).
// The Euler rates are held over the step, v_world = R(euler) [U 0 0]^T + current, and the
// body rates published are the ones that produce those Euler rates, so propagate() of a
// published state by one step gives the next state exactly.

#include <cstddef>

#include "kfloc/scenario/mission.hpp"
#include "kfloc/scenario/truth_state.hpp"
#include "kfloc/scenario/truth_world.hpp"

namespace kfloc::scenario {

class UnderwaterVehicle : public TruthWorld {
 public:
  static constexpr double kDefaultStep = 0.01;  // s, the thesis' simulator step

  explicit UnderwaterVehicle(MissionSpec mission, double step = kDefaultStep);

  const TruthState& state() const override { return state_; }
  void step() override;
  std::string vehicle() const override { return "underwater"; }
  double step_seconds() const { return step_; }
  std::size_t waypoint_index() const override { return waypoint_; }
  // Number of waypoints reached so far (counts repeats).
  std::size_t waypoints_reached() const { return reached_; }

 private:
  void update_waypoint();
  void decide_rates();  // guidance: sets the Euler rates and the derived state fields

  MissionSpec mission_;
  double step_;
  Utime step_us_;
  TruthState state_;
  Vec3 euler_dot_ = Vec3::Zero();
  std::size_t waypoint_ = 0;
  std::size_t reached_ = 0;
};

}  // namespace kfloc::scenario
