#pragma once
// Writes an lcm-log through one large buffer: an event is copied into it and the buffer goes
// to the file in blocks, so that writing allocates nothing per event and makes one system
// call per block instead of several stdio calls per event. The bytes are those lcm::LogFile
// writes (events numbered from 0), so logs written either way are identical.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "kfloc/common/log_format.hpp"

namespace kfloc {

class LogWriter {
 public:
  // Creates (truncates) `path`; throws LogError (Io) when it cannot.
  explicit LogWriter(const std::string& path);
  // Closes the file; an error then is lost: call close() to know that the log is complete.
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  // Appends one event; throws LogError (Corrupt) for a channel LCM could not read back
  // (empty or longer than 999 bytes), (Io) when the file cannot be written.
  void write(std::int64_t timestamp, std::string_view channel, const void* data,
             std::int32_t size);
  // Writes what is buffered and closes the file; throws LogError (Io) on failure (a full disk).
  void close();
  // Writes what is buffered to the file now (a live log that others read as it grows).
  void flush();
  std::int64_t events() const { return events_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<std::uint8_t> buffer_;  // capacity fixed at construction
  std::size_t used_ = 0;
  std::int64_t events_ = 0;
};

}  // namespace kfloc
