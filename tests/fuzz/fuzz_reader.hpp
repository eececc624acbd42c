#pragma once
// Reads typed values off a fuzzer's byte string; past the end it gives zeros, so every
// input, however short, is a valid sequence of values.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace kfloc::fuzz {

class FuzzReader {
 public:
  FuzzReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }

  template <typename T>
  T take() {
    T value{};
    if (pos_ < size_) {
      const std::size_t n = std::min(sizeof(T), size_ - pos_);
      std::memcpy(&value, data_ + pos_, n);
      pos_ += n;
    }
    return value;
  }

  // A double that is mostly near `nominal` (scaled steps of an int8), sometimes raw bits
  // (NaN, Inf, huge, denormal): both the plausible and the hostile ranges get explored.
  double value(double nominal, double step) {
    const auto mode = take<std::uint8_t>();
    if (mode < 16) return take<double>();
    return nominal + step * static_cast<double>(take<std::int8_t>());
  }

  std::string bytes(std::size_t max) {
    // The length first: it moves pos_, and the bound below must see where it moved.
    const std::size_t wanted = take<std::uint8_t>() % (max + 1);
    const std::size_t n = std::min(wanted, size_ - std::min(pos_, size_));
    std::string out(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return out;
  }

  std::string rest() {
    std::string out(reinterpret_cast<const char*>(data_ + std::min(pos_, size_)),
                    size_ - std::min(pos_, size_));
    pos_ = size_;
    return out;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace kfloc::fuzz
