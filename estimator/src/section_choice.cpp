#include "kfloc/estimator/section_choice.hpp"

#include <vector>

namespace kfloc::estimator {

std::string sensor_preset(const Config& scenario) {
  const auto sensors = scenario.optional_child("sensors");
  if (!sensors) return "";
  const std::string preset = sensors->get<std::string>("preset", "");
  if (preset == "none") return sensors->get<std::string>("resolved_from", "");
  return preset;
}

namespace {

// `tuned_for` of a top-level mapping that is an estimator section (has `model`), else "".
std::string tuned_for(const Config& scenario, const std::string& key) {
  if (!scenario.node()[key].IsMap()) return "";
  const Config section = scenario.child(key);
  if (!section.has("model")) return "";
  return section.get<std::string>("tuned_for", "");
}

}  // namespace

SectionChoice choose_estimator_section(const Config& scenario, const std::string& requested) {
  const std::string preset = sensor_preset(scenario);
  SectionChoice choice;
  if (!requested.empty()) {
    choice.name = requested;
    scenario.child(requested);  // a ConfigError naming the file when it is missing
  } else {
    std::vector<std::string> matching;
    if (!preset.empty()) {
      for (const auto& key : scenario.keys()) {
        if (tuned_for(scenario, key) == preset) matching.push_back(key);
      }
    }
    if (matching.size() > 1) {
      scenario.child(matching[1]).fail(
          "tuned_for", "names preset '" + preset + "' as section '" + matching[0] +
                           "' does: choose one with --section");
    }
    choice.name = matching.empty() ? "estimator" : matching[0];
  }
  const std::string tuned = tuned_for(scenario, choice.name);
  if (!tuned.empty() && !preset.empty() && tuned != preset) {
    choice.warning = "estimator section '" + choice.name + "' is tuned for sensor preset '" +
                     tuned + "', but the sensors use preset '" + preset +
                     "': its noise and error models do not match them, expect an inconsistent "
                     "filter (docs/results.md)";
  }
  return choice;
}

}  // namespace kfloc::estimator
