#pragma once
// All noise elements of one sensor, applied to a clean measurement in this order:
//   x = (1 + scale_factor) clean + bias(t) + gaussian + correlated(t) + outlier offset
// with this run's unit's scale factor and constant bias (unit_errors.hpp: drawn once when
// the sensor's sigmas ask for it, the configured values otherwise)
//   x = wrap(x) on angle channels, then x = quantize(x, resolution)
//   error = x - clean (wrapped on angle channels)
// gaussian = L z + relative_sigma |clean| z' (full covariance plus a part that grows with
// the size of the measurement, e.g. 0.1 % of the slant range). Every element draws from
// its own stream on every call, dropped or not, so each stream advances once per sample
// instant whatever happens to the others.

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "kfloc/scenario/sensor_params.hpp"
#include "kfloc/sensors/bias.hpp"
#include "kfloc/sensors/correlated_noise.hpp"
#include "kfloc/sensors/dropout.hpp"
#include "kfloc/sensors/gaussian_noise.hpp"
#include "kfloc/sensors/outliers.hpp"
#include "kfloc/sensors/unit_errors.hpp"

namespace kfloc::sensors {

struct NoiseDraw {
  Eigen::VectorXd measured;
  Eigen::VectorXd error;       // measured - clean
  Eigen::VectorXd gaussian;
  Eigen::VectorXd correlated;
  Eigen::VectorXd bias;
  bool outlier = false;
  bool dropped = false;
};

class NoiseChannel {
 public:
  NoiseChannel(const scenario::SensorParams& params, std::uint64_t scenario_seed);

  // The noisy measurement at sample time t (s, non-decreasing) of `clean`.
  NoiseDraw apply(double t, const Eigen::VectorXd& clean);
  // This run's unit: the constant bias and scale factor every sample gets.
  const UnitErrors& unit() const { return unit_; }

 private:
  scenario::SensorParams params_;
  UnitErrors unit_;  // before bias_, which starts from its constant
  std::vector<bool> angles_;
  GaussianNoise gaussian_;
  Rng gaussian_rng_;
  CorrelatedNoise correlated_;
  Outliers outliers_;
  Bias bias_;
  Dropout dropout_;
};

}  // namespace kfloc::sensors
