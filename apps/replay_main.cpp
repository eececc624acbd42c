// kfloc-replay: runs estimators over an lcm-log as fast as possible, with the same node and
// engine as the live process, and writes the input events plus the estimates to a new log.
#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include <memory>
#include <set>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/common/process.hpp"
#include "kfloc/common/shutdown.hpp"
#include "kfloc/estimator/estimator_node.hpp"
#include "kfloc/estimator/input_replay.hpp"

namespace {

// Writes published messages into the output log, stamped with the input event's time.
class LogPublisher final : public kfloc::estimator::Publisher {
 public:
  explicit LogPublisher(lcm::LogFile& out) : out_(out) {}
  void set_timestamp(int64_t t) { timestamp_ = t; }
  void publish(const std::string& channel, const void* data, int size) override {
    lcm::LogEvent event{};
    event.timestamp = timestamp_;
    event.channel = channel;
    event.datalen = size;
    event.data = const_cast<void*>(data);
    if (out_.writeEvent(&event) != 0) throw std::runtime_error("cannot write the output log");
  }

 private:
  lcm::LogFile& out_;
  int64_t timestamp_ = 0;
};

using Nodes = std::vector<std::unique_ptr<kfloc::estimator::EstimatorNode>>;

// Every node sees the log's events in the order lcm-logger wrote them.
std::int64_t replay_in_log_order(lcm::LogFile& in, Nodes& nodes,
                                 const std::vector<std::set<std::string>>& subscribed,
                                 LogPublisher& publisher, bool estimates_only) {
  std::int64_t events = 0;
  while (const lcm::LogEvent* event = in.readNextEvent()) {
    if (kfloc::shutdown_requested()) break;
    publisher.set_timestamp(event->timestamp);
    if (!estimates_only) publisher.publish(event->channel, event->data, event->datalen);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!subscribed[i].count(event->channel)) continue;
      nodes[i]->on_message(event->channel, event->data, event->datalen, event->timestamp);
    }
    ++events;
  }
  for (auto& node : nodes) node->flush();
  return events;
}

// Each node sees its inputs in the order the live estimator of its name received them.
std::int64_t replay_following_inputs(lcm::LogFile& in, Nodes& nodes, LogPublisher& publisher,
                                     bool estimates_only) {
  std::vector<kfloc::estimator::LoggedEvent> log;
  while (const lcm::LogEvent* e = in.readNextEvent()) {
    const auto* p = static_cast<const std::uint8_t*>(e->data);
    log.push_back({e->channel, e->timestamp, {p, p + e->datalen}});
    publisher.set_timestamp(e->timestamp);
    if (!estimates_only) publisher.publish(e->channel, e->data, e->datalen);
  }
  for (std::size_t i = 0; i < nodes.size() && !log.empty(); ++i) {
    const auto order = kfloc::estimator::follow_inputs(log, *nodes[i]);
    spdlog::info("{}: {} inputs in {} batches; {} of them not in the log, {} in the log but "
                 "not in the record (after its last batch, or never taken)",
                 nodes[i]->inputs_channel(), order.recorded, order.batches, order.missing,
                 order.unheard);
    if (!order.complete()) {
      spdlog::warn("{}: the replay cannot match the live run: {} inputs lost by the logger, {} "
                   "batches of the record lost, {} restarts of the live estimator",
                   nodes[i]->inputs_channel(), order.missing, order.lost_batches,
                   order.restarts);
    }
    for (const auto& in_order : order.events) {
      if (kfloc::shutdown_requested()) break;
      const auto& e = log[in_order.event];
      publisher.set_timestamp(e.timestamp);
      nodes[i]->on_message(e.channel, e.data.data(), static_cast<int>(e.data.size()),
                           in_order.arrival);
    }
    nodes[i]->flush();
  }
  return static_cast<std::int64_t>(log.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kfloc-replay: estimators over an lcm-log, as fast as possible"};
  kfloc::ProcessOptions common;
  kfloc::add_process_options(app, common);
  std::string config_path, in_path, out_path;
  std::vector<std::string> filters{"ekf"}, names, sections;
  bool estimates_only = false, follow_inputs = false;
  app.add_option("--config", config_path, "scenario YAML file (its `estimator` section)")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--in", in_path, "input lcm-log")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "output lcm-log (inputs + estimates)")->required();
  app.add_option("--filter", filters, "ekf and/or ukf (repeatable)")
      ->check(CLI::IsMember({"ekf", "ukf"}));
  app.add_option("--name", names, "instance names, one per --filter (default: the filter)");
  app.add_option("--section", sections,
                 "estimator sections of the scenario, one per --filter (default: estimator)");
  app.add_flag("--estimates-only", estimates_only, "do not copy the input events");
  app.add_flag("--follow-inputs", follow_inputs,
               "feed each estimator its inputs in the order the live one received them "
               "(its INPUTS_<NAME> in the log), to reproduce a live run bit for bit");

  return kfloc::run_process("kfloc-replay", app, common, argc, argv, [&]() -> int {
    if ((!names.empty() && names.size() != filters.size()) ||
        (!sections.empty() && sections.size() != filters.size())) {
      spdlog::error("--name and --section must be given once per --filter, or not at all");
      return kfloc::kExitUsage;
    }
    const auto scenario = kfloc::Config::load(config_path);
    lcm::LogFile in(in_path, "r");
    if (!in.good()) throw std::runtime_error("cannot read " + in_path);
    lcm::LogFile out(out_path, "w");
    if (!out.good()) throw std::runtime_error("cannot write " + out_path);
    LogPublisher publisher(out);

    std::vector<std::unique_ptr<kfloc::estimator::EstimatorNode>> nodes;
    std::vector<std::set<std::string>> subscribed;
    for (std::size_t i = 0; i < filters.size(); ++i) {
      const std::string name = names.empty() ? filters[i] : names[i];
      const std::string section = sections.empty() ? "estimator" : sections[i];
      auto core = kfloc::estimator::make_estimator(scenario, filters[i], section);
      auto options = kfloc::estimator::read_node_options(scenario.child(section), name);
      // The input order is a live run's record; a replay's own would only shadow the live
      // INPUTS_<NAME> that its output copies.
      options.record_inputs = false;
      nodes.push_back(std::make_unique<kfloc::estimator::EstimatorNode>(
          std::move(core), options, publisher));
      scenario.child(section).finish();
      const auto channels = nodes.back()->channels();
      subscribed.emplace_back(channels.begin(), channels.end());
    }

    const std::int64_t events =
        follow_inputs ? replay_following_inputs(in, nodes, publisher, estimates_only)
                      : replay_in_log_order(in, nodes, subscribed, publisher, estimates_only);
    if (events == 0 && !kfloc::shutdown_requested()) {
      spdlog::error("{}: no LCM log event in it: not an lcm-log file, or empty", in_path);
      return kfloc::kExitUsage;
    }
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      spdlog::info("{}: {}", names.empty() ? filters[i] : names[i],
                   kfloc::estimator::to_string(nodes[i]->counters()));
    }
    spdlog::info("replayed {} events from {} into {}", events, in_path, out_path);
    return 0;
  });
}
