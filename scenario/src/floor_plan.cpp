#include "kfloc/scenario/floor_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kfloc/common/yaml_emit.hpp"

namespace kfloc::scenario {
namespace {
constexpr double kMinLandmarkClearance = 0.01;  // m
constexpr double kInside = 1e-9;                // m, tolerance of "on the floor"

bool inside(const Vec2& p, const Vec2& size) {
  return p.x() >= -kInside && p.y() >= -kInside && p.x() <= size.x() + kInside &&
         p.y() <= size.y() + kInside;
}

std::vector<Segment> read_walls(const Config& c, const Vec2& size) {
  const std::string shape = "must be a list of segments [[x1, y1], [x2, y2]] (m)";
  const YAML::Node node = c.node()["walls"];
  if (!node || !node.IsSequence() || node.size() == 0) c.fail("walls", shape);
  std::vector<std::vector<std::vector<double>>> raw;
  try {
    raw = node.as<std::vector<std::vector<std::vector<double>>>>();
  } catch (const YAML::Exception&) {
    c.fail("walls", shape);
  }
  c.ignore("walls");
  std::vector<Segment> walls;
  for (size_t i = 0; i < raw.size(); ++i) {
    const auto& w = raw[i];
    const std::string key = "walls[" + std::to_string(i) + "]";
    if (w.size() != 2 || w[0].size() != 2 || w[1].size() != 2) c.fail(key, shape);
    Segment s{{w[0][0], w[0][1]}, {w[1][0], w[1][1]}};
    if (!s.a.allFinite() || !s.b.allFinite()) c.fail(key, "must hold finite numbers");
    if ((s.b - s.a).norm() < 1e-6) c.fail(key, "has zero length");
    if (!inside(s.a, size) || !inside(s.b, size)) c.fail(key, "lies outside the floor `size`");
    walls.push_back(s);
  }
  return walls;
}
}  // namespace

bool FloorPlan::line_of_sight(const Vec2& from, const Vec2& to) const {
  const Segment beam{from, to};
  return std::none_of(walls.begin(), walls.end(),
                      [&](const Segment& w) { return segments_intersect(beam, w); });
}

const Landmark* FloorPlan::landmark(int id) const {
  for (const auto& l : landmarks) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

double FloorPlan::clearance(const Vec2& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& w : walls) d = std::min(d, distance_to_segment(p, w));
  return d;
}

FloorPlan read_floor_plan(const Config& c) {
  FloorPlan plan;
  plan.size = c.get_vector("size", 2);
  if (!(plan.size.x() > 0.0 && plan.size.y() > 0.0)) c.fail("size", "must be positive");
  plan.walls = read_walls(c, plan.size);
  for (const Config& l : c.sequence("landmarks")) {
    Landmark m;
    m.id = l.get<int>("id");
    if (m.id < 1) l.fail("id", "must be >= 1");
    if (plan.landmark(m.id) != nullptr) l.fail("id", "is used by two landmarks");
    m.position = l.get_vector("position", 2);
    if (!inside(m.position, plan.size)) l.fail("position", "lies outside the floor `size`");
    m.kind = l.get_choice("kind", landmark_kinds(), m.kind);
    plan.landmarks.push_back(m);
    if (plan.clearance(m.position) < kMinLandmarkClearance) {
      l.fail("position", "is on a wall (closer than 1 cm): put the reflector in front of "
                         "the face it is mounted on, so that the line of sight is defined");
    }
  }
  if (plan.landmarks.empty()) c.fail("landmarks", "must list at least one landmark");
  return plan;
}

YAML::Node floor_plan_to_yaml(const FloorPlan& plan) {
  YAML::Node n;
  n["size"] = yaml_list(Eigen::VectorXd(plan.size));
  YAML::Node walls(YAML::NodeType::Sequence);
  for (const auto& w : plan.walls) {
    YAML::Node seg(YAML::NodeType::Sequence);
    seg.push_back(yaml_list(Eigen::VectorXd(w.a)));
    seg.push_back(yaml_list(Eigen::VectorXd(w.b)));
    seg.SetStyle(YAML::EmitterStyle::Flow);
    walls.push_back(seg);
  }
  n["walls"] = walls;
  YAML::Node marks(YAML::NodeType::Sequence);
  for (const auto& l : plan.landmarks) {
    YAML::Node m;
    m["id"] = l.id;
    m["position"] = yaml_list(Eigen::VectorXd(l.position));
    m["kind"] = l.kind;
    m.SetStyle(YAML::EmitterStyle::Flow);
    marks.push_back(m);
  }
  n["landmarks"] = marks;
  return n;
}

}  // namespace kfloc::scenario
