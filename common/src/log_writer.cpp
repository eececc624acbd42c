#include "kfloc/common/log_writer.hpp"

#include <cerrno>
#include <cstring>

namespace kfloc {
namespace {

// Write block: one system call per MiB of log.
constexpr std::size_t kBlock = std::size_t{1} << 20;

std::uint8_t* put32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
  return p + 4;
}

std::uint8_t* put64(std::uint8_t* p, std::uint64_t v) {
  return put32(put32(p, static_cast<std::uint32_t>(v >> 32)), static_cast<std::uint32_t>(v));
}

}  // namespace

LogWriter::LogWriter(const std::string& path) : path_(path), buffer_(kBlock) {
  file_ = log_format::open_unbuffered(path, "wb");  // buffer_ is the only buffer
}

LogWriter::~LogWriter() {
  if (file_ == nullptr) return;
  try {
    flush();
  } catch (const LogError&) {  // a destructor cannot report it: close() does
  }
  std::fclose(file_);
}

void LogWriter::write(std::int64_t timestamp, std::string_view channel, const void* data,
                      std::int32_t size) {
  using log_format::kHeaderSize;
  if (channel.empty() || channel.size() > static_cast<std::size_t>(log_format::kMaxChannelLength) ||
      size < 0) {
    throw LogError(LogError::Kind::Corrupt,
                   path_ + ": an event needs a channel of 1 to 999 bytes and a size >= 0, got " +
                       std::to_string(channel.size()) + " and " + std::to_string(size));
  }
  const std::size_t head = kHeaderSize + channel.size();
  const auto bytes = static_cast<std::size_t>(size);
  if (used_ + head + bytes > buffer_.size()) flush();
  std::uint8_t* p = buffer_.data() + used_;
  p = put32(p, log_format::kSyncWord);
  p = put64(p, static_cast<std::uint64_t>(events_));
  p = put64(p, static_cast<std::uint64_t>(timestamp));
  p = put32(p, static_cast<std::uint32_t>(channel.size()));
  p = put32(p, static_cast<std::uint32_t>(size));
  std::memcpy(p, channel.data(), channel.size());
  used_ += head;
  if (head + bytes <= buffer_.size()) {
    if (bytes > 0) std::memcpy(buffer_.data() + used_, data, bytes);
    used_ += bytes;
  } else {  // larger than the buffer: its data straight to the file
    flush();
    if (std::fwrite(data, 1, bytes, file_) != bytes) {
      throw LogError(LogError::Kind::Io, path_ + ": cannot write: " + std::strerror(errno));
    }
  }
  ++events_;
}

void LogWriter::flush() {
  if (used_ == 0) return;
  const std::size_t n = used_;
  used_ = 0;
  if (std::fwrite(buffer_.data(), 1, n, file_) != n) {
    throw LogError(LogError::Kind::Io, path_ + ": cannot write: " + std::strerror(errno));
  }
}

void LogWriter::close() {
  if (file_ == nullptr) return;
  std::FILE* f = file_;
  try {
    flush();
  } catch (const LogError&) {
    file_ = nullptr;
    std::fclose(f);
    throw;
  }
  file_ = nullptr;
  if (std::fclose(f) != 0) {
    throw LogError(LogError::Kind::Io, path_ + ": cannot write: " + std::strerror(errno));
  }
}

}  // namespace kfloc
