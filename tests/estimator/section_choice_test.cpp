// Which estimator section runs: the one tuned for the scenario's sensor preset, with a
// warning naming both presets when the section that runs was tuned for other sensors.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "kfloc/common/config.hpp"
#include "kfloc/estimator/estimator_node.hpp"
#include "kfloc/estimator/section_choice.hpp"

namespace kfloc::estimator {
namespace {

const char* kTwoSections = R"(
sensors: {preset: PRESET}
estimator: {model: underwater, tuned_for: seed-table-3.6}
estimator_datasheet: {model: underwater, tuned_for: datasheet}
estimator_other: {model: underwater}
estimation_notes: {tuned_for: datasheet}
)";

Config scenario_with(const std::string& preset, std::string text = kTwoSections) {
  text.replace(text.find("PRESET"), 6, preset);
  return Config::parse(text, "choice.yaml");
}

TEST(SectionChoice, TheSectionTunedForTheSensorPresetRuns) {
  const auto datasheet = choose_estimator_section(scenario_with("datasheet"), "");
  EXPECT_EQ(datasheet.name, "estimator_datasheet");  // not estimation_notes: it has no model
  EXPECT_TRUE(datasheet.warning.empty());
  const auto seed = choose_estimator_section(scenario_with("seed-table-3.6"), "");
  EXPECT_EQ(seed.name, "estimator");
  EXPECT_TRUE(seed.warning.empty());
  // A resolved scenario (as SIM_SCENARIO carries it) names the preset in resolved_from.
  const auto resolved = choose_estimator_section(
      Config::parse("sensors: {preset: none, resolved_from: datasheet}\n"
                    "estimator: {model: underwater}\n"
                    "estimator_datasheet: {model: underwater, tuned_for: datasheet}\n",
                    "resolved.yaml"),
      "");
  EXPECT_EQ(resolved.name, "estimator_datasheet");
}

TEST(SectionChoice, ASectionTunedForOtherSensorsRunsWithAWarningNamingBoth) {
  const auto none_tuned = choose_estimator_section(scenario_with("noisy"), "");
  EXPECT_EQ(none_tuned.name, "estimator");
  EXPECT_NE(none_tuned.warning.find("'seed-table-3.6'"), std::string::npos) << none_tuned.warning;
  EXPECT_NE(none_tuned.warning.find("'noisy'"), std::string::npos) << none_tuned.warning;
  // An explicit --section is obeyed, and warned about when it does not match.
  const auto forced = choose_estimator_section(scenario_with("datasheet"), "estimator");
  EXPECT_EQ(forced.name, "estimator");
  EXPECT_NE(forced.warning.find("'datasheet'"), std::string::npos) << forced.warning;
  // A section that says nothing about its tuning is not warned about.
  EXPECT_TRUE(choose_estimator_section(scenario_with("datasheet"), "estimator_other").warning.empty());
}

TEST(SectionChoice, AmbiguousOrMissingSectionsAreConfigErrors) {
  std::string twice = kTwoSections;
  twice += "estimator_again: {model: underwater, tuned_for: datasheet}\n";
  EXPECT_THROW(choose_estimator_section(scenario_with("datasheet", twice), ""), ConfigError);
  EXPECT_THROW(choose_estimator_section(scenario_with("datasheet"), "estimator_missing"),
               ConfigError);
}

std::string shipped_underwater(const std::string& preset) {
  std::ifstream in(std::string(KFLOC_TEST_SOURCE_DIR) + "/config/underwater.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string key = "preset: seed-table-3.6";
  const auto at = s.find(key);
  EXPECT_NE(at, std::string::npos);
  s.replace(at, key.size(), "preset: " + preset);
  return s;
}

// The shipped scenario has a matched estimator for each preset, and each is complete: every
// key known, both filters build.
TEST(SectionChoice, TheShippedUnderwaterScenarioHasAMatchedEstimatorPerPreset) {
  for (const std::string preset : {"seed-table-3.6", "datasheet"}) {
    const auto scenario = Config::parse(shipped_underwater(preset), "underwater.yaml");
    const auto choice = choose_estimator_section(scenario, "");
    EXPECT_TRUE(choice.warning.empty()) << preset << ": " << choice.warning;
    EXPECT_EQ(choice.name, preset == "datasheet" ? "estimator_datasheet" : "estimator");
    for (const std::string algorithm : {"ekf", "ukf"}) {
      auto core = make_estimator(scenario, algorithm, choice.name);
      ASSERT_NE(core, nullptr);
      read_node_options(scenario.child(choice.name), algorithm);
      EXPECT_NO_THROW(scenario.child(choice.name).finish()) << preset << " " << algorithm;
    }
  }
}

}  // namespace
}  // namespace kfloc::estimator
