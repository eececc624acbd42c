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
  std::optional<double> kidnap;  // s: kidnapping on at this time (indoor)
};

// Adds --config (required), --seed and, when `with_duration`, --duration and --kidnap.
void add_scenario_options(CLI::App& app, ScenarioOptions& options, bool with_duration);
// Loads the scenario and applies --seed / --duration / --kidnap.
Scenario load_with_options(const ScenarioOptions& options);

}  // namespace kfloc::scenario
