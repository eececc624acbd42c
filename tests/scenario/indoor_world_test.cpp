// The indoor truth world: segment intersection and line of sight (crossing, touching,
// grazing a wall's end, collinear, parallel), the floor plan and route of
// config/indoor.yaml, the route expansion, and the differential-drive robot's kinematics
// (unicycle, bounded acceleration and turn rate, stops, the whole route without touching
// a wall).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "kfloc/scenario/diff_drive_robot.hpp"
#include "kfloc/scenario/geometry2d.hpp"
#include "kfloc/scenario/rotation.hpp"
#include "kfloc/scenario/scenario.hpp"

using namespace kfloc;
using namespace kfloc::scenario;

namespace {
std::string source_dir() {
  const char* dir = std::getenv("KFLOC_SOURCE_DIR");
  return dir != nullptr ? dir : KFLOC_TEST_SOURCE_DIR;
}
Scenario indoor() { return load_scenario(source_dir() + "/config/indoor.yaml"); }
Segment seg(double x1, double y1, double x2, double y2) { return {{x1, y1}, {x2, y2}}; }
}  // namespace

TEST(SegmentIntersection, ProperCrossingAndSeparateSegments) {
  EXPECT_TRUE(segments_intersect(seg(0, 0, 2, 2), seg(0, 2, 2, 0)));
  EXPECT_FALSE(segments_intersect(seg(0, 0, 1, 1), seg(2, 0, 3, -1)));
  // The lines cross, the segments do not (the crossing lies beyond one of them).
  EXPECT_FALSE(segments_intersect(seg(0, 0, 1, 0), seg(2, -1, 2, 1)));
  EXPECT_FALSE(segments_intersect(seg(0, 0, 4, 0), seg(2, 0.5, 2, 3)));
}

TEST(SegmentIntersection, TouchingAnEndpointCounts) {
  EXPECT_TRUE(segments_intersect(seg(0, 0, 2, 0), seg(2, 0, 2, 5)));  // end on end
  EXPECT_TRUE(segments_intersect(seg(0, 0, 4, 0), seg(2, 0, 2, 5)));  // end on interior
  EXPECT_TRUE(segments_intersect(seg(2, 0, 2, 5), seg(0, 0, 4, 0)));  // symmetric
  // Grazing: a beam through the very end of a wall hits its edge.
  EXPECT_TRUE(segments_intersect(seg(0, -1, 4, 1), seg(2, 0, 2, -3)));
  // ... and a beam passing 1 mm beside that end does not.
  EXPECT_FALSE(segments_intersect(seg(0, -1, 4, 1), seg(2, 0.001, 2, 3)));
}

TEST(SegmentIntersection, CollinearOverlapCountsParallelDoesNot) {
  EXPECT_TRUE(segments_intersect(seg(0, 0, 3, 0), seg(2, 0, 5, 0)));
  EXPECT_FALSE(segments_intersect(seg(0, 0, 1, 0), seg(2, 0, 5, 0)));     // collinear, apart
  EXPECT_FALSE(segments_intersect(seg(0, 0, 5, 0), seg(0, 0.01, 5, 0.01)));  // parallel
}

TEST(SegmentDistance, ToInteriorAndEndpoints) {
  EXPECT_DOUBLE_EQ(distance_to_segment({1, 2}, seg(0, 0, 4, 0)), 2.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({7, 4}, seg(0, 0, 4, 0)), 5.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({-3, 0}, seg(0, 0, 4, 0)), 3.0);
}

TEST(FloorPlan, LineOfSightThroughDoorsAndAcrossWalls) {
  const auto s = indoor();
  const FloorPlan& w = s.world;
  // Along the corridor.
  EXPECT_TRUE(w.line_of_sight({8, 20}, {60, 20}));
  // Corridor -> room S2 through its door (x 36..38 at y = 18), and not through the wall.
  EXPECT_TRUE(w.line_of_sight({37, 20}, {37, 5}));
  EXPECT_FALSE(w.line_of_sight({30, 20}, {30, 5}));
  // A reflector on the corridor face (y = 18.05) is hidden from the room behind it.
  const Landmark* r3 = w.landmark(3);
  ASSERT_NE(r3, nullptr);
  EXPECT_TRUE(w.line_of_sight({30, 20}, r3->position));
  EXPECT_FALSE(w.line_of_sight({30, 10}, r3->position));
  // Grazing the door post (38, 18) exactly is blocked.
  EXPECT_FALSE(w.line_of_sight({36, 20}, {40, 16}));
}

TEST(FloorPlan, ConfigHas25To40LandmarksOffTheWallsInsideTheFloor) {
  const auto s = indoor();
  EXPECT_EQ(s.vehicle, "indoor");
  EXPECT_EQ(s.world.size, Vec2(100, 40));
  EXPECT_GE(s.world.landmarks.size(), 25u);
  EXPECT_LE(s.world.landmarks.size(), 40u);
  for (const auto& l : s.world.landmarks) {
    EXPECT_GE(s.world.clearance(l.position), 0.01) << l.id;
    EXPECT_TRUE(l.position.x() > 0 && l.position.x() < 100 && l.position.y() > 0 &&
                l.position.y() < 40);
  }
}

TEST(Route, LoopsUnrollInDrivingOrder) {
  std::vector<RouteWaypoint> w;
  for (int i = 0; i < 5; ++i) w.push_back({Vec2(i, 0), 0.0});
  const auto e = expand_route(w, {RouteLoop{1, 3, 3}});
  std::vector<double> xs;
  for (const auto& p : e) xs.push_back(p.at.x());
  EXPECT_EQ(xs, (std::vector<double>{0, 1, 2, 3, 1, 2, 3, 1, 2, 3, 4}));
}

TEST(Route, ConfigRouteHasStopsALoopAndClearLegs) {
  const auto s = indoor();
  EXPECT_EQ(s.route.expanded.size(), s.route.waypoints.size() + 4);  // loop 9..12 twice
  int stops = 0;
  for (const auto& w : s.route.waypoints) stops += w.stop > 0.0;
  EXPECT_EQ(stops, 2);
  EXPECT_EQ(check_route(s.route, s.world, 0.5), "");
  // A leg through a wall is reported.
  RouteSpec bad = s.route;
  bad.expanded.insert(bad.expanded.begin(), RouteWaypoint{Vec2(30, 5), 0.0});
  EXPECT_NE(check_route(bad, s.world, 0.5).find("passes 0 m from wall"), std::string::npos);
}

TEST(DiffDriveRobot, StepIsTheUnicycleWithRatesHeldAndPropagateReproducesIt) {
  const auto s = indoor();
  DiffDriveRobot robot(s.route, s.robot, 0.01);
  for (int k = 0; k < 3000; ++k) {
    const TruthState a = robot.state();
    robot.step();
    const TruthState& b = robot.state();
    const double v = a.velocity_body.x(), w = a.angular_rate.z(), th = a.attitude.z();
    ASSERT_NEAR(b.position.x(), a.position.x() + v * std::cos(th) * 0.01, 1e-12);
    ASSERT_NEAR(b.position.y(), a.position.y() + v * std::sin(th) * 0.01, 1e-12);
    ASSERT_NEAR(wrap_angle(b.attitude.z() - th - w * 0.01), 0.0, 1e-12);
    // Planar: no z motion, no roll or pitch, no sideslip.
    ASSERT_EQ(b.position.z(), 0.0);
    ASSERT_EQ(b.attitude.x(), 0.0);
    ASSERT_EQ(b.velocity_body.y(), 0.0);
    const TruthState p = propagate(a, 0.01);
    ASSERT_NEAR((p.position - b.position).norm(), 0.0, 1e-12);
    ASSERT_NEAR(wrap_angle(p.attitude.z() - b.attitude.z()), 0.0, 1e-12);
  }
}

TEST(DiffDriveRobot, RespectsSpeedAccelerationAndTurnLimits) {
  const auto s = indoor();
  const RobotSpec& lim = s.robot;
  DiffDriveRobot robot(s.route, s.robot, 0.01);
  double v_prev = robot.speed(), w_prev = robot.turn_rate(), v_max = 0.0, w_max = 0.0;
  for (int k = 0; k < 42000; ++k) {
    robot.step();
    const double v = robot.speed(), w = robot.turn_rate();
    ASSERT_LE(std::fabs(v - v_prev), lim.max_accel * 0.01 + 1e-12);
    ASSERT_LE(std::fabs(w - w_prev), lim.max_turn_accel * 0.01 + 1e-12);
    ASSERT_LE(std::fabs(w), lim.max_turn_rate + 1e-12);
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, lim.speed + 1e-12);
    v_max = std::max(v_max, v);
    w_max = std::max(w_max, std::fabs(w));
    v_prev = v;
    w_prev = w;
  }
  EXPECT_NEAR(v_max, lim.speed, 1e-9);  // cruises at the configured speed
  EXPECT_NEAR(w_max, lim.max_turn_rate, 1e-9);
}

TEST(DiffDriveRobot, DrivesTheWholeRouteWithStopsAndNeverTouchesAWall) {
  const auto s = indoor();
  DiffDriveRobot robot(s.route, s.robot, 0.01);
  const double half_width = 0.5 * s.robot.track;
  double min_clearance = 1e9, stopped_time = 0.0;
  const auto steps = static_cast<int>(s.duration / 0.01);
  for (int k = 0; k < steps; ++k) {
    robot.step();
    min_clearance = std::min(min_clearance, s.world.clearance(robot.state().position.head<2>()));
    if (robot.stopped_at_waypoint() && robot.speed() == 0.0) stopped_time += 0.01;
  }
  // Every waypoint of the unrolled route reached within scenario.duration, back at the start.
  EXPECT_GE(robot.waypoints_reached(), s.route.expanded.size());
  EXPECT_LT((robot.state().position.head<2>() - s.route.expanded.back().at).norm(), 0.5);
  EXPECT_GT(min_clearance, half_width + 0.2);
  // Two stops of 5 s each (standing still: the last one may still be running).
  EXPECT_GT(stopped_time, 8.0);
}

TEST(IndoorScenario, RejectsALandmarkOnAWallAndAMissionBesideAWorld) {
  const std::string base =
      "scenario: {name: t, seed: 1, duration: 10}\n"
      "world:\n  size: [10, 10]\n  walls: [[[0, 0], [10, 0]], [[5, 0], [5, 4]]]\n"
      "  landmarks: [{id: 1, position: [5.0, 2.0]}]\n"
      "route: {start: {position: [2, 5]}, waypoints: [[8, 5]]}\nrobot: {}\n"
      "sensors: {preset: none, odometry: {period: 0.02}, lrf: {period: 0.2}}\n";
  try {
    parse_scenario(base, "test.yaml", ".");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:5: key 'world.landmarks[0].position'"),
              std::string::npos)
        << e.what();
  }
  std::string moved = base;
  moved.replace(moved.find("[5.0, 2.0]"), 10, "[5.5, 2.0]");
  EXPECT_NO_THROW(parse_scenario(moved, "test.yaml", "."));
  EXPECT_THROW(parse_scenario(moved + "mission: {}\n", "test.yaml", "."), ConfigError);
  // Experiment sections of the estimator are ignored by the simulation.
  EXPECT_NO_THROW(parse_scenario(moved + "estimator_ekf_fixed: {model: indoor}\n",
                                          "test.yaml", "."));
}

// The kidnapped robot (kidnap.hpp): at the configured time the pose jumps by the offset and
// rotation, the wheel speeds (what the odometry integrates) do not; before it and without it
// the robot is the same robot.
TEST(DiffDriveRobot, KidnappingTeleportsThePoseOnceAndKeepsTheWheelSpeeds) {
  const Scenario s = indoor();
  EXPECT_FALSE(s.kidnap.enabled);  // config/indoor.yaml: off unless asked for
  KidnapSpec k;
  k.enabled = true;
  k.time = 10.0;
  k.offset = Vec2(10.0, 0.0);
  k.rotation = M_PI / 2;
  DiffDriveRobot plain(s.route, s.robot, 0.01), kidnapped(s.route, s.robot, 0.01, k);
  while (kidnapped.state().utime < to_utime(10.0) - to_utime(0.01)) {
    plain.step();
    kidnapped.step();
    ASSERT_EQ(plain.state().position, kidnapped.state().position);
    EXPECT_FALSE(kidnapped.kidnapped());
  }
  const double v = kidnapped.speed(), w = kidnapped.turn_rate();
  kidnapped.step();
  plain.step();
  ASSERT_TRUE(kidnapped.kidnapped());
  EXPECT_EQ(kidnapped.state().utime, to_utime(10.0));
  // One step of motion plus the offset, the heading turned by 90 deg.
  EXPECT_NEAR((kidnapped.state().position.head<2>() - plain.state().position.head<2>() -
               k.offset).norm(), 0.0, 1e-12);
  EXPECT_NEAR(wrap_angle(kidnapped.state().attitude.z() - plain.state().attitude.z() - k.rotation),
              0.0, 1e-12);
  // The rates are decided after the jump (towards the same waypoint), but the speed can
  // only change by the acceleration limit over one step: no jump in the wheel travel.
  EXPECT_LE(std::fabs(kidnapped.speed() - v), s.robot.max_accel * 0.01 + 1e-12);
  EXPECT_LE(std::fabs(kidnapped.turn_rate() - w), s.robot.max_turn_accel * 0.01 + 1e-12);
  // Only once.
  const auto p = kidnapped.state().position;
  kidnapped.step();
  EXPECT_LT((kidnapped.state().position - p).norm(), 0.02);
}

TEST(IndoorScenario, KidnapSectionIsReadCheckedAndWrittenBack) {
  const std::string base =
      "scenario: {name: t, seed: 1, duration: 10}\n"
      "world:\n  size: [10, 10]\n  walls: [[[0, 0], [10, 0]]]\n"
      "  landmarks: [{id: 1, position: [5.0, 2.0]}]\n"
      "route: {start: {position: [2, 5]}, waypoints: [[8, 5]]}\nrobot: {}\n"
      "sensors: {preset: none, odometry: {period: 0.02}, lrf: {period: 0.2}}\n";
  const Scenario s = parse_scenario(
      base + "kidnap: {enabled: true, time: 4.5, offset: [1.0, -2.0], rotation_deg: 90.0}\n",
      "test.yaml", ".");
  EXPECT_TRUE(s.kidnap.enabled);
  EXPECT_EQ(s.kidnap.time, 4.5);
  EXPECT_EQ(s.kidnap.offset, Vec2(1.0, -2.0));
  EXPECT_NEAR(s.kidnap.rotation, M_PI / 2, 1e-15);
  const Scenario again = parse_scenario(resolved_yaml(s), "again.yaml", ".");
  EXPECT_TRUE(again.kidnap.enabled);
  EXPECT_EQ(again.kidnap.offset, s.kidnap.offset);
  EXPECT_NEAR(again.kidnap.rotation, s.kidnap.rotation, 1e-15);
  const auto fails = [&](const std::string& kidnap, const std::string& key) {
    try {
      parse_scenario(base + kidnap, "test.yaml", ".");
      ADD_FAILURE() << kidnap;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails("kidnap: {enabled: true, time: -1, offset: [1, 0], rotation_deg: 0}\n", "kidnap.time");
  fails("kidnap: {enabled: true, time: 1, offset: [1], rotation_deg: 0}\n", "kidnap.offset");
  fails("kidnap: {enabled: true, time: 1, offset: [1, 0]}\n", "kidnap.rotation_deg");
  fails("kidnap: {enabled: true, time: 1, offset: [1, 0], rotation_deg: 0, at: 3}\n", "kidnap.at");
}
