#pragma once
// Which estimator section of a scenario runs: the one tuned for the scenario's sensor preset.
//
// An estimator section may say which sensor preset its noise and error models were tuned
// for (`tuned_for: <preset>`, config/presets/<preset>.yaml). Without --section, the section
// whose `tuned_for` names the scenario's `sensors.preset` runs (so `--set
// sensors.preset=datasheet` switches the estimator with the sensors); if none does,
// `estimator`. Whichever runs, a section tuned for another preset gets a warning that names
// both: its filter will not be consistent with these sensors (docs/results.md).
#include <string>

#include "kfloc/common/config.hpp"

namespace kfloc::estimator {

struct SectionChoice {
  std::string name;     // the section to run
  std::string warning;  // empty, or why this section does not match the sensors
};

// `requested`: the --section given, or empty for the choice by preset. Throws ConfigError
// when two sections claim the preset, or the requested section is missing.
SectionChoice choose_estimator_section(const Config& scenario, const std::string& requested);

// The scenario's sensor preset: `sensors.preset`, or `sensors.resolved_from` in a resolved
// scenario (preset `none`); empty when the scenario names none.
std::string sensor_preset(const Config& scenario);

}  // namespace kfloc::estimator
