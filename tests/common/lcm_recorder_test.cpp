// LcmRecorder (kfloc-logger): every message in the log, in order, with LCM's receive time,
// the skipped channels left out, and the log readable while it is being written. The loss
// it exists to prevent (liblcm's 30-message queue under load) is measured live in
// tests/python/test_logger.py.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <string>
#include <vector>

#include "kfloc/common/lcm_recorder.hpp"
#include "kfloc/common/log_reader.hpp"

namespace kfloc {
namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "kfloc_recorder_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<LogEvent> read_all(const std::string& path, std::vector<std::vector<std::uint8_t>>& data) {
  LogReader reader(path);
  std::vector<LogEvent> out;
  while (const LogEvent* e = reader.next()) {
    out.push_back(*e);
    data.emplace_back(e->data, e->data + e->size);
  }
  return out;
}

TEST(LcmRecorder, WritesEveryMessageInOrderAndSkipsTheSelfTest) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  RecorderOptions options;
  options.path = temp_path("all.lcmlog");
  LcmRecorder recorder(lcm, options);
  constexpr int kMessages = 5000;
  for (int i = 0; i < kMessages; ++i) {
    const std::vector<std::uint8_t> payload(static_cast<std::size_t>(i % 300),
                                            static_cast<std::uint8_t>(i));
    lcm.publish(i % 3 == 0 ? "SIM_TRUTH" : "SENSOR_AHRS", payload.data(),
                static_cast<unsigned>(payload.size()));
    if (i % 1000 == 0) lcm.publish("LCM_SELF_TEST", "x", 1);
    while (lcm.handleTimeout(0) > 0) {
    }
  }
  recorder.close();
  EXPECT_EQ(recorder.counts().events, kMessages);
  EXPECT_EQ(recorder.counts().skipped, 5);
  EXPECT_FALSE(recorder.queue_was_full());
  std::vector<std::vector<std::uint8_t>> data;
  const auto events = read_all(options.path, data);
  ASSERT_EQ(events.size(), static_cast<std::size_t>(kMessages));
  for (int i = 0; i < kMessages; ++i) {
    EXPECT_EQ(events[i].eventnum, i);
    EXPECT_EQ(events[i].channel, i % 3 == 0 ? "SIM_TRUTH" : "SENSOR_AHRS");
    ASSERT_EQ(data[i].size(), static_cast<std::size_t>(i % 300));
    if (!data[i].empty()) {
      EXPECT_EQ(data[i][0], static_cast<std::uint8_t>(i));
    }
    EXPECT_GT(events[i].timestamp, 0);  // LCM's receive time, wall clock
  }
  ::unlink(options.path.c_str());
}

TEST(LcmRecorder, PollWritesTheBufferSoThatTheLogCanBeReadWhileItGrows) {
  lcm::LCM lcm("memq://");
  RecorderOptions options;
  options.path = temp_path("live.lcmlog");
  options.flush_interval_s = 0.1;
  LcmRecorder recorder(lcm, options);
  lcm.publish("SIM_TRUTH", "abc", 3);
  while (lcm.handleTimeout(0) > 0) {
  }
  recorder.poll(1000000);  // 1 s after the start of the monotonic clock: due
  std::vector<std::vector<std::uint8_t>> data;
  const auto events = read_all(options.path, data);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].channel, "SIM_TRUTH");
  recorder.close();
  ::unlink(options.path.c_str());
}

TEST(LcmRecorder, AnUnwritableLogIsAnError) {
  lcm::LCM lcm("memq://");
  RecorderOptions options;
  options.path = "/nonexistent-dir/x.lcmlog";
  EXPECT_THROW(LcmRecorder(lcm, options), LogError);
}

}  // namespace
}  // namespace kfloc
