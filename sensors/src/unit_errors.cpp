#include "kfloc/sensors/unit_errors.hpp"

#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

UnitErrors draw_unit_errors(const scenario::SensorParams& p, std::uint64_t scenario_seed) {
  Rng rng = make_rng(scenario_seed, p.name + "/unit");
  UnitErrors u;
  u.bias = p.bias.constant;
  // One normal per channel, then one for the scale factor, whatever the sigmas: a channel's
  // draw does not depend on whether another channel is drawn.
  for (Eigen::Index i = 0; i < u.bias.size(); ++i) {
    const double z = standard_normal(rng);
    if (i < p.bias.constant_sigma.size() && p.bias.constant_sigma[i] > 0.0) {
      u.bias[i] += p.bias.constant_sigma[i] * z;
    }
  }
  const double z = standard_normal(rng);
  u.scale_factor = p.scale_factor;
  if (p.scale_factor_sigma > 0.0) u.scale_factor += p.scale_factor_sigma * z;
  return u;
}

bool draws_unit_errors(const scenario::SensorParams& p) {
  return (p.bias.constant_sigma.array() > 0.0).any() || p.scale_factor_sigma > 0.0;
}

}  // namespace kfloc::sensors
