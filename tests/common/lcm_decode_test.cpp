// C++ decodes what C++ encoded, doubles included (guards the -fno-strict-aliasing fix in
// lcmtypes/CMakeLists.txt: without it GCC 12 -O2 decodes every double as 0).
#include <gtest/gtest.h>

#include <vector>

#include "kfloc/depth_t.hpp"
#include "kfloc/estimate_t.hpp"

namespace {

template <typename T>
T round_trip(const T& in) {
  std::vector<char> buf(static_cast<std::size_t>(in.getEncodedSize()));
  EXPECT_EQ(in.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  T out{};
  EXPECT_EQ(out.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return out;
}

TEST(LcmTypes, DoublesSurviveEncodeAndDecode) {
  kfloc::depth_t d{};
  d.utime = 123;
  d.depth = 10.5;
  EXPECT_EQ(round_trip(d).depth, 10.5);

  kfloc::estimate_t e{};
  e.n = 2;
  e.state_names = {"a", "b"};
  e.state = {1.25, -2.5};
  e.covariance = {{0.5, 0.1}, {0.1, 0.25}};
  e.position[1] = 3.75;
  const auto out = round_trip(e);
  EXPECT_EQ(out.state, e.state);
  EXPECT_EQ(out.covariance, e.covariance);
  EXPECT_EQ(out.position[1], 3.75);
}

}  // namespace
