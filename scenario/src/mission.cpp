#include "kfloc/scenario/mission.hpp"

#include <cmath>

#include "kfloc/common/yaml_emit.hpp"

namespace kfloc::scenario {
namespace {
constexpr double kDeg = M_PI / 180.0;

double get_deg(const Config& c, const std::string& key, double fallback_rad, bool positive) {
  const double deg = positive ? c.get_positive(key, fallback_rad / kDeg)
                              : c.get<double>(key, fallback_rad / kDeg);
  if (!std::isfinite(deg)) c.fail(key, "must be finite");
  return deg * kDeg;
}

Vec3 read_point(const Config& c, const std::string& key) { return c.get_vector(key, 3); }

VehicleLimits read_vehicle(const Config& c) {
  VehicleLimits v;
  v.speed = c.get_positive("speed", v.speed);
  v.max_turn_rate = get_deg(c, "max_turn_rate_deg", v.max_turn_rate, true);
  v.max_yaw_accel = get_deg(c, "max_yaw_accel_deg", v.max_yaw_accel, true);
  v.yaw_gain = c.get_positive("yaw_gain", v.yaw_gain);
  v.max_pitch = get_deg(c, "max_pitch_deg", v.max_pitch, true);
  if (v.max_pitch >= 80.0 * kDeg) c.fail("max_pitch_deg", "must be below 80 degrees");
  v.max_pitch_rate = get_deg(c, "max_pitch_rate_deg", v.max_pitch_rate, true);
  v.depth_lookahead = c.get_positive("depth_lookahead", v.depth_lookahead);
  v.acceptance_radius = c.get_positive("acceptance_radius", v.acceptance_radius);
  if (c.has("current")) v.current = c.get_vector("current", 3);
  if (v.current.norm() >= v.speed) c.fail("current", "must be slower than the vehicle speed");
  return v;
}

LawnMower read_lawnmower(const Config& c) {
  LawnMower s;
  s.origin = c.get_vector("origin", 2);
  s.heading = get_deg(c, "heading_deg", 0.0, false);
  s.leg_length = c.get_positive("leg_length");
  s.leg_spacing = c.get_positive("leg_spacing");
  s.legs = c.get<int>("legs");
  if (s.legs < 1) c.fail("legs", "must be at least 1");
  s.depths = c.get<std::vector<double>>("depths");
  if (s.depths.empty()) c.fail("depths", "must list at least one depth");
  for (double d : s.depths) {
    if (!std::isfinite(d) || d < 0.0) c.fail("depths", "must be finite depths >= 0");
  }
  return s;
}
}  // namespace

std::vector<Vec3> lawnmower_waypoints(const LawnMower& s) {
  const Eigen::Vector2d along(std::cos(s.heading), std::sin(s.heading));
  const Eigen::Vector2d across(-along.y(), along.x());  // starboard of the heading (NED)
  std::vector<Vec3> out;
  for (int leg = 0; leg < s.legs; ++leg) {
    const double depth = s.depths[static_cast<size_t>(leg) % s.depths.size()];
    const Eigen::Vector2d a = s.origin + across * (s.leg_spacing * leg);
    const Eigen::Vector2d b = a + along * s.leg_length;
    const bool forward = leg % 2 == 0;
    const Eigen::Vector2d first = forward ? a : b, second = forward ? b : a;
    out.emplace_back(first.x(), first.y(), depth);
    out.emplace_back(second.x(), second.y(), depth);
  }
  return out;
}

MissionSpec read_mission(const Config& c) {
  MissionSpec m;
  m.type = c.get_choice("type", {"lawnmower", "waypoints"});
  const Config start = c.child("start");
  m.start_position = read_point(start, "position");
  if (m.start_position.z() < 0.0) start.fail("position", "depth (z) must be >= 0");
  m.start_yaw = wrap_angle(get_deg(start, "yaw_deg", 0.0, false));
  m.repeat = c.get<bool>("repeat", m.repeat);
  if (auto vehicle = c.optional_child("vehicle")) m.vehicle = read_vehicle(*vehicle);
  if (m.type == "lawnmower") {
    m.lawnmower = read_lawnmower(c.child("lawnmower"));
    m.waypoints = lawnmower_waypoints(m.lawnmower);
  } else {
    const auto points = c.node()["waypoints"];
    if (!points || !points.IsSequence() || points.size() == 0) {
      c.fail("waypoints", "must be a list of [north, east, depth] points");
    }
    const auto values = c.get<std::vector<std::vector<double>>>("waypoints");
    for (const auto& p : values) {
      if (p.size() != 3 || !std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]) ||
          p[2] < 0.0) {
        c.fail("waypoints", "must be a list of [north, east, depth] points with depth >= 0");
      }
      m.waypoints.emplace_back(p[0], p[1], p[2]);
    }
  }
  return m;
}

YAML::Node mission_to_yaml(const MissionSpec& m) {
  YAML::Node n;
  n["type"] = m.type;
  n["start"]["position"] = yaml_list(m.start_position);
  n["start"]["yaw_deg"] = yaml_number(m.start_yaw / kDeg);
  n["repeat"] = m.repeat;
  YAML::Node v;
  v["speed"] = yaml_number(m.vehicle.speed);
  v["max_turn_rate_deg"] = yaml_number(m.vehicle.max_turn_rate / kDeg);
  v["max_yaw_accel_deg"] = yaml_number(m.vehicle.max_yaw_accel / kDeg);
  v["yaw_gain"] = yaml_number(m.vehicle.yaw_gain);
  v["max_pitch_deg"] = yaml_number(m.vehicle.max_pitch / kDeg);
  v["max_pitch_rate_deg"] = yaml_number(m.vehicle.max_pitch_rate / kDeg);
  v["depth_lookahead"] = yaml_number(m.vehicle.depth_lookahead);
  v["acceptance_radius"] = yaml_number(m.vehicle.acceptance_radius);
  v["current"] = yaml_list(m.vehicle.current);
  n["vehicle"] = v;
  if (m.type == "lawnmower") {
    YAML::Node s;
    s["origin"] = yaml_list(Eigen::VectorXd(m.lawnmower.origin));
    s["heading_deg"] = yaml_number(m.lawnmower.heading / kDeg);
    s["leg_length"] = yaml_number(m.lawnmower.leg_length);
    s["leg_spacing"] = yaml_number(m.lawnmower.leg_spacing);
    s["legs"] = m.lawnmower.legs;
    s["depths"] = yaml_list(m.lawnmower.depths);
    n["lawnmower"] = s;
  } else {
    YAML::Node points(YAML::NodeType::Sequence);
    for (const auto& p : m.waypoints) points.push_back(yaml_list(p));
    n["waypoints"] = points;
  }
  return n;
}

}  // namespace kfloc::scenario
