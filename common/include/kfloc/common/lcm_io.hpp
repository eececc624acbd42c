#pragma once
// Thin LCM helpers: open a connection or fail loudly, encode, decode without trusting the
// sender (a malformed message is counted and dropped, never thrown at the caller), and wait for traffic while still noticing a shutdown request.

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace kfloc {

// The URL every kfloc process uses when neither --lcm-url nor LCM_DEFAULT_URL says
// otherwise: LCM's own default (multicast, ttl 0: this host only) with a 4 MiB socket
// receive buffer, so that a process busy for a moment loses no packet at --speed 10. The
// kernel caps the buffer at net.core.rmem_max (docs/launch.md).
inline constexpr const char* kDefaultLcmUrl =
    "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

// Messages liblcm may hold for one subscription before its receive thread drops the next
// ones without a trace: LCM's default is 30 (lcm.c), a 3 ms stall of the handling thread at
// the 9,000 messages/s of an underwater run at --speed 10, and the loss is counted nowhere
// (not in the socket's statistics: the kernel delivered the packet). kfloc subscribes with
// room for seconds of traffic instead (set_queue_capacity below; kfloc-logger has its own).
inline constexpr int kReceiveQueueCapacity = 10000;

// Sets kReceiveQueueCapacity on a subscription; returns it.
lcm::Subscription* with_queue_capacity(lcm::Subscription* subscription,
                                       int capacity = kReceiveQueueCapacity);

// Opens `url`, or the default above when it is empty and LCM_DEFAULT_URL is unset.
// Throws std::runtime_error when the provider cannot be opened.
std::unique_ptr<lcm::LCM> open_lcm(const std::string& url);

// Decodes `rbuf` into `msg`; false when the bytes do not decode as T.
template <typename T>
bool decode(const lcm::ReceiveBuffer& rbuf, T& msg) {
  return msg.decode(rbuf.data, 0, static_cast<int>(rbuf.data_size)) ==
         static_cast<int>(rbuf.data_size);
}

// The LCM encoding of any generated message type.
template <typename T>
std::vector<std::uint8_t> encode(const T& msg) {
  std::vector<std::uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// Handles LCM traffic for up to `timeout_ms`; returns false on an LCM error.
bool handle_for(lcm::LCM& lcm, int timeout_ms);

}  // namespace kfloc
