// kfloc-batch-generate: truth and every sensor of a scenario into an lcm-log, no network.
#include <spdlog/spdlog.h>

#include "kfloc/common/clock.hpp"
#include "kfloc/common/process.hpp"
#include "kfloc/common/shutdown.hpp"
#include "kfloc/scenario/scenario_options.hpp"
#include "kfloc/sensors/batch_generator.hpp"

using namespace kfloc;
using namespace kfloc::sensors;

int main(int argc, char** argv) {
  CLI::App app{"Writes an lcm-log of a simulated scenario (SIM_SCENARIO, SIM_TRUTH, SENSOR_*, "
               "SIM_NOISE_*) as fast as the CPU allows; the same seed gives the same bytes"};
  ProcessOptions process;
  scenario::ScenarioOptions scenario_options;
  std::string out;
  add_process_options(app, process, /*uses_lcm=*/false);  // it writes a file
  scenario::add_scenario_options(app, scenario_options, /*with_duration=*/true);
  app.add_option("--out", out, "lcm-log file to write")->required();

  return run_process("kfloc-batch-generate", app, process, argc, argv, [&] {
    const scenario::Scenario scenario = scenario::load_with_options(scenario_options);
    const Utime start = monotonic_utime();
    const BatchResult result = generate_batch_log(scenario, out, &shutdown_requested);
    if (shutdown_requested()) {
      spdlog::warn("interrupted: {} is incomplete", out);
      return 1;
    }
    spdlog::info("{}: {} simulated s, seed {}, {} events in {:.2f} s", out, scenario.duration,
                 scenario.seed, result.events, to_seconds(monotonic_utime() - start));
    for (const auto& [channel, count] : result.per_channel) {
      spdlog::debug("  {:<18} {}", channel, count);
    }
    return 0;
  });
}
