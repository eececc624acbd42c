#pragma once
// Splitting a protocol line into comma-separated fields and reading numbers from them
// strictly: the whole field, spaces around it aside, must be the number (a leading '+'
// allowed), nothing else.

#include <optional>
#include <string_view>
#include <vector>

namespace kfloc::bridges {

std::vector<std::string_view> split_fields(std::string_view line, char separator = ',');
std::optional<long long> parse_integer(std::string_view field);
// Finite numbers only.
std::optional<double> parse_number(std::string_view field);

}  // namespace kfloc::bridges
