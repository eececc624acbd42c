#include "kfloc/scenario/route.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "kfloc/common/yaml_emit.hpp"
#include "kfloc/scenario/rotation.hpp"

namespace kfloc::scenario {
namespace {
constexpr double kDeg = M_PI / 180.0;

Vec2 point(const YAML::Node& n) {
  const auto v = n.as<std::vector<double>>();
  if (v.size() != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1])) throw YAML::Exception({}, "");
  return {v[0], v[1]};
}

// One waypoint: [x, y] or {at: [x, y], stop: s}.
RouteWaypoint read_waypoint(const Config& c, const YAML::Node& n, size_t i) {
  const std::string key = "waypoints[" + std::to_string(i) + "]";
  const std::string shape = "must be [x, y] or {at: [x, y], stop: seconds}";
  RouteWaypoint w;
  try {
    if (n.IsSequence()) {
      w.at = point(n);
      return w;
    }
    if (!n.IsMap() || !n["at"]) c.fail(key, shape);
    for (const auto& kv : n) {
      const auto k = kv.first.as<std::string>();
      if (k != "at" && k != "stop") c.fail(key + "." + k, "is not a waypoint key (at, stop)");
    }
    w.at = point(n["at"]);
    if (n["stop"]) w.stop = n["stop"].as<double>();
  } catch (const YAML::Exception&) {
    c.fail(key, shape);
  }
  if (!(std::isfinite(w.stop) && w.stop >= 0.0)) c.fail(key + ".stop", "must be >= 0 seconds");
  return w;
}
}  // namespace

std::vector<RouteWaypoint> expand_route(const std::vector<RouteWaypoint>& waypoints,
                                        const std::vector<RouteLoop>& loops) {
  std::vector<RouteWaypoint> out;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    out.push_back(waypoints[i]);
    for (const auto& l : loops) {
      if (static_cast<size_t>(l.to) != i) continue;
      for (int k = 1; k < l.times; ++k) {
        out.insert(out.end(), waypoints.begin() + l.from, waypoints.begin() + l.to + 1);
      }
    }
  }
  return out;
}

RouteSpec read_route(const Config& c) {
  RouteSpec r;
  const Config start = c.child("start");
  r.start = start.get_vector("position", 2);
  r.start_heading = wrap_angle(start.get<double>("heading_deg", 0.0) * kDeg);
  if (!std::isfinite(r.start_heading)) start.fail("heading_deg", "must be finite");
  r.repeat = c.get<bool>("repeat", r.repeat);
  const YAML::Node list = c.node()["waypoints"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    c.fail("waypoints", "must be a list of waypoints [x, y] or {at: [x, y], stop: seconds}");
  }
  c.ignore("waypoints");
  for (size_t i = 0; i < list.size(); ++i) r.waypoints.push_back(read_waypoint(c, list[i], i));
  const int n = static_cast<int>(r.waypoints.size());
  if (c.has("loops")) {
    for (const Config& l : c.sequence("loops")) {
      RouteLoop loop;
      loop.from = l.get<int>("from");
      loop.to = l.get<int>("to");
      loop.times = l.get<int>("times");
      if (loop.from < 0 || loop.from >= n) l.fail("from", "must index a waypoint");
      if (loop.to < loop.from || loop.to >= n) l.fail("to", "must index a waypoint >= from");
      if (loop.times < 1) l.fail("times", "must be >= 1");
      for (const auto& other : r.loops) {
        if (loop.from <= other.to && other.from <= loop.to) l.fail("from", "loops must not overlap");
      }
      r.loops.push_back(loop);
    }
  } else {
    c.ignore("loops");
  }
  r.expanded = expand_route(r.waypoints, r.loops);
  return r;
}

RobotSpec read_robot(const Config& c) {
  RobotSpec b;
  b.wheel_radius = c.get_positive("wheel_radius", b.wheel_radius);
  b.track = c.get_positive("track", b.track);
  b.speed = c.get_positive("speed", b.speed);
  b.max_accel = c.get_positive("max_accel", b.max_accel);
  b.max_turn_rate = c.get_positive("max_turn_rate_deg", b.max_turn_rate / kDeg) * kDeg;
  b.max_turn_accel = c.get_positive("max_turn_accel_deg", b.max_turn_accel / kDeg) * kDeg;
  b.heading_gain = c.get_positive("heading_gain", b.heading_gain);
  b.acceptance_radius = c.get_positive("acceptance_radius", b.acceptance_radius);
  return b;
}

YAML::Node route_to_yaml(const RouteSpec& r) {
  YAML::Node n;
  n["start"]["position"] = yaml_list(Eigen::VectorXd(r.start));
  n["start"]["heading_deg"] = yaml_number(r.start_heading / kDeg);
  n["repeat"] = r.repeat;
  YAML::Node points(YAML::NodeType::Sequence);
  for (const auto& w : r.waypoints) {
    YAML::Node p;
    p["at"] = yaml_list(Eigen::VectorXd(w.at));
    p["stop"] = yaml_number(w.stop);
    p.SetStyle(YAML::EmitterStyle::Flow);
    points.push_back(p);
  }
  n["waypoints"] = points;
  YAML::Node loops(YAML::NodeType::Sequence);
  for (const auto& l : r.loops) {
    YAML::Node m;
    m["from"] = l.from;
    m["to"] = l.to;
    m["times"] = l.times;
    m.SetStyle(YAML::EmitterStyle::Flow);
    loops.push_back(m);
  }
  n["loops"] = loops;
  return n;
}

YAML::Node robot_to_yaml(const RobotSpec& b) {
  YAML::Node n;
  n["wheel_radius"] = yaml_number(b.wheel_radius);
  n["track"] = yaml_number(b.track);
  n["speed"] = yaml_number(b.speed);
  n["max_accel"] = yaml_number(b.max_accel);
  n["max_turn_rate_deg"] = yaml_number(b.max_turn_rate / kDeg);
  n["max_turn_accel_deg"] = yaml_number(b.max_turn_accel / kDeg);
  n["heading_gain"] = yaml_number(b.heading_gain);
  n["acceptance_radius"] = yaml_number(b.acceptance_radius);
  return n;
}

std::string check_route(const RouteSpec& r, const FloorPlan& plan, double clearance) {
  std::vector<Vec2> points{r.start};
  for (const auto& w : r.expanded) points.push_back(w.at);
  if (r.repeat) points.push_back(r.expanded.front().at);
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const Segment leg{points[i], points[i + 1]};
    for (size_t j = 0; j < plan.walls.size(); ++j) {
      const Segment& w = plan.walls[j];
      // Closest approach of two segments that do not cross: at one of the four endpoints.
      const double d = segments_intersect(leg, w)
                           ? 0.0
                           : std::min({distance_to_segment(leg.a, w), distance_to_segment(leg.b, w),
                                       distance_to_segment(w.a, leg), distance_to_segment(w.b, leg)});
      if (d < clearance) {
        std::ostringstream s;
        s << "the route leg (" << leg.a.x() << ", " << leg.a.y() << ") -> (" << leg.b.x() << ", "
          << leg.b.y() << ") passes " << d << " m from wall " << j << " (needs " << clearance
          << " m)";
        return s.str();
      }
    }
  }
  return {};
}

}  // namespace kfloc::scenario
