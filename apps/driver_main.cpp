// kfloc-driver: one simulated sensor as its own process (dvl, ahrs, depth, range<k>;
// indoor: odometry, lrf).
#include <spdlog/spdlog.h>

#include "kfloc/common/clock.hpp"
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/common/process.hpp"
#include "kfloc/common/shutdown.hpp"
#include "kfloc/scenario/scenario_options.hpp"
#include "kfloc/sensors/driver_node.hpp"
#include "kfloc/sensors/messages.hpp"

using namespace kfloc;
using namespace kfloc::sensors;

namespace {
void log_status(const DriverNode& node) {
  const auto& c = node.counters();
  const auto& s = node.sampler_counters();
  spdlog::info("t={:.1f} s truth {} (malformed {}), published {}, publish failures {}, "
               "dropouts {}, no truth {}, before start {}", to_seconds(node.last_truth_utime()),
               c.truth_received, c.truth_malformed, c.published, c.publish_failed, s.dropped,
               s.no_truth, s.before_start);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulated sensor driver: samples SIM_TRUTH at its own jittered instants and "
               "publishes SENSOR_<NAME> and SIM_NOISE_<NAME>"};
  ProcessOptions process;
  scenario::ScenarioOptions scenario_options;
  std::string sensor;
  double idle_exit = 0.0;
  add_process_options(app, process);
  scenario::add_scenario_options(app, scenario_options, /*with_duration=*/false);
  app.add_option("--sensor", sensor, "dvl, ahrs, depth, range1, range2, ... (underwater); odometry, lrf (indoor)")->required();
  app.add_option("--exit-after-idle", idle_exit,
                 "exit (code 0) after this many wall seconds without truth, once truth was "
                 "heard (0: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);

  return run_process("kfloc-driver", app, process, argc, argv, [&] {
    const scenario::Scenario scenario = scenario::load_with_options(scenario_options);
    const auto lcm = open_lcm(process.lcm_url);
    DriverNode node(*lcm, scenario, sensor);
    const scenario::SensorParams& p = scenario.sensor(sensor);
    spdlog::info("{}: period {} s, jitter {} s, seed {}, publishing {} and {}", sensor, p.period,
                 p.jitter_sigma, scenario.seed, sensor_channel(sensor), noise_channel(sensor));
    Utime last_heard = monotonic_utime(), last_status = last_heard;
    std::int64_t seen = 0;
    while (!shutdown_requested()) {
      // A signal interrupts the wait (EINTR): that is a shutdown, not an LCM failure.
      if (!handle_for(*lcm, 100) && !shutdown_requested()) {
        throw std::runtime_error("LCM receive failed");
      }
      const Utime now = monotonic_utime();
      if (node.counters().truth_received != seen) {
        seen = node.counters().truth_received;
        last_heard = now;
      } else if (idle_exit > 0.0 && seen > 0 && to_seconds(now - last_heard) > idle_exit) {
        spdlog::info("no truth for {} s: exiting", idle_exit);
        break;
      }
      if (now - last_status > 10000000) {
        log_status(node);
        last_status = now;
      }
    }
    log_status(node);
    return 0;
  });
}
