// Truth world: rotations, the motion model and the kinematics of the mission.
#include <gtest/gtest.h>

#include <cmath>

#include "kfloc/scenario/underwater_vehicle.hpp"

using namespace kfloc;
using namespace kfloc::scenario;

namespace {
MissionSpec survey() {
  MissionSpec m;
  m.start_position = Vec3(-10.0, 0.0, 2.0);
  m.lawnmower.legs = 4;
  m.lawnmower.leg_length = 60.0;
  m.lawnmower.leg_spacing = 20.0;
  m.lawnmower.depths = {5.0, 12.0};
  m.waypoints = lawnmower_waypoints(m.lawnmower);
  m.vehicle.current = Vec3(0.05, 0.1, 0.0);
  return m;
}
}  // namespace

TEST(Rotation, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_NEAR(wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2 * M_PI, 1e-12);
}

TEST(Rotation, ZyxConventionAndEulerRates) {
  // Yaw 90 deg: body forward points east.
  const Eigen::Vector3d east = rotation_zyx(Vec3(0, 0, M_PI / 2)) * Vec3::UnitX();
  EXPECT_TRUE(east.isApprox(Vec3::UnitY(), 1e-12));
  // Pitch up: body forward points up (negative z in NED).
  EXPECT_LT((rotation_zyx(Vec3(0, 0.2, 0)) * Vec3::UnitX()).z(), 0.0);
  const Vec3 rpy(0.1, -0.2, 2.0), rates(0.03, -0.02, 0.1);
  EXPECT_TRUE(body_rates(rpy, euler_rates(rpy, rates)).isApprox(rates, 1e-12));
}

TEST(MotionModel, PropagatingOneStepReproducesTheNextSimulatorState) {
  UnderwaterVehicle vehicle(survey());
  for (int k = 0; k < 20000; ++k) {
    const TruthState before = vehicle.state();
    vehicle.step();
    const TruthState predicted = propagate(before, vehicle.step_seconds());
    const TruthState& after = vehicle.state();
    ASSERT_EQ(predicted.utime, after.utime);
    ASSERT_TRUE(predicted.position.isApprox(after.position, 1e-12)) << k;
    ASSERT_LT((predicted.attitude - after.attitude).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
}

TEST(Mission, LawnMowerWaypointsAlternateAndChangeDepth) {
  const auto w = lawnmower_waypoints(survey().lawnmower);
  ASSERT_EQ(w.size(), 8u);
  EXPECT_TRUE(w[0].isApprox(Vec3(0, 0, 5)));
  EXPECT_TRUE(w[1].isApprox(Vec3(60, 0, 5)));
  EXPECT_TRUE(w[2].isApprox(Vec3(60, 20, 12)));  // second leg back, starboard, deeper
  EXPECT_TRUE(w[3].isApprox(Vec3(0, 20, 12)));
}

TEST(Mission, KinematicsAreConsistent) {
  MissionSpec m = survey();
  UnderwaterVehicle vehicle(m);
  const double dt = vehicle.step_seconds();
  double max_turn = 0.0, max_pitch = 0.0, min_z = 1e9, max_z = -1e9;
  for (int k = 0; k < 60000; ++k) {  // ten minutes
    const TruthState s = vehicle.state();
    // Ground speed ~1 m/s: surge 1 m/s plus the 0.11 m/s current.
    ASSERT_NEAR(s.velocity_world.norm(), 1.0, m.vehicle.current.norm() + 1e-9);
    // Through-water velocity along body x: v_world - current = R [U 0 0]^T.
    const Vec3 through_water =
        rotation_zyx(s.attitude).transpose() * (s.velocity_world - m.vehicle.current);
    ASSERT_TRUE(through_water.isApprox(Vec3(m.vehicle.speed, 0, 0), 1e-9));
    ASSERT_TRUE(s.velocity_body.isApprox(rotation_zyx(s.attitude).transpose() *
                                             s.velocity_world, 1e-12));
    // Pitch consistent with the depth rate: z_dot = -U sin(pitch) (no vertical current).
    ASSERT_NEAR(s.velocity_world.z(), -m.vehicle.speed * std::sin(s.attitude.y()), 1e-9);
    const Vec3 e_dot = euler_rates(s.attitude, s.angular_rate);
    max_turn = std::max(max_turn, std::fabs(e_dot.z()));
    max_pitch = std::max(max_pitch, std::fabs(s.attitude.y()));
    min_z = std::min(min_z, s.position.z());
    max_z = std::max(max_z, s.position.z());
    vehicle.step();
    // The velocity published is the one that moved the vehicle.
    ASSERT_TRUE(vehicle.state().position.isApprox(s.position + s.velocity_world * dt, 1e-12));
  }
  EXPECT_LE(max_turn, m.vehicle.max_turn_rate + 1e-12);
  EXPECT_GT(max_turn, 0.9 * m.vehicle.max_turn_rate);  // it does turn at the legs' ends
  EXPECT_LE(max_pitch, m.vehicle.max_pitch + 1e-9);
  EXPECT_NEAR(min_z, 2.0, 1e-9);
  EXPECT_GT(max_z, 11.5);
  EXPECT_GE(vehicle.waypoints_reached(), m.waypoints.size());  // a full survey in 10 min
}
