#include "kfloc/common/log_reader.hpp"

#include <sys/mman.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace kfloc {
namespace {

// Read block: large enough that a system call's cost is small against copying its bytes,
// small enough to stay in the cache next to the filter.
constexpr std::size_t kBlock = std::size_t{1} << 20;
// A small file gets a smaller buffer (at least this): zeroing 1 MiB would cost more than
// reading it.
constexpr std::size_t kMinBlock = std::size_t{4} << 10;
// An event this large in a file whose size is unknown (a pipe) is taken as a corrupt length.
constexpr std::size_t kMaxEventInStream = std::size_t{1} << 30;

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

std::uint64_t be64(const std::uint8_t* p) {
  return (std::uint64_t{be32(p)} << 32) | be32(p + 4);
}

}  // namespace

LogReader::LogReader(const std::string& path) : path_(path) {
  file_ = log_format::open_unbuffered(path, "rb");  // buffer_ is the only buffer
  event_.channel.reserve(log_format::kMaxChannelLength);
  std::size_t block = kBlock;
  struct stat st {};
  if (::fstat(fileno(file_), &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= 0) {
    const auto size = static_cast<std::size_t>(st.st_size);
    if (size > 0) {
      // MAP_POPULATE: the page tables are set up in one call instead of a fault per page.
      void* m = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fileno(file_), 0);
      if (m != MAP_FAILED) {
        ::madvise(m, size, MADV_SEQUENTIAL);
        map_ = static_cast<const std::uint8_t*>(m);
        map_size_ = size;
        bytes_ = map_;
        end_ = size;
        eof_ = true;
        return;
      }
    }
    block = std::clamp(size, kMinBlock, kBlock);
  }
  buffer_.resize(block);  // grows in fill() for an event larger than it
  bytes_ = buffer_.data();
}

LogReader::~LogReader() {
  if (map_ != nullptr) ::munmap(const_cast<std::uint8_t*>(map_), map_size_);
  if (file_ != nullptr) std::fclose(file_);
}

void LogReader::fail(LogError::Kind kind, const std::string& what) const {
  throw LogError(kind, path_ + ": " + what);
}

bool LogReader::fill(std::size_t n) {
  if (end_ - begin_ >= n) return true;
  if (map_ != nullptr) return false;  // the whole file is there: the end of it
  if (begin_ > 0) {  // the unread tail (less than one event) to the front
    std::memmove(buffer_.data(), bytes_ + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (n > buffer_.size()) {
    // An event larger than the buffer: grow once for it, unless its length cannot be true
    // (a corrupt length must not allocate gigabytes).
    struct stat st {};
    if (::fstat(fileno(file_), &st) == 0 && S_ISREG(st.st_mode)) {
      if (offset_ + n > static_cast<std::uint64_t>(st.st_size)) return false;
    } else if (n > kMaxEventInStream) {
      return false;
    }
    buffer_.resize(std::max(n, 2 * buffer_.size()));
    bytes_ = buffer_.data();
  }
  while (end_ < n && !eof_) {
    const std::size_t want = buffer_.size() - end_;
    const std::size_t got = std::fread(buffer_.data() + end_, 1, want, file_);
    end_ += got;
    if (got < want) {
      if (std::ferror(file_)) {
        fail(LogError::Kind::Io, std::string("cannot read: ") + std::strerror(errno));
      }
      eof_ = true;
    }
  }
  return end_ - begin_ >= n;
}

std::string LogReader::where() const {
  return "at byte " + std::to_string(offset_) + " (event " + std::to_string(events_) + ")";
}

const LogEvent* LogReader::next() {
  using log_format::kHeaderSize;
  const bool whole_header = fill(kHeaderSize);
  const std::size_t available = end_ - begin_;
  if (!whole_header && available == 0) return nullptr;  // the end of the log, between events
  const std::uint8_t* h = bytes_ + begin_;
  const bool synced = available >= 4 && be32(h) == log_format::kSyncWord;
  if (!synced && events_ == 0) {
    fail(LogError::Kind::NotALog, "does not start with an LCM event: not an lcm-log file");
  }
  if (!whole_header) {
    fail(LogError::Kind::Truncated,
         "the log ends inside the header of the event " + where() + "; the " +
             std::to_string(events_) + " events before it are complete");
  }
  if (!synced) {
    fail(LogError::Kind::Corrupt, "no LCM sync word " + where() + ": the log is corrupt after " +
                                      std::to_string(events_) + " good events");
  }
  const auto channel_length = static_cast<std::int32_t>(be32(h + 20));
  const auto data_length = static_cast<std::int32_t>(be32(h + 24));
  if (channel_length <= 0 || channel_length > log_format::kMaxChannelLength ||
      data_length < 0) {
    fail(LogError::Kind::Corrupt,
         "invalid event header " + where() + " (channel length " + std::to_string(channel_length) +
             ", data length " + std::to_string(data_length) + "): the log is corrupt after " +
             std::to_string(events_) + " good events");
  }
  const std::size_t total = kHeaderSize + static_cast<std::size_t>(channel_length) +
                            static_cast<std::size_t>(data_length);
  if (!fill(total)) {
    fail(LogError::Kind::Truncated,
         "the log ends inside the event " + where() + " of " + std::to_string(total) +
             " bytes; the " + std::to_string(events_) + " events before it are complete");
  }
  h = bytes_ + begin_;  // fill() may have moved the bytes
  event_.eventnum = static_cast<std::int64_t>(be64(h + 4));
  event_.timestamp = static_cast<std::int64_t>(be64(h + 12));
  event_.channel.assign(reinterpret_cast<const char*>(h + kHeaderSize),
                        static_cast<std::size_t>(channel_length));
  event_.data = h + kHeaderSize + channel_length;
  event_.size = data_length;
  begin_ += total;
  offset_ += total;
  ++events_;
  return &event_;
}

}  // namespace kfloc
