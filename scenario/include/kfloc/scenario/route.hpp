#pragma once
// The route of the indoor robot (`route:`) and its geometry and limits (`robot:`):
// waypoints, each with an optional stop (seconds standing still at it), loops that run
// a stretch of the route several times, and the unicycle's kinematic bounds.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/scenario/floor_plan.hpp"

namespace kfloc::scenario {

struct RouteWaypoint {
  Vec2 at = Vec2::Zero();
  double stop = 0.0;  // s standing still once reached, 0 = drive through
};

struct RouteLoop {
  int from = 0;   // first waypoint of the loop (index into the written list)
  int to = 0;     // last waypoint of the loop
  int times = 1;  // how often the stretch from..to is driven (>= 1)
};

struct RouteSpec {
  Vec2 start = Vec2::Zero();
  double start_heading = 0.0;             // rad
  bool repeat = true;                     // after the last waypoint start over
  std::vector<RouteWaypoint> waypoints;   // as written
  std::vector<RouteLoop> loops;
  std::vector<RouteWaypoint> expanded;    // the waypoints in driving order (loops unrolled)
};

struct RobotSpec {
  double wheel_radius = 0.1;              // m, nominal
  double track = 0.5;                     // m, nominal wheel separation
  double speed = 0.8;                     // m/s cruise
  double max_accel = 0.5;                 // m/s^2
  double max_turn_rate = 0.7853981634;    // rad/s (45 deg/s)
  double max_turn_accel = 1.5707963268;   // rad/s^2 (90 deg/s^2)
  double heading_gain = 1.5;              // 1/s
  double acceptance_radius = 0.4;         // m
};

// The written waypoints with every loop unrolled: the stretch from..to appears `times`
// times in a row. Loops must not overlap (checked by read_route()).
std::vector<RouteWaypoint> expand_route(const std::vector<RouteWaypoint>& waypoints,
                                        const std::vector<RouteLoop>& loops);

RouteSpec read_route(const Config& route);
RobotSpec read_robot(const Config& robot);
YAML::Node route_to_yaml(const RouteSpec& route);
YAML::Node robot_to_yaml(const RobotSpec& robot);

// Every straight leg of the route (start -> first, ..., last -> first when repeating)
// keeps `clearance` metres from every wall; returns a description of the first leg that
// does not, or an empty string.
std::string check_route(const RouteSpec& route, const FloorPlan& plan, double clearance);

}  // namespace kfloc::scenario
