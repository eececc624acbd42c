// No heap allocation per event in kfloc-replay's loop: LogReader -> both nodes -> LogWriter,
// input events copied to the output, late measurements rewinding the filters. Counted by the
// allocation counter (tests/support) after a warm-up, as in engine_allocation_test.cpp;
// status messages are off (they are built at their own rate and do allocate).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <random>

#include "allocation_counter.hpp"
#include "kfloc/estimator/log_replay.hpp"
#include "node_messages.hpp"

namespace kfloc::estimator {
namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "kfloc_replay_alloc_" + std::to_string(::getpid()) + "_" + name;
}

// The dataset's messages, each logged up to 0.25 s after its measurement (so many arrive
// late and rewind the filter), with an event on a channel no node takes between them.
std::int64_t write_input_log(const std::string& path) {
  const auto d = testing::make_dataset(40.0, 31);
  const auto messages = testing::as_messages(d);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<Utime> delay(0, 250000);
  std::vector<std::pair<Utime, std::size_t>> order;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    order.push_back({d.measurements[i].utime + delay(rng), i});
  }
  std::stable_sort(order.begin(), order.end());
  LogWriter log(path);
  const std::vector<std::uint8_t> other(300, 5);
  for (const auto& [t, i] : order) {
    const auto& m = messages[i];
    log.write(t, m.channel, m.bytes.data(), static_cast<std::int32_t>(m.bytes.size()));
    log.write(t, "SIM_TRUTH", other.data(), static_cast<std::int32_t>(other.size()));
  }
  log.close();
  return log.events();
}

TEST(LogReplayAllocation, ReplayingInLogOrderAllocatesNothingPerEvent) {
  const std::string in_path = temp_path("in"), out_path = temp_path("out");
  const std::int64_t total = write_input_log(in_path);
  const std::int64_t warm = total / 4;  // 10 s of the 40
  std::string scenario = testing::scenario_with_sensor_errors();
  const std::string output = "  sensors:\n";
  scenario.replace(scenario.find(output), output.size(),
                   "  output: {status_rate: 0.0}\n" + output);
  const auto config = Config::parse(scenario, "test-scenario");

  LogReader in(in_path);
  LogWriter out(out_path);
  LogPublisher publisher(out);
  Nodes nodes;
  for (const char* algorithm : {"ekf", "ukf"}) {
    auto options = read_node_options(config.child("estimator"), algorithm);
    options.record_inputs = false;
    nodes.push_back(std::make_unique<EstimatorNode>(make_estimator(config, algorithm), options,
                                                    publisher));
  }
  LogOrderReplay replay(in, publisher, nodes, /*copy_inputs=*/true);
  while (replay.events() < warm && replay.step()) {
  }
  ASSERT_TRUE(nodes[0]->core().initialized() && nodes[1]->core().initialized());
  const long before = kfloc::testing::allocations();
  const auto written_before = out.events();
  while (replay.step()) {
  }
  const long during = kfloc::testing::allocations() - before;
  const std::int64_t replayed = replay.events() - warm;
  EXPECT_EQ(replay.events(), total);
  EXPECT_GT(out.events() - written_before, 2 * replayed) << "inputs plus EST and INNOV";
  for (const auto& node : nodes) EXPECT_GT(node->counters().fused, 3000);
  EXPECT_EQ(during, 0) << "allocations over " << replayed << " events";
  replay.finish();
  out.close();
  std::remove(in_path.c_str());
  std::remove(out_path.c_str());
}

}  // namespace
}  // namespace kfloc::estimator
