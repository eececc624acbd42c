#pragma once
// The lcm-log file format (LCM's event log, as lcm-logger writes it), shared by LogReader and
// LogWriter: each event is a 28-byte big-endian header (sync word, event number, timestamp
// in us, channel length, data length) followed by the channel name and the data.

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace kfloc {

namespace log_format {
inline constexpr std::uint32_t kSyncWord = 0xEDA1DA01u;
inline constexpr std::size_t kHeaderSize = 4 + 8 + 8 + 4 + 4;
// LCM's own reader refuses channel names of 1000 bytes or more (and empty ones).
inline constexpr std::int32_t kMaxChannelLength = 999;
}  // namespace log_format

// A log that cannot be read (or written) as an lcm-log, with where it went wrong.
class LogError : public std::runtime_error {
 public:
  enum class Kind {
    NotALog,    // the file does not start with an event
    Truncated,  // the file ends inside an event (a logger killed while writing)
    Corrupt,    // an event's header is not valid
    Io,         // the operating system failed to read or write
  };
  LogError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

namespace log_format {
// Opens `path` with fopen `mode` ("rb" or "wb") without stdio's buffer: LogReader and LogWriter
// keep one large buffer of their own. Throws LogError (Io) naming the path and the reason.
inline std::FILE* open_unbuffered(const std::string& path, const char* mode) {
  std::FILE* file = std::fopen(path.c_str(), mode);
  if (file == nullptr) {
    const char* what = mode[0] == 'r' ? "reading" : "writing";
    throw LogError(LogError::Kind::Io,
                   path + ": cannot open for " + what + ": " + std::strerror(errno));
  }
  std::setvbuf(file, nullptr, _IONBF, 0);
  return file;
}
}  // namespace log_format

}  // namespace kfloc
