#pragma once
// Where a bridge reads from: a serial port (set to raw 8N1 at the given baud rate), any other
// character device, pty or file, or a UDP port (each datagram one or more lines).

#include <cstddef>
#include <string>

namespace kfloc::bridges {

class ByteSource {
 public:
  // Throws std::runtime_error naming the path and the system's reason.
  static ByteSource open_device(const std::string& path, int baud);
  static ByteSource open_udp(const std::string& address, int port);
  ByteSource(ByteSource&& other) noexcept;
  ByteSource& operator=(ByteSource&&) = delete;
  ~ByteSource();

  // End: a file's end. Lost: a serial port or pty that went away (unplugged, hung up).
  enum class Read { Data, Nothing, End, Lost };
  // Waits up to timeout_ms for bytes; `got` is how many were read into buf.
  Read read(char* buf, std::size_t size, int timeout_ms, std::size_t& got);
  bool datagrams() const { return datagrams_; }
  bool terminal() const { return terminal_; }
  const std::string& name() const { return name_; }

 private:
  ByteSource(int fd, bool datagrams, std::string name)
      : fd_(fd), datagrams_(datagrams), name_(std::move(name)) {}
  int fd_ = -1;
  bool datagrams_ = false;
  bool terminal_ = false;
  std::string name_;
};

// The termios speed of a baud rate; throws std::invalid_argument for one it does not know.
unsigned baud_constant(int baud);

}  // namespace kfloc::bridges
