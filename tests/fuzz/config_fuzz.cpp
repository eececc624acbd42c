// Fuzz harness: any text as a scenario file. Config::parse and every reader of the
// estimator section either accept it or throw ConfigError; anything else (another
// exception type, a crash, undefined behaviour under the sanitizers) is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "kfloc/common/config.hpp"
#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimator/estimator_node.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto scenario = kfloc::Config::parse(text, "fuzz.yaml");
    for (const char* algorithm : {"ekf", "ukf"}) {
      auto core = kfloc::estimator::make_estimator(scenario, algorithm);
      kfloc::estimator::read_node_options(scenario.child("estimator"), algorithm);
      scenario.child("estimator").finish();
    }
  } catch (const kfloc::ConfigError&) {
    // The expected answer to a bad file.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a ConfigError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
