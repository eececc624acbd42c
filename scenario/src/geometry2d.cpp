#include "kfloc/scenario/geometry2d.hpp"

#include <algorithm>
#include <cmath>

namespace kfloc::scenario {
namespace {
constexpr double kCollinear = 1e-12;  // m^2

int sign(double v) { return v > kCollinear ? 1 : (v < -kCollinear ? -1 : 0); }

// For c collinear with segment s: does c lie within its bounding box?
bool on_segment(const Segment& s, const Vec2& c) {
  return std::min(s.a.x(), s.b.x()) - 1e-12 <= c.x() && c.x() <= std::max(s.a.x(), s.b.x()) + 1e-12 &&
         std::min(s.a.y(), s.b.y()) - 1e-12 <= c.y() && c.y() <= std::max(s.a.y(), s.b.y()) + 1e-12;
}
}  // namespace

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

bool segments_intersect(const Segment& p, const Segment& q) {
  const int d1 = sign(orient(q.a, q.b, p.a));
  const int d2 = sign(orient(q.a, q.b, p.b));
  const int d3 = sign(orient(p.a, p.b, q.a));
  const int d4 = sign(orient(p.a, p.b, q.b));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;  // proper crossing
  // Touching or collinear: an endpoint of one lies on the other.
  return (d1 == 0 && on_segment(q, p.a)) || (d2 == 0 && on_segment(q, p.b)) ||
         (d3 == 0 && on_segment(p, q.a)) || (d4 == 0 && on_segment(p, q.b));
}

double distance_to_segment(const Vec2& c, const Segment& s) {
  const Vec2 ab = s.b - s.a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (s.a + t * ab - c).norm();
}

}  // namespace kfloc::scenario
