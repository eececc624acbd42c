#include "kfloc/scenario/kidnap.hpp"

#include <cmath>

#include "kfloc/common/yaml_emit.hpp"

namespace kfloc::scenario {
namespace {
constexpr double kDeg = M_PI / 180.0;
}

KidnapSpec read_kidnap(const Config& c) {
  KidnapSpec k;
  k.enabled = c.get<bool>("enabled");
  k.time = c.get_nonnegative("time");
  const Eigen::VectorXd offset = c.get_vector("offset", 2);
  if (!offset.allFinite()) c.fail("offset", "must be finite");
  k.offset = Vec2(offset[0], offset[1]);
  const double rotation_deg = c.get<double>("rotation_deg");
  if (!std::isfinite(rotation_deg) || std::fabs(rotation_deg) > 360.0) {
    c.fail("rotation_deg", "must be in [-360, 360]");
  }
  k.rotation = rotation_deg * kDeg;
  return k;
}

YAML::Node kidnap_to_yaml(const KidnapSpec& k) {
  YAML::Node n;
  n["enabled"] = k.enabled;
  n["time"] = yaml_number(k.time);
  n["offset"] = yaml_list(Eigen::VectorXd(k.offset));
  n["rotation_deg"] = yaml_number(k.rotation / kDeg);
  return n;
}

}  // namespace kfloc::scenario
