#include "kfloc/sensors/noise_channel.hpp"

#include "kfloc/common/angles.hpp"
#include "kfloc/sensors/quantize.hpp"

namespace kfloc::sensors {
namespace {
std::string stream(const scenario::SensorParams& p, const char* element) { return p.name + "/" + element; }

// A shared term is drawn from the group's stream, the same in every process.
std::uint64_t correlated_seed(const scenario::SensorParams& p, std::uint64_t seed) {
  return p.correlated.shared ? derive_seed(seed, "group:" + p.correlated.group + "/correlated")
                             : derive_seed(seed, stream(p, "correlated"));
}
}  // namespace

NoiseChannel::NoiseChannel(const scenario::SensorParams& p, std::uint64_t seed)
    : params_(p),
      unit_(draw_unit_errors(p, seed)),
      angles_(scenario::angle_channels(p.kind)),
      gaussian_(p.noise_covariance),
      gaussian_rng_(derive_seed(seed, stream(p, "gaussian"))),
      correlated_(p.correlated.sigma, p.correlated.t_gap, correlated_seed(p, seed)),
      outliers_(p.outliers, p.channels(), derive_seed(seed, stream(p, "outliers"))),
      bias_(unit_.bias, p.bias.gauss_markov_sigma, p.bias.gauss_markov_tau,
            derive_seed(seed, stream(p, "bias"))),
      dropout_(p.dropout_probability, derive_seed(seed, stream(p, "dropout"))) {}

NoiseDraw NoiseChannel::apply(double t, const Eigen::VectorXd& clean) {
  const Eigen::Index n = clean.size();
  NoiseDraw d;
  d.gaussian = gaussian_.sample(gaussian_rng_);
  const double relative = params_.relative_sigma * clean.norm();
  for (Eigen::Index i = 0; i < n; ++i) d.gaussian[i] += relative * standard_normal(gaussian_rng_);
  d.correlated = correlated_.at(t);
  d.bias = bias_.at(t);
  Eigen::VectorXd offset;
  d.outlier = outliers_.draw(offset);
  d.dropped = dropout_.drop();

  d.measured = (1.0 + unit_.scale_factor) * clean + d.bias + d.gaussian + d.correlated + offset;
  d.error.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool angle = angles_[static_cast<size_t>(i)];
    if (angle) d.measured[i] = wrap_angle(d.measured[i]);
    d.measured[i] = quantize(d.measured[i], params_.resolution[i]);
    d.error[i] = d.measured[i] - clean[i];
    if (angle) d.error[i] = wrap_angle(d.error[i]);
  }
  return d;
}

}  // namespace kfloc::sensors
