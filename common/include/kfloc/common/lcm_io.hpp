#pragma once
// Thin LCM helpers: open a connection or fail loudly, decode without trusting the
// sender (a malformed message is counted and dropped, never thrown at the caller),
// and wait for traffic while still noticing a shutdown request.

#include <lcm/lcm-cpp.hpp>

#include <memory>
#include <string>

namespace kfloc {

// Throws std::runtime_error when the provider cannot be opened.
std::unique_ptr<lcm::LCM> open_lcm(const std::string& url);

// Decodes `rbuf` into `msg`; false when the bytes do not decode as T.
template <typename T>
bool decode(const lcm::ReceiveBuffer& rbuf, T& msg) {
  return msg.decode(rbuf.data, 0, static_cast<int>(rbuf.data_size)) ==
         static_cast<int>(rbuf.data_size);
}

// Handles LCM traffic for up to `timeout_ms`; returns false on an LCM error.
bool handle_for(lcm::LCM& lcm, int timeout_ms);

}  // namespace kfloc
