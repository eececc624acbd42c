#include "kfloc/sensors/outliers.hpp"

#include <stdexcept>

namespace kfloc::sensors {

Outliers::Outliers(scenario::OutlierParams params, int channels, std::uint64_t seed)
    : params_(std::move(params)), channels_(channels), rng_(seed) {
  bool known = false;
  for (const auto& d : scenario::OutlierParams::distributions()) known = known || d == params_.distribution;
  if (!known) throw std::invalid_argument("unknown outlier distribution " + params_.distribution);
}

double Outliers::draw_offset() {
  const scenario::OutlierParams& p = params_;
  if (p.distribution == "gaussian") return p.scale * standard_normal(rng_);
  if (p.distribution == "laplace") return laplace(rng_, p.scale);
  if (p.distribution == "uniform") return p.low + (p.high - p.low) * uniform01(rng_);
  return p.low + exponential(rng_, p.scale);  // multipath
}

bool Outliers::draw(Eigen::VectorXd& offset) {
  const bool outlier = uniform01(rng_) < params_.probability;
  offset.resize(channels_);
  for (int i = 0; i < channels_; ++i) offset[i] = draw_offset();
  if (!outlier) offset.setZero();
  return outlier;
}

}  // namespace kfloc::sensors
