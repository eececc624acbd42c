// kfloc-replay: runs estimators over an lcm-log as fast as possible, with the same node and
// engine as the live process, and writes the input events plus the estimates to a new log.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <system_error>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/common/log_reader.hpp"
#include "kfloc/common/log_writer.hpp"
#include "kfloc/common/process.hpp"
#include "kfloc/common/shutdown.hpp"
#include "kfloc/estimator/estimator_node.hpp"
#include "kfloc/estimator/log_replay.hpp"
#include "kfloc/estimator/section_choice.hpp"

namespace {

std::int64_t replay_in_log_order(kfloc::LogReader& in, kfloc::estimator::LogPublisher& out,
                                 kfloc::estimator::Nodes& nodes, bool copy_inputs) {
  kfloc::estimator::LogOrderReplay replay(in, out, nodes, copy_inputs);
  try {
    while (!kfloc::shutdown_requested() && replay.step()) {
    }
  } catch (const kfloc::LogError& e) {
    // A damaged input ends the replay where the damage starts, as if the log ended there.
    if (e.kind() != kfloc::LogError::Kind::Io) replay.finish();
    throw;
  }
  replay.finish();
  return replay.events();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kfloc-replay: estimators over an lcm-log, as fast as possible"};
  app.footer(
      "Exit status: 0 done; 1 the input log is truncated or corrupt (reported with the byte "
      "offset; the output holds the replay of the events before the damage) or a run-time "
      "failure; 2 bad usage or configuration, or an input that is not an lcm-log.");
  kfloc::ProcessOptions common;
  kfloc::add_process_options(app, common, /*uses_lcm=*/false);  // files in, a file out
  std::string config_path, in_path, out_path;
  std::vector<std::string> filters{"ekf"}, names, sections;
  bool estimates_only = false, no_innovations = false, follow_inputs = false;
  bool measurement_order = false;
  app.add_option("--config", config_path, "scenario YAML file (its estimator sections)")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--in", in_path, "input lcm-log")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "output lcm-log (inputs + estimates)")->required();
  app.add_option("--filter", filters, "ekf and/or ukf (repeatable)")
      ->check(CLI::IsMember({"ekf", "ukf"}));
  app.add_option("--name", names, "instance names, one per --filter (default: the filter)");
  app.add_option("--section", sections,
                 "estimator sections of the scenario, one per --filter (default: the section "
                 "tuned for the scenario's sensor preset, else estimator)");
  app.add_flag("--estimates-only", estimates_only,
               "do not copy the input events (the output holds only EST_*, INNOV_*, STATUS_*)");
  app.add_flag("--no-innovations", no_innovations,
               "do not write INNOV_<NAME> (the EST_* and STATUS_* bytes are unchanged): for "
               "sweeps that need only the estimates; NIS and gating statistics need them");
  app.add_flag("--follow-inputs", follow_inputs,
               "feed each estimator its inputs in the order the live one received them "
               "(its INPUTS_<NAME> in the log), to reproduce a live run bit for bit");
  app.add_flag("--measurement-order", measurement_order,
               "feed each estimator its inputs sorted by measurement time, each on time: no "
               "late data, no rewinds; for sweeps (the estimates then hold all data up to "
               "their time, unlike the live ones: docs/engine.md)")
      ->excludes("--follow-inputs");

  return kfloc::run_process("kfloc-replay", app, common, argc, argv, [&]() -> int {
    if ((!names.empty() && names.size() != filters.size()) ||
        (!sections.empty() && sections.size() != filters.size())) {
      spdlog::error("--name and --section must be given once per --filter, or not at all");
      return kfloc::kExitUsage;
    }
    // Writing the output over the input would truncate the log that is being read (which
    // LogReader maps: reading a truncated mapping is a crash, not an error).
    std::error_code same_error;
    if (std::filesystem::equivalent(in_path, out_path, same_error)) {
      spdlog::error("--out {} is the input log", out_path);
      return kfloc::kExitUsage;
    }
    const auto scenario = kfloc::Config::load(config_path);
    kfloc::LogReader in(in_path);
    kfloc::LogWriter out(out_path);
    kfloc::estimator::LogPublisher publisher(out);

    kfloc::estimator::Nodes nodes;
    for (std::size_t i = 0; i < filters.size(); ++i) {
      const std::string name = names.empty() ? filters[i] : names[i];
      const auto choice =
          kfloc::estimator::choose_estimator_section(scenario, sections.empty() ? "" : sections[i]);
      if (!choice.warning.empty()) spdlog::warn("{}: {}", name, choice.warning);
      const std::string& section = choice.name;
      auto core = kfloc::estimator::make_estimator(scenario, filters[i], section);
      auto options = kfloc::estimator::read_node_options(scenario.child(section), name);
      // The input order is a live run's record; a replay's own would only shadow the live
      // INPUTS_<NAME> that its output copies.
      options.record_inputs = false;
      if (no_innovations) options.publish_innovations = false;
      nodes.push_back(std::make_unique<kfloc::estimator::EstimatorNode>(
          std::move(core), options, publisher));
      scenario.child(section).finish();
    }

    std::int64_t events = 0;
    try {
      const auto stop = [] { return kfloc::shutdown_requested(); };
      if (follow_inputs) {
        events = kfloc::estimator::replay_following_inputs(in, publisher, nodes,
                                                           !estimates_only, stop);
      } else if (measurement_order) {
        events = kfloc::estimator::replay_in_measurement_order(in, publisher, nodes,
                                                               !estimates_only, stop);
      } else {
        events = replay_in_log_order(in, publisher, nodes, !estimates_only);
      }
    } catch (const kfloc::LogError& e) {
      if (e.kind() == kfloc::LogError::Kind::Io) throw;  // reading or writing failed
      if (e.kind() == kfloc::LogError::Kind::NotALog) {
        spdlog::error("{}", e.what());
        return kfloc::kExitUsage;
      }
      // A damaged input: what was read before the damage is replayed and kept.
      out.close();
      spdlog::error("{}; the output {} holds the replay of the events before it", e.what(),
                    out_path);
      return kfloc::kExitFailure;
    }
    out.close();
    if (events == 0 && !kfloc::shutdown_requested()) {
      spdlog::error("{}: no LCM log event in it: not an lcm-log file, or empty", in_path);
      return kfloc::kExitUsage;
    }
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const auto& core = nodes[i]->core();
      spdlog::info("{}: {}; {} rewinds for late measurements, {} measurements fused again",
                   names.empty() ? filters[i] : names[i],
                   kfloc::estimator::to_string(nodes[i]->counters()), core.rewinds(),
                   core.refused());
    }
    spdlog::info("replayed {} events from {} into {}", events, in_path, out_path);
    return 0;
  });
}
