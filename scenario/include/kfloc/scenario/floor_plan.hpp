#pragma once
// The indoor world (`world:` of config/indoor.yaml): a rectangular floor, its walls as
// line segments, and the landmarks the laser range finder sees (reflectors on walls,
// corner reflectors, pillars), each a point with an id. Planar frame: x, y in metres,
// z up, angles counter-clockwise from +x.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/scenario/geometry2d.hpp"

namespace kfloc::scenario {

struct Landmark {
  int id = 0;                  // >= 1, unique
  Vec2 position = Vec2::Zero();
  std::string kind = "reflector";  // reflector | corner | pillar (informational)
};

struct FloorPlan {
  Vec2 size{100.0, 40.0};      // the floor is [0, size.x] x [0, size.y]
  std::vector<Segment> walls;
  std::vector<Landmark> landmarks;

  // True when no wall touches the closed segment from -> to (grazing a wall's end
  // counts as blocked: the beam would hit the edge). Landmarks therefore stand off the
  // walls (read_floor_plan() rejects one closer than 1 cm to a wall).
  bool line_of_sight(const Vec2& from, const Vec2& to) const;
  const Landmark* landmark(int id) const;
  // Smallest distance of p to any wall.
  double clearance(const Vec2& p) const;
};

inline const std::vector<std::string>& landmark_kinds() {
  static const std::vector<std::string> kinds{"reflector", "corner", "pillar"};
  return kinds;
}

// Reads `world:`; throws ConfigError (file, key, line) on bad input.
FloorPlan read_floor_plan(const Config& world);
YAML::Node floor_plan_to_yaml(const FloorPlan& plan);

}  // namespace kfloc::scenario
