#pragma once
// Command-line pieces shared by the simulation processes.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "kfloc/scenario/scenario.hpp"

namespace kfloc::scenario {

struct ScenarioOptions {
  std::string config;
  std::optional<long long> seed;
  std::optional<double> duration;
};

// Adds --config (required), --seed and, when `with_duration`, --duration.
void add_scenario_options(CLI::App& app, ScenarioOptions& options, bool with_duration);
// Loads the scenario and applies --seed / --duration.
Scenario load_with_options(const ScenarioOptions& options);

}  // namespace kfloc::scenario
