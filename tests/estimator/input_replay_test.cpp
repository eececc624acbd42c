// Live vs replay: a node records the order it received its inputs in (INPUTS_<NAME>); fed a
// log whose events another receiver wrote in a different order, follow_inputs() restores the
// live order, and a second node fed that way publishes the same EST and INNOV bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "kfloc/estimator/input_replay.hpp"
#include "node_messages.hpp"

namespace kfloc::estimator {
namespace {

using testing::as_messages;
using testing::make_node;
using testing::Message;
using testing::RecordingPublisher;

std::vector<Message> only(const std::vector<Message>& all, const std::string& a,
                          const std::string& b) {
  std::vector<Message> out;
  for (const auto& m : all) {
    if (m.channel == a || m.channel == b) out.push_back(m);
  }
  return out;
}

// The inputs as a second receiver might have heard them: neighbours from different senders
// swapped now and then (each sender's own messages stay in order, as on one socket).
std::vector<Message> interleaved_differently(std::vector<Message> input, unsigned seed) {
  std::mt19937 rng(seed);
  for (std::size_t i = 0; i + 1 < input.size(); ++i) {
    if (input[i].channel != input[i + 1].channel && rng() % 3 == 0) {
      std::swap(input[i], input[i + 1]);
      ++i;
    }
  }
  return input;
}

TEST(InputReplay, FollowingTheRecordedOrderReproducesTheLiveEstimatesBitForBit) {
  for (const char* algorithm : {"ekf", "ukf"}) {
    const auto input = as_messages(testing::make_dataset(20.0, 21, 0.02));
    RecordingPublisher live_out;
    auto live = make_node(live_out, algorithm);
    // Wall-clock arrivals of the live estimator (the data clock judges with them).
    const auto arrival = [](std::size_t i) { return Utime{1'000'000} + 500 * static_cast<Utime>(i); };
    for (std::size_t i = 0; i < input.size(); ++i) {
      const auto& m = input[i];
      live->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), arrival(i));
    }
    live->flush();
    // The logger's file: the inputs in another interleaving, stamped with its own times, plus
    // what the estimator published.
    std::vector<LoggedEvent> log;
    for (const auto& m : interleaved_differently(input, 5)) {
      log.push_back({m.channel, static_cast<std::int64_t>(log.size()) * 777, m.bytes});
    }
    for (const auto& m : live_out.messages) log.push_back({m.channel, 0, m.bytes});

    RecordingPublisher replay_out, plain_out;
    auto replay = make_node(replay_out, algorithm);
    const FollowedInputs order = follow_inputs(log, *replay);
    EXPECT_EQ(order.recorded, static_cast<std::int64_t>(input.size()));
    EXPECT_EQ(order.missing, 0);
    EXPECT_EQ(order.unheard, 0);
    EXPECT_GT(order.batches, 30);  // with every status, 2 Hz over 20 s
    EXPECT_TRUE(order.complete());
    for (std::size_t k = 0; k < order.events.size(); ++k) {
      ASSERT_EQ(order.events[k].arrival, arrival(k)) << "the live arrival, not the logger's time";
    }
    for (const auto& in : order.events) {
      const auto& e = log[in.event];
      replay->on_message(e.channel, e.data.data(), static_cast<int>(e.data.size()), in.arrival);
    }
    replay->flush();
    const std::string upper = algorithm == std::string("ekf") ? "EKF" : "UKF";
    const auto est = "EST_" + upper, innov = "INNOV_" + upper;
    EXPECT_EQ(only(replay_out.messages, est, innov), only(live_out.messages, est, innov))
        << algorithm;
    // In the logger's order the estimates differ (the test would not show anything otherwise).
    auto plain = make_node(plain_out, algorithm);
    for (const auto& e : log) {
      plain->on_message(e.channel, e.data.data(), static_cast<int>(e.data.size()), 0);
    }
    plain->flush();
    EXPECT_NE(only(plain_out.messages, est, innov), only(live_out.messages, est, innov));
  }
}

TEST(InputReplay, InputsTheLogLostAreCountedAndALogWithoutTheRecordIsAnError) {
  const auto input = as_messages(testing::make_dataset(5.0, 22));
  RecordingPublisher live_out;
  auto live = make_node(live_out, "ekf");
  for (const auto& m : input) {
    live->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 0);
  }
  live->flush();
  std::vector<LoggedEvent> log;
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (i % 10 != 3) log.push_back({input[i].channel, 0, input[i].bytes});
  }
  RecordingPublisher unused;
  auto replay = make_node(unused, "ekf");
  EXPECT_THROW(follow_inputs(log, *replay), std::runtime_error);  // no INPUTS_EKF yet
  for (const auto& m : live_out.messages) log.push_back({m.channel, 0, m.bytes});
  const FollowedInputs order = follow_inputs(log, *replay);
  EXPECT_EQ(order.missing, static_cast<std::int64_t>((input.size() + 6) / 10));
  EXPECT_EQ(order.events.size(), input.size() - static_cast<std::size_t>(order.missing));
  EXPECT_FALSE(order.complete());
  // A lost batch of the record: its inputs are unknown, and it is said.
  std::vector<LoggedEvent> gap;
  bool dropped = false;
  for (const auto& e : log) {
    if (!dropped && e.channel == "INPUTS_EKF" && &e != &log.back()) {
      dropped = true;
      continue;
    }
    gap.push_back(e);
  }
  const FollowedInputs with_gap = follow_inputs(gap, *replay);
  EXPECT_EQ(with_gap.lost_batches, 0) << "the first batch dropped leaves no gap in seq";
  std::vector<LoggedEvent> middle;
  int batch = 0;
  for (const auto& e : log) {
    if (e.channel == "INPUTS_EKF" && batch++ == 3) continue;
    middle.push_back(e);
  }
  const FollowedInputs missing_batch = follow_inputs(middle, *replay);
  EXPECT_EQ(missing_batch.lost_batches, 1);
  EXPECT_FALSE(missing_batch.complete());
}

}  // namespace
}  // namespace kfloc::estimator
