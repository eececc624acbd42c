#include "kfloc/sensors/batch_generator.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "kfloc/common/lcm_io.hpp"
#include "kfloc/scenario/make_truth_world.hpp"
#include "kfloc/sensors/messages.hpp"
#include "kfloc/sensors/publication_queue.hpp"
#include "kfloc/sensors/sensor_sampler.hpp"

namespace kfloc::sensors {

BatchResult generate_batch_log(const scenario::Scenario& scenario, const std::string& path,
                               bool (*cancelled)()) {
  lcm::LogFile log(path, "w");
  if (!log.good()) throw std::runtime_error(path + ": cannot open the log for writing");

  const auto world = scenario::make_truth_world(scenario);
  std::vector<SensorSampler> samplers;
  samplers.reserve(scenario.sensors.size());  // Measurement::params points into them
  for (const auto& p : scenario.sensors) samplers.emplace_back(scenario, p.name);
  const std::string resolved = scenario::resolved_yaml(scenario);

  BatchResult result;
  PublicationQueue queue;
  std::vector<Measurement> measurements;
  auto write = [&](Utime timestamp, const EncodedMessage& m) {
    lcm::LogEvent event{};
    event.timestamp = timestamp;
    event.channel = m.channel;
    event.datalen = static_cast<std::int32_t>(m.bytes.size());
    event.data = const_cast<std::uint8_t*>(m.bytes.data());
    if (log.writeEvent(&event) != 0) throw std::runtime_error(path + ": write failed");
    ++result.events;
    ++result.per_channel[m.channel];
  };

  const auto steps = static_cast<std::int64_t>(std::llround(scenario.duration / scenario.truth_step));
  Utime next_scenario = 0;  // SIM_SCENARIO at t = 0 and then once per simulated second
  for (std::int64_t k = 0; k <= steps; ++k) {
    const scenario::TruthState& truth = world->state();
    if (truth.utime >= next_scenario) {
      next_scenario += 1000000;
      if (cancelled != nullptr && cancelled()) break;
      queue.push(truth.utime, {scenario::kScenarioChannel,
                               encode(scenario::scenario_message(scenario, truth.utime, resolved))});
    }
    queue.push(truth.utime, {scenario::kTruthChannel, encode(to_message(truth, world->vehicle()))});
    for (auto& sampler : samplers) {
      measurements.clear();
      sampler.push_truth(truth, measurements);
      for (const auto& m : measurements) {
        if (m.outcome == SampleOutcome::Measured) queue.push(m.publish_utime, encode_measurement(m));
        queue.push(m.publish_utime, encode_noise(m));
      }
    }
    queue.release(truth.utime, write);
    ++result.truth_steps;
    world->step();
  }
  // Whatever is still queued would be published after the simulation ended: a live run
  // never publishes it either.
  return result;
}

}  // namespace kfloc::sensors
