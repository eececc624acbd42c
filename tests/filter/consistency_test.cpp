// Statistical consistency on the underwater model: a seeded Monte Carlo whose truth follows the
// filter's own model (noise drawn from Q and R), so a correct filter must be consistent.
//
// NEES: at the final epoch, e' P^-1 e summed over R independent runs is chi-square(6 R) for a
// consistent filter; the test accepts its two-sided 99 % interval (quantiles from boost).
// NIS: the innovations of a consistent filter are white, so the NIS of all range updates summed
// is chi-square(count); same 99 % interval. The nonlinearity of the range makes this
// approximate for EKF and UKF, which the ranges >> position sigma here keep small.
#include <gtest/gtest.h>

#include <array>
#include <boost/math/distributions/chi_squared.hpp>

#include "kfloc/models/underwater.hpp"
#include "support.hpp"

namespace kfloc::filter {
namespace {

struct Interval {
  double lo, hi;
};

Interval chi_square_interval(double dof, double confidence) {
  const boost::math::chi_squared_distribution<double> chi2(dof);
  return {boost::math::quantile(chi2, 0.5 * (1.0 - confidence)),
          boost::math::quantile(chi2, 0.5 * (1.0 + confidence))};
}

struct ConsistencyResult {
  double nees_sum = 0.0;
  int runs = 0;
  double nis_sum = 0.0;
  int nis_count = 0;
};

template <class Filter>
ConsistencyResult run_monte_carlo(int runs, int steps, std::uint64_t seed) {
  using namespace models;
  test::Gaussian g(seed);
  const UnderwaterProcess process(Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal());
  const std::array<RangeToBeacon, 4> beacons = {
      RangeToBeacon({0, 0, 0}), RangeToBeacon({200, 0, 0}), RangeToBeacon({0, 200, 0}),
      RangeToBeacon({200, 200, 0})};
  const Dvl dvl;
  const Depth depth;
  const Covariance<1> Rr = Covariance<1>::Identity() * 0.01;  // Table 3.6: 0.1 m
  const Covariance<1> Rd = Covariance<1>::Identity() * 0.04;  // 0.2 m
  const Covariance<3> Rv = Covariance<3>::Identity() * 0.01;  // 0.1 m/s
  State<6> mean0;
  mean0 << 80, 120, 20, 1.0, 0.0, 0.0;
  const Covariance<6> P0 = Eigen::Matrix<double, 6, 1>(1, 1, 0.25, 0.04, 0.04, 0.04).asDiagonal();
  ConsistencyResult out;
  for (int r = 0; r < runs; ++r) {
    Filter f;
    State<6> truth = mean0 + g.sample<6>(P0);
    EXPECT_TRUE(f.initialize(mean0, P0));
    Attitude att;
    for (int k = 1; k <= steps; ++k) {
      const double dt = 0.01;
      att.yaw = 0.5 * std::sin(0.002 * k);
      att.pitch = 0.05 * std::sin(0.01 * k);
      truth = process.f(truth, att, dt) + g.sample<6>(process.Q(truth, att, dt));
      EXPECT_EQ(f.predict(process, att, dt), PredictStatus::Ok);
      if (k % 10 == 0) {
        const auto& b = beacons[(k / 10) % 4];
        const auto inn = f.innovate(b, b.h(truth) + g.sample<1>(Rr), Rr);
        out.nis_sum += inn.nis;
        ++out.nis_count;
        EXPECT_EQ(f.correct(inn), UpdateStatus::Fused);
      }
      if (k % 2 == 0) f.update(depth, depth.h(truth) + g.sample<1>(Rd), Rd);
      if (k % 20 == 0) f.update(dvl, dvl.h(truth) + g.sample<3>(Rv), Rv);
    }
    const State<6> e = truth - f.state();
    out.nees_sum += e.dot(f.covariance().llt().solve(e));
    ++out.runs;
  }
  return out;
}

template <class F>
class Consistency : public ::testing::Test {};
using Filters = ::testing::Types<Ekf<models::UnderwaterProcess>, Ukf<models::UnderwaterProcess>>;
TYPED_TEST_SUITE(Consistency, Filters);

TYPED_TEST(Consistency, NeesAndNisInsideTheirChiSquareIntervals) {
  const int runs = 50;
  const auto res = run_monte_carlo<TypeParam>(runs, 1000, 2024);
  const Interval nees = chi_square_interval(6.0 * runs, 0.99);
  EXPECT_GT(res.nees_sum, nees.lo) << "average NEES " << res.nees_sum / runs;
  EXPECT_LT(res.nees_sum, nees.hi) << "average NEES " << res.nees_sum / runs;
  const Interval nis = chi_square_interval(res.nis_count, 0.99);
  EXPECT_GT(res.nis_sum, nis.lo) << "average NIS " << res.nis_sum / res.nis_count;
  EXPECT_LT(res.nis_sum, nis.hi) << "average NIS " << res.nis_sum / res.nis_count;
}

}  // namespace
}  // namespace kfloc::filter
