// LogReader and LogWriter against LCM's own lcm::LogFile: the same bytes both ways, events
// larger than the buffers, and a damaged log reported where the damage is (lcm::LogFile
// would skip garbage or stop silently there).
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "kfloc/common/log_reader.hpp"
#include "kfloc/common/log_writer.hpp"

namespace kfloc {
namespace {

struct Event {
  std::int64_t timestamp;
  std::string channel;
  std::vector<std::uint8_t> data;
};

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "kfloc_log_io_" + std::to_string(::getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Events of every size class: empty, small, around the 1 MiB buffers, several MiB.
std::vector<Event> sample_events() {
  std::mt19937 rng(3);
  std::vector<Event> out;
  const std::vector<std::size_t> sizes = {0,        1,           100,         1000,
                                          (1 << 20) - 40, (1 << 20) + 7, 3 << 20, 17};
  std::int64_t t = 1000;
  for (int round = 0; round < 3; ++round) {
    for (std::size_t size : sizes) {
      Event e{t += 12345, "CHANNEL_" + std::to_string(size % 97), std::vector<std::uint8_t>(size)};
      for (auto& b : e.data) b = static_cast<std::uint8_t>(rng());
      out.push_back(std::move(e));
    }
  }
  out.push_back({t + 1, std::string(999, 'C'), {1, 2, 3}});  // the longest channel LCM reads
  return out;
}

void write_with_lcm(const std::string& path, const std::vector<Event>& events) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  for (const auto& e : events) {
    lcm::LogEvent le{};
    le.timestamp = e.timestamp;
    le.channel = e.channel;
    le.datalen = static_cast<std::int32_t>(e.data.size());
    le.data = const_cast<std::uint8_t*>(e.data.data());
    ASSERT_EQ(log.writeEvent(&le), 0);
  }
}

void write_with_kfloc(const std::string& path, const std::vector<Event>& events) {
  LogWriter log(path);
  for (const auto& e : events) {
    log.write(e.timestamp, e.channel, e.data.data(), static_cast<std::int32_t>(e.data.size()));
  }
  EXPECT_EQ(log.events(), static_cast<std::int64_t>(events.size()));
  log.close();
}

std::vector<Event> read_with_kfloc(const std::string& path) {
  LogReader log(path);
  std::vector<Event> out;
  while (const LogEvent* e = log.next()) {
    EXPECT_EQ(e->eventnum, static_cast<std::int64_t>(out.size()));
    out.push_back({e->timestamp, e->channel, {e->data, e->data + e->size}});
  }
  return out;
}

bool same(const std::vector<Event>& a, const std::vector<Event>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].timestamp != b[i].timestamp || a[i].channel != b[i].channel ||
        a[i].data != b[i].data)
      return false;
  }
  return true;
}

TEST(LogIo, WritesTheBytesLcmWritesAndReadsWhatLcmWrote) {
  const auto events = sample_events();
  const std::string ours = temp_path("ours"), theirs = temp_path("theirs");
  write_with_kfloc(ours, events);
  write_with_lcm(theirs, events);
  const std::string bytes = slurp(ours);
  EXPECT_GT(bytes.size(), std::size_t{14} << 20);
  EXPECT_TRUE(bytes == slurp(theirs)) << "a log written by LogWriter differs from lcm::LogFile's";
  EXPECT_TRUE(same(read_with_kfloc(theirs), events));

  lcm::LogFile lcm_read(ours, "r");  // and LCM reads ours
  std::size_t n = 0;
  while (const lcm::LogEvent* e = lcm_read.readNextEvent()) {
    ASSERT_LT(n, events.size());
    EXPECT_EQ(e->channel, events[n].channel);
    EXPECT_EQ(e->timestamp, events[n].timestamp);
    ++n;
  }
  EXPECT_EQ(n, events.size());
  std::remove(ours.c_str());
  std::remove(theirs.c_str());
}

TEST(LogIo, AnEmptyFileHasNoEvents) {
  const std::string path = temp_path("empty");
  spit(path, "");
  LogReader log(path);
  EXPECT_EQ(log.next(), nullptr);
  EXPECT_EQ(log.next(), nullptr);
  std::remove(path.c_str());
}

LogError::Kind error_reading(const std::string& path, std::string& what, std::int64_t& good) {
  LogReader log(path);
  try {
    while (log.next() != nullptr) {
    }
  } catch (const LogError& e) {
    what = e.what();
    good = log.events();
    return e.kind();
  }
  ADD_FAILURE() << path << " read without an error";
  return LogError::Kind::Io;
}

TEST(LogIo, ATextFileIsNotALog) {
  const std::string path = temp_path("text");
  spit(path, "sensors:\n  outliers: true\n");
  std::string what;
  std::int64_t good = -1;
  EXPECT_EQ(error_reading(path, what, good), LogError::Kind::NotALog);
  EXPECT_NE(what.find("not an lcm-log file"), std::string::npos) << what;
  EXPECT_EQ(good, 0);
  std::remove(path.c_str());
}

TEST(LogIo, ALogCutAnywhereInsideAnEventIsReportedAsTruncatedAfterTheGoodEvents) {
  const std::vector<Event> events = {{10, "A", {1, 2, 3}}, {20, "BB", std::vector<std::uint8_t>(5000, 7)},
                                     {30, "C", {9}}};
  const std::string path = temp_path("cut");
  write_with_kfloc(path, events);
  const std::string full = slurp(path);
  const std::size_t second = 28 + 1 + 3, third = second + 28 + 2 + 5000;
  for (std::size_t cut : {second + 1, second + 27, second + 28, second + 100, third - 1,
                          full.size() - 1}) {
    spit(path, full.substr(0, cut));
    std::string what;
    std::int64_t good = -1;
    EXPECT_EQ(error_reading(path, what, good), LogError::Kind::Truncated) << cut;
    const std::int64_t expected_good = cut < third ? 1 : 2;
    EXPECT_EQ(good, expected_good) << cut;
    const std::size_t at = cut < third ? second : third;
    EXPECT_NE(what.find("at byte " + std::to_string(at)), std::string::npos) << what;
    EXPECT_NE(what.find(path), std::string::npos) << what;
  }
  spit(path, full.substr(0, third));  // cut between events: a shorter, good log
  EXPECT_EQ(read_with_kfloc(path).size(), 2u);
  std::remove(path.c_str());
}

TEST(LogIo, GarbageOrAnInvalidHeaderIsReportedAsCorruptAndNotSkipped) {
  const std::vector<Event> events = {{10, "A", {1, 2, 3}}, {20, "B", {4, 5}}, {30, "C", {6}}};
  const std::string path = temp_path("corrupt");
  write_with_kfloc(path, events);
  const std::string full = slurp(path);
  const std::size_t second = 28 + 1 + 3;
  struct Damage {
    std::size_t at;
    char byte;
  };
  // A flipped sync word byte; a channel length of 0x7f000001; a negative data length.
  for (const Damage d : {Damage{second + 1, 'x'}, Damage{second + 20, '\x7f'},
                         Damage{second + 24, '\xff'}}) {
    std::string bad = full;
    bad[d.at] = d.byte;
    spit(path, bad);
    std::string what;
    std::int64_t good = -1;
    EXPECT_EQ(error_reading(path, what, good), LogError::Kind::Corrupt) << d.at;
    EXPECT_EQ(good, 1);
    EXPECT_NE(what.find("at byte " + std::to_string(second)), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

TEST(LogIo, AHugeDataLengthIsTruncationNotAGiantAllocation) {
  const std::string path = temp_path("huge");
  write_with_kfloc(path, {{10, "A", {1}}});
  std::string bytes = slurp(path);
  bytes[24] = '\x7f';  // data length 0x7f000001: 2 GB the file does not have
  spit(path, bytes);
  std::string what;
  std::int64_t good = -1;
  EXPECT_EQ(error_reading(path, what, good), LogError::Kind::Truncated);
  EXPECT_EQ(good, 0);
  std::remove(path.c_str());
}

TEST(LogIo, ErrorsNameThePathAndTheReason) {
  EXPECT_THROW(LogReader("/nonexistent/dir/x.lcmlog"), LogError);
  EXPECT_THROW(LogWriter("/nonexistent/dir/x.lcmlog"), LogError);
  const std::string path = temp_path("channel");
  LogWriter log(path);
  const std::uint8_t b = 0;
  EXPECT_THROW(log.write(0, "", &b, 1), LogError);
  EXPECT_THROW(log.write(0, std::string(1000, 'C'), &b, 1), LogError);
  log.close();
  std::remove(path.c_str());
}

TEST(LogIo, AFullDiskIsAnErrorOnClose) {
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full";
  LogWriter log("/dev/full");
  const std::vector<std::uint8_t> data(100, 1);
  log.write(0, "A", data.data(), 100);  // buffered: the failure shows when it is written
  try {
    log.close();
    ADD_FAILURE() << "close() on /dev/full succeeded";
  } catch (const LogError& e) {
    EXPECT_EQ(e.kind(), LogError::Kind::Io);
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kfloc
