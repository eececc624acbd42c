#pragma once
// One factory per vehicle model; make_estimator() picks one by `estimator.model`.

#include <memory>
#include <string>

#include "kfloc/estimator/estimator_core.hpp"

namespace kfloc::estimator {

std::unique_ptr<EstimatorCore> make_underwater_estimator(const Config& scenario,
                                                         const Config& section,
                                                         const std::string& algorithm);
std::unique_ptr<EstimatorCore> make_indoor_estimator(const Config& scenario, const Config& section,
                                                     const std::string& algorithm);

}  // namespace kfloc::estimator
