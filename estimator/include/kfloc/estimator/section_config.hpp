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

// `lag` (s, default `default_lag`), `horizon_capacity` and the `time` sanity settings of
// the fusion engine (docs/estimator-inputs.md).
inline EngineOptions read_engine_options(const Config& section, double default_lag) {
  EngineOptions options;
  const double lag = section.get_nonnegative("lag", default_lag);
  if (lag > 10.0) section.fail("lag", "must be <= 10 s");
  options.lag = to_utime(lag);
  const int capacity = section.get<int>("horizon_capacity", 1024);
  if (capacity < 16 || capacity > 100000) section.fail("horizon_capacity", "must be in [16, 100000]");
  options.capacity = static_cast<std::size_t>(capacity);
  if (const auto time = section.optional_child("time")) {
    const double tolerance = time->get_positive("future_tolerance", 0.5);
    if (tolerance > 60.0) time->fail("future_tolerance", "must be <= 60 s");
    options.clock.future_tolerance = to_utime(tolerance);
    options.clock.max_rate = time->get_positive("max_rate", options.clock.max_rate);
    if (options.clock.max_rate > 1000.0) time->fail("max_rate", "must be <= 1000");
    const double behind = time->get_positive("jump_behind", 5.0);
    if (behind > 3600.0) time->fail("jump_behind", "must be <= 3600 s");
    if (behind < lag) time->fail("jump_behind", "must be >= the lag");
    options.clock.jump_behind = to_utime(behind);
    options.clock.confirmations = time->get<int>("confirmations", options.clock.confirmations);
    if (options.clock.confirmations < 1 || options.clock.confirmations > DataClock::kMaxConfirmations) {
      time->fail("confirmations",
                 "must be in [1, " + std::to_string(DataClock::kMaxConfirmations) + "]");
    }
  }
  return options;
}

// The filters' own settings: the `ukf` subsection (sigma-point scaling) and the `ekf`
// subsection (`covariance_update: joseph | standard`, default joseph). Both are read (and so
// validated) whichever filter runs, so that one section serves both and a typo there is
// caught by either run.
struct FilterSettings {
  filter::UnscentedParams ukf;
  filter::CovarianceUpdate ekf_update = filter::CovarianceUpdate::Joseph;
};

inline FilterSettings read_filter_settings(const Config& section) {
  FilterSettings s;
  if (const auto u = section.optional_child("ukf")) {
    s.ukf.alpha = u->get_positive("alpha", s.ukf.alpha);
    s.ukf.beta = u->get_nonnegative("beta", s.ukf.beta);
    s.ukf.kappa = u->get<double>("kappa", s.ukf.kappa);
  }
  if (const auto e = section.optional_child("ekf")) {
    const std::string update = e->get_choice("covariance_update", {"joseph", "standard"}, "joseph");
    s.ekf_update = update == "joseph" ? filter::CovarianceUpdate::Joseph
                                      : filter::CovarianceUpdate::Standard;
  }
  return s;
}

// EngineCore<Fuser<Ekf|Ukf<Process>>> for `algorithm` ("ekf" or "ukf").
template <template <class> class Fuser, class Process, class Params>
std::unique_ptr<EstimatorCore> make_engine_core(const std::string& algorithm,
                                                const FilterSettings& filters, Params params,
                                                std::vector<SensorSpec> specs,
                                                EngineOptions options, const std::string& model) {
  if (algorithm == "ekf") {
    using F = Fuser<filter::Ekf<Process>>;
    return std::make_unique<EngineCore<F>>(
        F(filter::Ekf<Process>(filters.ekf_update), std::move(params)), options, std::move(specs),
        model, algorithm);
  }
  using F = Fuser<filter::Ukf<Process>>;
  return std::make_unique<EngineCore<F>>(F(filter::Ukf<Process>(filters.ukf), std::move(params)),
                                         options, std::move(specs), model, algorithm);
}

}  // namespace kfloc::estimator
