#pragma once
// Reads an lcm-log through one large buffer, or, for a regular file, from a read-only mapping
// of the whole file (the kernel then copies nothing: read() copied every byte out of the page
// cache). Each event is a view into the buffer or the mapping, valid until the next call, so
// that reading allocates nothing per event (lcm::LogFile allocates three blocks per event and
// reads through stdio's 4 KiB buffer). A mapped file is read as it was when it was opened: a
// log that grows while it is replayed ends at that size (a pipe or a file that cannot be
// mapped is read through the buffer).
//
// A bad log is reported, never skipped: lcm::LogFile resynchronises on the next sync word
// after garbage and ends silently at a truncated or corrupt event, so a replay of a damaged
// log would quietly lose its tail. Here such an event throws LogError naming the byte offset
// and the number of good events before it.

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "kfloc/common/log_format.hpp"

namespace kfloc {

struct LogEvent {
  std::int64_t eventnum = 0;
  std::int64_t timestamp = 0;  // us (lcm-logger: when it received the message)
  std::string channel;         // reused: assigning a name never allocates
  const std::uint8_t* data = nullptr;
  std::int32_t size = 0;
};

class LogReader {
 public:
  // Throws LogError (Io) when `path` cannot be opened.
  explicit LogReader(const std::string& path);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next event, or nullptr at the end of the log. Throws LogError when the log is not an
  // lcm-log, ends inside an event, has an invalid header, or cannot be read.
  const LogEvent* next();
  // Events returned so far.
  std::int64_t events() const { return events_; }
  const std::string& path() const { return path_; }

 private:
  // Makes `n` bytes from the current position available; false at the end of the file.
  bool fill(std::size_t n);
  // Where the current event starts, for errors only (it allocates).
  std::string where() const;
  [[noreturn]] void fail(LogError::Kind kind, const std::string& what) const;

  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  const std::uint8_t* map_ = nullptr;  // the whole file, when mapped (then buffer_ is unused)
  std::size_t map_size_ = 0;
  const std::uint8_t* bytes_ = nullptr;  // map_ or buffer_.data()
  std::size_t begin_ = 0, end_ = 0;  // unread bytes are bytes_[begin_, end_)
  std::uint64_t offset_ = 0;         // file offset of bytes_[begin_]
  bool eof_ = false;
  std::int64_t events_ = 0;
  LogEvent event_;
};

}  // namespace kfloc
