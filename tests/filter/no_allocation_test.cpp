// No heap allocation per predict/update step, for Ekf and Ukf on the underwater models (additive
// noise; 6 states, and 11 with the sensor errors) and on a model with non-additive noise
// (augmented UKF). The allocation counter (tests/support) replaces operator new and malloc
// in this binary and counts every allocation; the count must not move while steps run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"
#include "kfloc/models/underwater.hpp"
#include "support.hpp"

namespace kfloc::filter {
namespace {

TEST(AllocationCounter, SeesAllocations) {
  // Direct calls of the replaceable functions (a new-expression may legally be elided).
  const long before = testing::allocations();
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(testing::allocations() - before, 1);
  if (!testing::counts_malloc()) return;  // a sanitizer owns malloc
  // Eigen's heap route (a dynamic-size temporary) and plain malloc are counted too.
  const long m0 = testing::allocations();
  void* (*volatile allocate)(std::size_t) = std::malloc;  // a call the compiler cannot elide
  std::free(allocate(32));
  Eigen::MatrixXd big = Eigen::MatrixXd::Identity(7, 7);
  EXPECT_GE(testing::allocations() - m0, 2) << big(0, 0);
}

template <class F>
class NoAllocation : public ::testing::Test {};
// The 6-state vehicle model, the 11-state model with sensor-error states, the 14-state model
// with the attitude errors too and the 15-state model with a second depth error.
using Filters = ::testing::Types<Ekf<models::UnderwaterProcess>, Ukf<models::UnderwaterProcess>,
                                 Ekf<models::UnderwaterSensorErrorProcess>,
                                 Ukf<models::UnderwaterSensorErrorProcess>,
                                 Ekf<models::UnderwaterAttitudeErrorProcess>,
                                 Ukf<models::UnderwaterAttitudeErrorProcess>,
                                 Ekf<models::UnderwaterTwoDepthErrorProcess>,
                                 Ukf<models::UnderwaterTwoDepthErrorProcess>>;
TYPED_TEST_SUITE(NoAllocation, Filters);

TYPED_TEST(NoAllocation, UnderwaterStepsDoNotAllocate) {
  using namespace models;
  // Configuration may allocate (gates call boost once); the steps may not.
  constexpr int N = TypeParam::N;
  SensorErrors errors;
  for (auto& term : errors.terms) term = {0.05, 0.5};
  const typename TypeParam::ProcessModel process(Eigen::Matrix3d::Identity() * 0.01, true, errors);
  const RangeToBeaconT<N> beacon({0, 0, 0});
  const DvlT<N> dvl;
  const DepthT<N> depth;
  const ChiSquareGate<1> gate1(0.997);
  const ChiSquareGate<3> gate3(0.997);
  const auto range_noise = MeasurementNoise<1>::linear(Covariance<1>(0.01), Vector<1>(0.001));
  TypeParam f;
  State<N> x = State<N>::Zero();
  x.template head<6>() << 50, 60, 10, 1, 0, 0;
  ASSERT_TRUE(f.initialize(x, Covariance<N>::Identity()));
  Attitude att;
  att.covariance = Eigen::Matrix3d::Identity() * 1e-6;
  int fused = 0;
  const long before = testing::allocations();
  for (int k = 0; k < 1000; ++k) {
    att.yaw = 1e-3 * k;
    fused += f.predict(process, att, 0.01) == PredictStatus::Ok;
    const Covariance<1> R = range_noise.covariance_for(beacon, f.state());
    fused += f.update(beacon, Vector<1>(78.7), R, gate1) == UpdateStatus::Fused;
    const auto inn = f.innovate(depth, Vector<1>(10.0), Covariance<1>(0.04));
    if (inn.passes_gate()) fused += f.correct(inn) == UpdateStatus::Fused;
    fused += f.update(dvl, Vector<3>(1, 0, 0), Covariance<3>::Identity() * 0.01, gate3) ==
             UpdateStatus::Fused;
    f.update(dvl, Vector<3>(NAN, 0, 0), Covariance<3>::Identity() * 0.01);  // rejected path
  }
  const long during = testing::allocations() - before;
  EXPECT_EQ(during, 0);
  EXPECT_GT(fused, 3000);  // the steps really ran
}

TEST(NoAllocation, AugmentedUkfStepsDoNotAllocate) {
  Ukf<test::LinearCvNoiseInput> ukf;
  Ekf<test::LinearCvNoiseInput> ekf;
  const test::LinearMeas meas;
  const Covariance<3> R = Covariance<3>::Identity() * 0.1;
  ASSERT_TRUE(ukf.initialize(State<4>::Zero(), Covariance<4>::Identity()));
  ASSERT_TRUE(ekf.initialize(State<4>::Zero(), Covariance<4>::Identity()));
  const long before = testing::allocations();
  for (int k = 0; k < 1000; ++k) {
    ukf.predict(test::LinearCvNoiseInput{}, {}, 0.05);
    ekf.predict(test::LinearCvNoiseInput{}, {}, 0.05);
    ukf.update(meas, Vector<3>(0.1, 0.2, 0.0), R);
    ekf.update(meas, Vector<3>(0.1, 0.2, 0.0), R);
  }
  EXPECT_EQ(testing::allocations() - before, 0);
}

}  // namespace
}  // namespace kfloc::filter
