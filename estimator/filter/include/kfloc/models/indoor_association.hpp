#pragma once
// Data association of an LRF observation without a landmark id: nearest neighbour in
// Mahalanobis distance. For every known landmark j the filter's innovation
//   nu_j = residual(z, h_j(x)),  S_j = H_j P H_j' + R_j   (EKF; the UKF's unscented S_j)
//   d_j^2 = nu_j' S_j^-1 nu_j                              (the NIS against landmark j)
// is formed, and the landmark with the smallest d_j^2 is chosen; it is associated only if
// d_j^2 passes the chi-square gate (else the observation is unassociable: a false detection,
// or a landmark the map does not have). R_j is the noise policy at landmark j's predicted
// range, so the distance-adaptive R takes part in the association. `in_gate` counts the
// candidates that passed the gate: more than one means the choice was ambiguous.
// Allocation-free; the landmarks are a contiguous range (e.g. a std::vector filled at
// configuration time).
#include <cstddef>
#include <limits>

#include "kfloc/filter/gating.hpp"
#include "kfloc/filter/innovation.hpp"
#include "kfloc/filter/measurement_noise.hpp"
#include "kfloc/models/indoor_landmark.hpp"

namespace kfloc::models {

template <int N>
struct Association {
  int index = -1;   // into the landmark range, -1: none passed the gate (or none valid)
  int best = -1;    // the nearest candidate, whether or not it passed
  int in_gate = 0;  // candidates that passed the gate
  filter::Innovation<N, 2> innovation;  // of `best` (valid() false when best == -1)
};

template <class Filter>
Association<Filter::N> nearest_landmark(const Filter& filter, const RangeBearing* landmarks,
                                        std::size_t count, const filter::Vector<2>& z,
                                        const filter::MeasurementNoise<2>& noise,
                                        const filter::ChiSquareGate<2>& gate) {
  Association<Filter::N> out;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < count; ++j) {
    const RangeBearing& lm = landmarks[j];
    auto inn = filter.innovate(lm, z, noise.covariance_for(lm, filter.state()), gate);
    if (!inn.valid()) continue;
    if (inn.passes_gate()) ++out.in_gate;
    if (inn.nis < best) {
      best = inn.nis;
      out.best = static_cast<int>(j);
      out.innovation = inn;
    }
  }
  if (out.best >= 0 && out.innovation.passes_gate()) out.index = out.best;
  return out;
}

}  // namespace kfloc::models
