#pragma once
// Outliers (thesis Table 2.9): for every sample s ~ U(0, 1); when s < probability the
// sample gets an outlier offset on every channel, drawn from a configurable distribution
// (the thesis' own is not legible):
//   gaussian   offset ~ N(0, scale^2)
//   laplace    offset ~ Laplace(0, scale)            heavy-tailed, variance 2 scale^2
//   uniform    offset ~ U(low, high)
//   multipath  offset = low + Exponential(mean scale)  always positive: a longer path
// The offsets are drawn for every sample, outlier or not, so the stream stays aligned.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "kfloc/scenario/sensor_params.hpp"
#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

class Outliers {
 public:
  Outliers(scenario::OutlierParams params, int channels, std::uint64_t seed);

  // True when this sample is an outlier; `offset` is then the offset to add (zero else).
  bool draw(Eigen::VectorXd& offset);
  const scenario::OutlierParams& params() const { return params_; }

 private:
  double draw_offset();

  scenario::OutlierParams params_;
  int channels_;
  Rng rng_;
};

}  // namespace kfloc::sensors
