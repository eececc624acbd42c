#pragma once
// The simulator's side of the channel contract (docs/sensors.md): SIM_TRUTH (truth_t) and
// SIM_SCENARIO (scenario_t), and their conversions. The simulator writes them, every
// driver and the evaluation read them.

#include <string>

#include "kfloc/common/clock.hpp"
#include "kfloc/scenario/scenario.hpp"
#include "kfloc/scenario/truth_state.hpp"
#include "kfloc/scenario_t.hpp"
#include "kfloc/truth_t.hpp"

namespace kfloc::scenario {

inline const std::string kTruthChannel = "SIM_TRUTH";
inline const std::string kScenarioChannel = "SIM_SCENARIO";

truth_t to_message(const TruthState& s, const std::string& vehicle = "underwater");
// False when the message does not describe a usable state (non-finite values).
bool from_message(const truth_t& msg, TruthState& out);

scenario_t scenario_message(const Scenario& scenario, Utime utime,
                            const std::string& resolved);

}  // namespace kfloc::scenario
