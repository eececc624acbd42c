#include "kfloc/bridges/csv_lines.hpp"

#include <limits>

#include "kfloc/bridges/fields.hpp"

namespace kfloc::bridges {

ParsedLine parse_csv(std::string_view line) {
  if (line.empty() || line.front() == '#') return ParsedLine::ignored();
  const auto f = split_fields(line);
  if (f[0] == "depth") {
    if (f.size() != 2) return ParsedLine::malformed("depth wants depth,<metres>");
    const auto d = parse_number(f[1]);
    if (!d) return ParsedLine::malformed("depth is not a number");
    depth_t m{};
    m.depth = *d;
    return ParsedLine::ok(m);
  }
  if (f[0] == "range") {
    if (f.size() != 3) return ParsedLine::malformed("range wants range,<beacon id>,<metres>");
    const auto id = parse_integer(f[1]);
    const auto r = parse_number(f[2]);
    if (!id || *id < 1 || *id > std::numeric_limits<std::int32_t>::max()) {
      return ParsedLine::malformed("beacon id must be an integer >= 1");
    }
    if (!r) return ParsedLine::malformed("range is not a number");
    range_t m{};
    m.beacon_id = static_cast<std::int32_t>(*id);
    m.range = *r;
    return ParsedLine::ok(m);
  }
  if (f[0] == "usbl") {  // a fix and the transceiver it was measured from, NED m
    if (f.size() != 7) return ParsedLine::malformed("usbl wants usbl,<n>,<e>,<d>,<ship n>,<ship e>,<ship d>");
    usbl_t m{};
    for (std::size_t k = 0; k < 6; ++k) {
      const auto v = parse_number(f[k + 1]);
      if (!v) return ParsedLine::malformed("usbl coordinate is not a number");
      (k < 3 ? m.position[k] : m.transceiver[k - 3]) = *v;
    }
    return ParsedLine::ok(m);
  }
  return ParsedLine::malformed("unknown line type (depth, range or usbl)");
}

}  // namespace kfloc::bridges
