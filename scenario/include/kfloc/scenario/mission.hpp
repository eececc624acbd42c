#pragma once
// A mission for the simulated underwater vehicle: the start pose, the vehicle's
// kinematic limits and the list of waypoints it follows (given directly or generated as
// a lawn-mower survey). Read from the `mission:` section of a scenario file.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/scenario/rotation.hpp"

namespace kfloc::scenario {

struct VehicleLimits {
  double speed = 1.0;              // through-water surge speed, m/s
  double max_turn_rate = 0.10472;  // |yaw rate| bound, rad/s (6 deg/s)
  double max_yaw_accel = 0.05236;  // |yaw acceleration| bound, rad/s^2 (3 deg/s^2)
  double yaw_gain = 0.8;           // yaw rate command per rad of heading error, 1/s
  double max_pitch = 0.2618;       // |pitch| bound, rad (15 deg)
  double max_pitch_rate = 0.05236; // |pitch rate| bound, rad/s (3 deg/s)
  double depth_lookahead = 10.0;   // pitch command = atan(depth error / lookahead), m
  double acceptance_radius = 4.0;  // horizontal distance at which a waypoint counts as reached, m
  Vec3 current = Vec3::Zero();     // water current in the world frame, m/s
};

struct LawnMower {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // start of the first leg (north, east), m
  double heading = 0.0;        // direction of the first leg, rad
  double leg_length = 100.0;   // m
  double leg_spacing = 20.0;   // distance between legs, towards starboard of `heading`, m
  int legs = 5;
  std::vector<double> depths{5.0};  // depth of leg i is depths[i % size], m
};

struct MissionSpec {
  std::string type = "lawnmower";  // "lawnmower" or "waypoints"
  Vec3 start_position = Vec3::Zero();
  double start_yaw = 0.0;          // rad
  bool repeat = true;              // after the last waypoint start over at the first
  VehicleLimits vehicle;
  LawnMower lawnmower;             // used when type == "lawnmower"
  std::vector<Vec3> waypoints;     // the route (generated for a lawn-mower survey)
};

// The waypoints of a lawn-mower survey: two per leg (start, end), legs alternating in
// direction, each at its own depth (the depth change happens in the turn between legs).
std::vector<Vec3> lawnmower_waypoints(const LawnMower& survey);

// Reads `mission:`; throws ConfigError (file, key, line) on bad input.
MissionSpec read_mission(const Config& mission);
// The mission in the same schema, every default filled in (angles in degrees as read).
YAML::Node mission_to_yaml(const MissionSpec& mission);

}  // namespace kfloc::scenario
