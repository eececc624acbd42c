#include "kfloc/bridges/byte_source.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace kfloc::bridges {
namespace {
[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}
}  // namespace

unsigned baud_constant(int baud) {
  switch (baud) {
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default:
      throw std::invalid_argument("baud rate " + std::to_string(baud) +
                                  " is not one of 4800 ... 921600");
  }
}

ByteSource ByteSource::open_device(const std::string& path, int baud) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail("cannot open " + path);
  ByteSource source(fd, false, path);
  source.terminal_ = ::isatty(fd) != 0;
  if (source.terminal_) {  // a serial port or pty: raw bytes, 8 data bits, no parity, 1 stop bit
    termios t{};
    if (::tcgetattr(fd, &t) != 0) fail("cannot read the settings of " + path);
    ::cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    const speed_t speed = baud_constant(baud);
    ::cfsetispeed(&t, speed);
    ::cfsetospeed(&t, speed);
    if (::tcsetattr(fd, TCSANOW, &t) != 0) fail("cannot set " + path + " to raw mode");
  }
  return source;
}

ByteSource ByteSource::open_udp(const std::string& address, int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) fail("cannot open a UDP socket");
  ByteSource source(fd, true, "udp " + address + ":" + std::to_string(port));
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &at.sin_addr) != 1) {
    throw std::invalid_argument("not an IPv4 address: " + address);
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&at), sizeof at) != 0) {
    fail("cannot bind " + source.name_);
  }
  return source;
}

ByteSource::ByteSource(ByteSource&& other) noexcept
    : fd_(other.fd_), datagrams_(other.datagrams_), terminal_(other.terminal_),
      name_(std::move(other.name_)) {
  other.fd_ = -1;
}

ByteSource::~ByteSource() {
  if (fd_ >= 0) ::close(fd_);
}

ByteSource::Read ByteSource::read(char* buf, std::size_t size, int timeout_ms, std::size_t& got) {
  got = 0;
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return Read::Nothing;
    fail("poll on " + name_);
  }
  if (ready == 0) return Read::Nothing;
  const ssize_t n = ::read(fd_, buf, size);
  if (n > 0) {
    got = static_cast<std::size_t>(n);
    return Read::Data;
  }
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return Read::Nothing;
  // 0: the end of a file, or a hung-up tty; EIO: a pty whose other side closed, or an
  // unplugged USB serial adapter. A UDP socket never ends.
  if (n == 0 || errno == EIO) {
    if (datagrams_) return Read::Nothing;
    return terminal_ ? Read::Lost : Read::End;
  }
  fail("cannot read " + name_);
}

}  // namespace kfloc::bridges
