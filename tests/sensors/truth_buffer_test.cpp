// The truth buffer (Table 2.6): the truth at a sample instant is the last simulator state
// before it, propagated with the motion model.
#include <gtest/gtest.h>

#include <vector>

#include "kfloc/scenario/underwater_vehicle.hpp"
#include "kfloc/sensors/truth_buffer.hpp"

using namespace kfloc;
using namespace kfloc::sensors;

namespace {
scenario::MissionSpec survey() {
  scenario::MissionSpec m;
  m.start_position = Eigen::Vector3d(-10.0, 0.0, 2.0);
  m.lawnmower.legs = 4;
  m.lawnmower.leg_length = 60.0;
  m.lawnmower.leg_spacing = 20.0;
  m.lawnmower.depths = {5.0, 12.0};
  m.waypoints = scenario::lawnmower_waypoints(m.lawnmower);
  m.vehicle.current = Eigen::Vector3d(0.05, 0.1, 0.0);
  return m;
}
}  // namespace

TEST(TruthBuffer, UsesTheLastSampleBeforeTheInstantPropagated) {
  scenario::UnderwaterVehicle vehicle(survey());
  TruthBuffer buffer;
  std::vector<scenario::TruthState> states;
  for (int k = 0; k < 3000; ++k) {
    states.push_back(vehicle.state());
    EXPECT_TRUE(buffer.push(vehicle.state()));
    vehicle.step();
  }
  EXPECT_FALSE(buffer.push(states.front()));  // out of order: refused
  EXPECT_FALSE(buffer.at(states.front().utime - 1).has_value());  // nothing before it
  // An instant 7 ms after sample j: propagated from j, it equals sample j+1's linear
  // path; the nearest sample (j+1) would be 3 ms off, the one before 7 ms off.
  const scenario::TruthState& j = states[2990];
  const scenario::TruthState& next = states[2991];
  const auto at = buffer.at(j.utime + 7000);
  ASSERT_TRUE(at.has_value());
  EXPECT_EQ(at->utime, j.utime + 7000);
  const Eigen::Vector3d expected = j.position + 0.7 * (next.position - j.position);
  EXPECT_LT((at->position - expected).norm(), 1e-9);
  EXPECT_GT((next.position - expected).norm(), 1e-3);  // nearest sample: mm off at 1 m/s
  // Exactly on a sample: that sample.
  EXPECT_TRUE(buffer.at(j.utime)->position.isApprox(j.position, 1e-15));
  // A gap longer than max_gap (a lost stream) gives no state.
  EXPECT_FALSE(buffer.at(states.back().utime + 60000).has_value());
}
