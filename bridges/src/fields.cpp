#include "kfloc/bridges/fields.hpp"

#include <charconv>
#include <cmath>

namespace kfloc::bridges {
namespace {
// Devices pad fields with spaces (some PD6 firmware does): trimmed, then an optional '+'.
std::string_view without_plus(std::string_view f) {
  while (!f.empty() && f.front() == ' ') f.remove_prefix(1);
  while (!f.empty() && f.back() == ' ') f.remove_suffix(1);
  return !f.empty() && f.front() == '+' ? f.substr(1) : f;
}
}  // namespace

std::vector<std::string_view> split_fields(std::string_view line, char separator) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    out.push_back(line.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return out;
    start = end + 1;
  }
}

std::optional<long long> parse_integer(std::string_view field) {
  const std::string_view f = without_plus(field);
  if (f.empty() || f.front() == '+') return std::nullopt;
  long long value = 0;
  const auto [end, error] = std::from_chars(f.data(), f.data() + f.size(), value);
  if (error != std::errc() || end != f.data() + f.size()) return std::nullopt;
  return value;
}

std::optional<double> parse_number(std::string_view field) {
  const std::string_view f = without_plus(field);
  if (f.empty() || f.front() == '+') return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(f.data(), f.data() + f.size(), value);
  if (error != std::errc() || end != f.data() + f.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

}  // namespace kfloc::bridges
