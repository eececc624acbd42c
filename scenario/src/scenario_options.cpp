#include "kfloc/scenario/scenario_options.hpp"

namespace kfloc::scenario {

void add_scenario_options(CLI::App& app, ScenarioOptions& o, bool with_duration) {
  app.add_option("--config", o.config, "scenario YAML file (e.g. config/underwater.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--seed", o.seed, "master seed (default: scenario.seed of the file)")
      ->check(CLI::NonNegativeNumber);
  if (with_duration) {
    app.add_option("--duration", o.duration,
                   "simulated seconds (default: scenario.duration of the file)")
        ->check(CLI::PositiveNumber);
    app.add_option("--kidnap", o.kidnap,
                   "indoor: kidnap the robot at this simulated time (s), by the scenario's "
                   "kidnap offset and rotation (sets kidnap.enabled and kidnap.time)")
        ->check(CLI::NonNegativeNumber);
  }
}

Scenario load_with_options(const ScenarioOptions& o) {
  Scenario s = load_scenario(o.config);
  if (o.seed) s.seed = static_cast<std::uint64_t>(*o.seed);
  if (o.duration) s.duration = *o.duration;
  if (o.kidnap) {
    if (!s.indoor()) throw ConfigError(o.config + ": --kidnap needs an indoor scenario");
    s.kidnap.enabled = true;
    s.kidnap.time = *o.kidnap;
  }
  return s;
}

}  // namespace kfloc::scenario
