#include "kfloc/bridges/pd6.hpp"

#include "kfloc/bridges/fields.hpp"

namespace kfloc::bridges {
namespace {
constexpr long long kNotMeasured = -32768;  // PD6's marker for a missing velocity

// Velocities (mm/s) of the sentence in kfloc's body frame, and the lock.
ParsedLine velocity(long long transverse, long long longitudinal, long long normal,
                    std::string_view status) {
  if (status != "A" && status != "V") return ParsedLine::malformed("status is not A or V");
  dvl_t m{};
  const bool measured = transverse != kNotMeasured && longitudinal != kNotMeasured &&
                        normal != kNotMeasured;
  m.bottom_lock = status == "A" && measured;
  if (measured) {
    m.velocity[0] = static_cast<double>(longitudinal) * 1e-3;
    m.velocity[1] = static_cast<double>(transverse) * 1e-3;
    m.velocity[2] = -static_cast<double>(normal) * 1e-3;
  }
  return ParsedLine::ok(m);
}
}  // namespace

ParsedLine parse_pd6(std::string_view line) {
  if (line.size() < 3 || line.front() != ':') return ParsedLine::malformed("not a PD6 sentence");
  const auto f = split_fields(line);
  if (f[0] != ":BS" && f[0] != ":BI") return ParsedLine::ignored();
  const std::size_t velocities = f[0] == ":BS" ? 3 : 4;
  if (f.size() != velocities + 2) return ParsedLine::malformed("wrong number of fields");
  long long v[4] = {};
  for (std::size_t i = 0; i < velocities; ++i) {
    const auto x = parse_integer(f[i + 1]);
    if (!x) return ParsedLine::malformed("a velocity is not an integer");
    v[i] = *x;
  }
  // BS: transverse, longitudinal, normal. BI: X (starboard), Y (forward), Z (up), error.
  return velocity(v[0], v[1], v[2], f[velocities + 1]);
}

}  // namespace kfloc::bridges
