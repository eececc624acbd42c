// No heap allocation per message on the estimator's path: decode, the time and duplicate
// checks, fusion on arrival, rewinds for late measurements, the estimate and innovation
// messages. The allocation counter (tests/support) replaces operator new and malloc in this
// binary. Measured after a warm-up (the first fix allocates once, buffers reach their size);
// status messages are off here (they are built at their own rate and do allocate).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "allocation_counter.hpp"
#include "node_messages.hpp"

namespace kfloc::estimator {
namespace {

class DiscardingPublisher final : public Publisher {
 public:
  void publish(const std::string&, const void*, int size) override { bytes += size; }
  long bytes = 0;
};

// The messages of `d`, each delayed by up to 0.25 s (inside the 0.3 s horizon) and sent in
// order of arrival, so that most ranges and many others arrive late and rewind the filter.
std::vector<testing::Message> late_arrivals(const testing::Dataset& d, unsigned seed) {
  const auto messages = testing::as_messages(d);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Utime> delay(0, 250000);
  std::vector<std::pair<Utime, std::size_t>> order;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    order.push_back({d.measurements[i].utime + delay(rng), i});
  }
  std::stable_sort(order.begin(), order.end());
  std::vector<testing::Message> out;
  for (const auto& [t, i] : order) out.push_back(messages[i]);
  return out;
}

class EngineAllocation : public ::testing::TestWithParam<std::string> {};

TEST_P(EngineAllocation, OnMessageAllocatesNothingIncludingRewinds) {
  std::string scenario = testing::scenario_with_sensor_errors();
  const std::string output = "  sensors:\n";
  scenario.replace(scenario.find(output), output.size(),
                   "  output: {status_rate: 0.0}\n" + output);
  const auto config = Config::parse(scenario, "test-scenario");
  DiscardingPublisher pub;
  EstimatorNode node(make_estimator(config, GetParam()),
                     read_node_options(config.child("estimator"), GetParam()), pub);
  const auto input = late_arrivals(testing::make_dataset(40.0, 31), 7);
  const std::size_t warm = input.size() / 4;  // 10 s
  for (std::size_t i = 0; i < warm; ++i) {
    node.on_message(input[i].channel, input[i].bytes.data(),
                    static_cast<int>(input[i].bytes.size()), 0);
  }
  ASSERT_TRUE(node.core().initialized());
  const long before = kfloc::testing::allocations();
  const auto rewinds_before = node.core().rewinds();
  for (std::size_t i = warm; i < input.size(); ++i) {
    node.on_message(input[i].channel, input[i].bytes.data(),
                    static_cast<int>(input[i].bytes.size()), 0);
  }
  const long during = kfloc::testing::allocations() - before;
  EXPECT_GT(node.core().rewinds() - rewinds_before, 500) << "the test must exercise rewinds";
  EXPECT_GT(node.counters().fused, 3000);
  EXPECT_EQ(during, 0) << "allocations over " << input.size() - warm << " messages";
}

INSTANTIATE_TEST_SUITE_P(BothFilters, EngineAllocation, ::testing::Values("ekf", "ukf"));

}  // namespace
}  // namespace kfloc::estimator
