// kfloc-simulator: the ground truth of the scenario's vehicle (the underwater vehicle or
// the indoor robot) on SIM_TRUTH at the simulator step (100 Hz), paced against the wall
// clock by --speed: the clock of the whole system.
#include <spdlog/spdlog.h>

#include <cmath>
#include <thread>

#include "kfloc/common/clock.hpp"
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/common/process.hpp"
#include "kfloc/common/shutdown.hpp"
#include "kfloc/scenario/make_truth_world.hpp"
#include "kfloc/scenario/scenario_options.hpp"
#include "kfloc/scenario/truth_messages.hpp"

using namespace kfloc;
using namespace kfloc::scenario;

namespace {
template <typename T>
void publish(lcm::LCM& lcm, const std::string& channel, const T& msg) {
  if (lcm.publish(channel, &msg) != 0) spdlog::warn("publishing on {} failed", channel);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Truth simulator: publishes SIM_TRUTH (100 Hz) and SIM_SCENARIO (1 Hz)"};
  ProcessOptions process;
  ScenarioOptions scenario_options;
  double speed = 1.0;
  double start_delay = 0.5;
  add_process_options(app, process);
  add_scenario_options(app, scenario_options, /*with_duration=*/true);
  app.add_option("--speed", speed, "simulated seconds per wall second")
      ->check(CLI::PositiveNumber);
  app.add_option("--start-delay", start_delay,
                 "wall seconds to wait before t = 0, so that drivers started together "
                 "are subscribed")
      ->check(CLI::NonNegativeNumber);

  return run_process("kfloc-simulator", app, process, argc, argv, [&] {
    const Scenario scenario = load_with_options(scenario_options);
    const std::string resolved = resolved_yaml(scenario);
    const auto lcm = open_lcm(process.lcm_url);
    const auto world = make_truth_world(scenario);
    const auto steps = std::llround(scenario.duration / scenario.truth_step);
    spdlog::info("scenario '{}' ({}) seed {}: {} s at speed {}", scenario.name,
                 world->vehicle(), scenario.seed, scenario.duration, speed);
    std::this_thread::sleep_for(std::chrono::duration<double>(start_delay));

    const PacedClock clock(0, speed);
    Utime next_scenario = 0;  // SIM_SCENARIO at t = 0 and then once per simulated second
    for (long long k = 0; k <= steps && !shutdown_requested(); ++k) {
      const scenario::TruthState& truth = world->state();
      clock.sleep_until(truth.utime);
      if (truth.utime >= next_scenario) {
        next_scenario += 1000000;
        publish(*lcm, kScenarioChannel, scenario_message(scenario, truth.utime, resolved));
      }
      publish(*lcm, kTruthChannel, to_message(truth, world->vehicle()));
      if (truth.utime % 60000000 == 0) {
        spdlog::info("t={:.0f} s position ({:.1f}, {:.1f}, {:.1f}) waypoint {}",
                     to_seconds(truth.utime), truth.position.x(), truth.position.y(),
                     truth.position.z(), world->waypoint_index());
      }
      world->step();
    }
    spdlog::info("done at t={:.2f} s", to_seconds(world->state().utime) - scenario.truth_step);
    return 0;
  });
}
