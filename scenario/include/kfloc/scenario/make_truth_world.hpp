#pragma once
// The truth world a scenario describes: the underwater vehicle on its mission, or the
// indoor robot on its route (Scenario::vehicle).

#include <memory>

#include "kfloc/scenario/scenario.hpp"
#include "kfloc/scenario/truth_world.hpp"

namespace kfloc::scenario {

std::unique_ptr<TruthWorld> make_truth_world(const Scenario& scenario);

}  // namespace kfloc::scenario
