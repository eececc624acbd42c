#pragma once
// The truth world a scenario describes: the underwater vehicle on its mission, or the
// indoor robot on its route (Scenario::vehicle).

#include <memory>

#include "kfloc/sensors/scenario.hpp"
#include "kfloc/sim/truth_world.hpp"

namespace kfloc::sensors {

std::unique_ptr<sim::TruthWorld> make_truth_world(const Scenario& scenario);

}  // namespace kfloc::sensors
