#pragma once
// Planar geometry of the indoor world: segments, their intersection and the distance of
// a point to a segment (line of sight of the laser range finder, route checks).

#include <Eigen/Dense>

namespace kfloc::scenario {

using Vec2 = Eigen::Vector2d;

struct Segment {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
};

// z component of (b - a) x (c - a): > 0 when c is left of a->b, 0 when collinear.
double orient(const Vec2& a, const Vec2& b, const Vec2& c);

// True when the CLOSED segments p and q share at least one point: a proper crossing,
// one segment's endpoint on the other (touching, grazing a wall's end), or collinear
// overlap. Exact in the sign of orient(); coordinates are metres, so "on" means
// |orient| <= 1e-12 m^2 (far below any geometric tolerance of the world).
bool segments_intersect(const Segment& p, const Segment& q);

// Euclidean distance from point c to the closed segment s.
double distance_to_segment(const Vec2& c, const Segment& s);

}  // namespace kfloc::scenario
