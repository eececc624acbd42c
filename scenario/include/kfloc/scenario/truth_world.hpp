#pragma once
// A truth world: the simulated vehicle whose state the simulator publishes on SIM_TRUTH
// at a fixed step. The underwater vehicle and the indoor differential-drive robot are
// the two worlds; the scenario file picks one (docs/sensors.md).

#include <cstddef>
#include <string>

#include "kfloc/scenario/truth_state.hpp"

namespace kfloc::scenario {

class TruthWorld {
 public:
  virtual ~TruthWorld() = default;
  virtual const TruthState& state() const = 0;
  virtual void step() = 0;
  // truth_t.vehicle: "underwater" or "indoor".
  virtual std::string vehicle() const = 0;
  // Index of the waypoint the vehicle is heading for (for progress logs).
  virtual std::size_t waypoint_index() const = 0;
};

}  // namespace kfloc::scenario
