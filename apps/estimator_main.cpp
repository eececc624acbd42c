// kfloc-estimator: the real-time fusion process. Subscribes the sensor channels named in
// the scenario's `estimator` section and publishes EST_/STATUS_/INNOV_<NAME>.
#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "kfloc/common/config.hpp"
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/common/process.hpp"
#include "kfloc/common/realtime.hpp"
#include "kfloc/common/shutdown.hpp"
#include "kfloc/estimator/estimator_node.hpp"
#include "kfloc/estimator/section_choice.hpp"

namespace {

class LcmPublisher final : public kfloc::estimator::Publisher {
 public:
  explicit LcmPublisher(lcm::LCM& lcm) : lcm_(lcm) {}
  void publish(const std::string& channel, const void* data, int size) override {
    if (lcm_.publish(channel, data, static_cast<unsigned>(size)) != 0 && failed_++ == 0) {
      spdlog::warn("publishing on {} failed: the message is lost (the periodic line "
                   "counts publish failures)", channel);
    }
  }
  std::int64_t failed() const { return failed_; }

 private:
  lcm::LCM& lcm_;
  std::int64_t failed_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kfloc-estimator: real-time EKF/UKF fusion of the sensor channels"};
  kfloc::ProcessOptions common;
  kfloc::add_process_options(app, common);
  std::string config_path, algorithm = "ekf", name, requested_section;
  kfloc::RealtimeOptions rt;
  app.add_option("--config", config_path, "scenario YAML file (its estimator sections)")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--filter", algorithm, "ekf or ukf")->check(CLI::IsMember({"ekf", "ukf"}));
  app.add_option("--name", name, "instance name: channels EST_<NAME>, ... (default: --filter)");
  app.add_option("--section", requested_section,
                 "the scenario's estimator section to use (default: the one tuned for the "
                 "scenario's sensor preset, else estimator)");
  app.add_option("--rt-priority", rt.priority, "SCHED_FIFO priority 1..99 (0: off)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpu", rt.cpus, "pin to these CPUs (repeatable)");
  app.add_flag("--mlock", rt.lock_memory, "lock all memory (no page faults at run time)");

  return kfloc::run_process("kfloc-estimator", app, common, argc, argv, [&] {
    if (name.empty()) name = algorithm;
    const auto scenario = kfloc::Config::load(config_path);
    const auto choice = kfloc::estimator::choose_estimator_section(scenario, requested_section);
    if (!choice.warning.empty()) spdlog::warn("{}", choice.warning);
    const std::string& section = choice.name;
    auto core = kfloc::estimator::make_estimator(scenario, algorithm, section);
    const auto options = kfloc::estimator::read_node_options(scenario.child(section), name);
    scenario.child(section).finish();

    auto lcm = kfloc::open_lcm(common.lcm_url);
    LcmPublisher publisher(*lcm);
    kfloc::estimator::EstimatorNode node(std::move(core), options, publisher);
    for (const auto& channel : node.channels()) {
      kfloc::with_queue_capacity(lcm->subscribeFunction(channel, +[](const lcm::ReceiveBuffer* rbuf,
                                          const std::string& chan,
                                          kfloc::estimator::EstimatorNode* n) {
        n->on_message(chan, rbuf->data, static_cast<int>(rbuf->data_size), rbuf->recv_utime);
      }, &node));
    }
    for (const auto& warning : kfloc::apply_realtime(rt)) spdlog::warn("{}", warning);
    spdlog::info("{} ({}) listening on {} channels", name, algorithm, node.channels().size());

    kfloc::Utime last_log = kfloc::monotonic_utime();
    // No accepted input (wall time): a status every second says so (EstimatorNode::on_idle).
    // Accepted, not received: inputs that are all refused (malformed, late, future) do not
    // advance the data clock, and without this the status would stop with them.
    constexpr kfloc::Utime kIdleStatusPeriod = 1000000;
    kfloc::Utime last_input = kfloc::monotonic_utime(), last_idle = last_input;
    kfloc::Utime newest = node.core().newest();
    while (!kfloc::shutdown_requested()) {
      if (!kfloc::handle_for(*lcm, 100)) {
        if (kfloc::shutdown_requested()) break;
        spdlog::error("LCM receive failed");
        return 1;
      }
      const kfloc::Utime now = kfloc::monotonic_utime();
      if (node.core().newest() != newest) {
        newest = node.core().newest();
        last_input = now;
      } else if (now - last_input >= kIdleStatusPeriod && now - last_idle >= kIdleStatusPeriod) {
        last_idle = now;
        node.on_idle(kfloc::to_seconds(now - last_input));
      }
      if (kfloc::monotonic_utime() - last_log > 10000000) {
        last_log = kfloc::monotonic_utime();
        spdlog::info("{}, publish failures {}", to_string(node.counters()), publisher.failed());
      }
    }
    node.flush();
    spdlog::info("stopping: {}, publish failures {}", to_string(node.counters()),
                 publisher.failed());
    return 0;
  });
}
