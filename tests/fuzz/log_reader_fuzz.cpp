// Fuzz harness: any bytes as an lcm-log. LogReader returns events that lie inside the file
// and end with nullptr, or throws LogError (not a log, truncated, corrupt); anything else
// (another exception, a crash, a read outside the buffer under the sanitizers, an allocation
// beyond the file's size) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "kfloc/common/log_reader.hpp"

namespace {

// LogReader reads files: each input is written to one temporary file, created once.
const std::string& scratch_path() {
  static const std::string path = [] {
    // On tmpfs where there is one: on ext4, truncating and closing the file each time
    // writes it back (auto_da_alloc), three quarters of an execution.
    std::string p = (::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp") +
                    std::string("/kfloc_log_reader_fuzz_XXXXXX");
    const int fd = ::mkstemp(p.data());
    if (fd < 0) std::abort();
    ::close(fd);
    return p;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;  // data may be null
  if (std::fclose(f) != 0 || !written) std::abort();
  try {
    kfloc::LogReader log(path);
    std::size_t bytes = 0;
    while (const kfloc::LogEvent* e = log.next()) {
      bytes += 28 + e->channel.size() + static_cast<std::size_t>(e->size);
      if (e->channel.empty() || e->channel.size() > 999 || e->size < 0 || bytes > size) {
        std::fprintf(stderr, "an event outside the file or with a bad header was returned\n");
        std::abort();
      }
    }
  } catch (const kfloc::LogError&) {
    // The expected answer to a damaged log.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a LogError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
