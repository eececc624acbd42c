#pragma once
// The parts of an estimator section that every vehicle model reads the same way, and the
// one place that turns "ekf" / "ukf" into an EngineCore over a model's fuser.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/estimator/engine_core.hpp"
#include "kfloc/filter/ekf.hpp"
#include "kfloc/filter/ukf.hpp"

namespace kfloc::estimator {

// `lag` (s, default `default_lag`) and `queue_capacity` of the fusion engine.
inline EngineOptions read_engine_options(const Config& section, double default_lag) {
  EngineOptions options;
  options.lag = to_utime(section.get_nonnegative("lag", default_lag));
  options.capacity = static_cast<std::size_t>(section.get<int>("queue_capacity", 4096));
  return options;
}

// The `ukf` subsection. Read (and so validated) whichever filter runs, so that one section
// serves both and a typo there is caught by an EKF run too.
inline filter::UnscentedParams read_unscented_params(const Config& section) {
  filter::UnscentedParams ut;
  if (const auto u = section.optional_child("ukf")) {
    ut.alpha = u->get_positive("alpha", ut.alpha);
    ut.beta = u->get_nonnegative("beta", ut.beta);
    ut.kappa = u->get<double>("kappa", ut.kappa);
  }
  return ut;
}

// EngineCore<Fuser<Ekf|Ukf<Process>>> for `algorithm` ("ekf" or "ukf").
template <template <class> class Fuser, class Process, class Params>
std::unique_ptr<EstimatorCore> make_engine_core(const std::string& algorithm,
                                                const filter::UnscentedParams& ut, Params params,
                                                std::vector<SensorSpec> specs,
                                                EngineOptions options, const std::string& model) {
  if (algorithm == "ekf") {
    using F = Fuser<filter::Ekf<Process>>;
    return std::make_unique<EngineCore<F>>(F(filter::Ekf<Process>(), std::move(params)), options,
                                           std::move(specs), model, algorithm);
  }
  using F = Fuser<filter::Ukf<Process>>;
  return std::make_unique<EngineCore<F>>(F(filter::Ukf<Process>(ut), std::move(params)), options,
                                         std::move(specs), model, algorithm);
}

}  // namespace kfloc::estimator
