// Each noise element on its own, with fixed seeds; tolerances from the sample size
// (stats.hpp: kZ = 5 standard errors).
#include <gtest/gtest.h>

#include <cmath>

#include "kfloc/sensors/bias.hpp"
#include "kfloc/sensors/correlated_noise.hpp"
#include "kfloc/sensors/dropout.hpp"
#include "kfloc/sensors/gaussian_noise.hpp"
#include "kfloc/sensors/noise_channel.hpp"
#include "kfloc/sensors/outliers.hpp"
#include "kfloc/sensors/quantize.hpp"
#include "kfloc/sensors/random.hpp"
#include "kfloc/sensors/unit_errors.hpp"
#include "stats.hpp"

using namespace kfloc::scenario;
using namespace kfloc::sensors;
using namespace kfloc::test;

TEST(Random, SeedsDependOnScenarioSeedAndName) {
  EXPECT_NE(derive_seed(1, "range1/gaussian"), derive_seed(1, "range2/gaussian"));
  EXPECT_NE(derive_seed(1, "range1/gaussian"), derive_seed(2, "range1/gaussian"));
  EXPECT_EQ(derive_seed(7, "dvl/jitter"), derive_seed(7, "dvl/jitter"));
}

TEST(Random, StandardNormalHasZeroMeanUnitVariance) {
  Rng rng(42);
  const std::size_t n = 200000;
  std::vector<double> x(n);
  for (auto& v : x) v = standard_normal(rng);
  EXPECT_NEAR(mean(x), 0.0, mean_tolerance(1.0, n));
  EXPECT_NEAR(variance(x), 1.0, variance_tolerance(1.0, n));
}

TEST(GaussianNoise, FullCovarianceIsReproduced) {
  Eigen::Matrix3d S;
  S << 0.04, 0.012, -0.006,  //
      0.012, 0.09, 0.018,    //
      -0.006, 0.018, 0.01;
  const GaussianNoise noise(S);
  EXPECT_TRUE((noise.factor() * noise.factor().transpose()).isApprox(S, 1e-12));
  Rng rng(3);
  const int n = 100000;
  Eigen::MatrixXd samples(n, 3);
  for (int k = 0; k < n; ++k) samples.row(k) = noise.sample(rng).transpose();
  const Eigen::MatrixXd C = covariance(samples);
  const Eigen::RowVectorXd m = samples.colwise().mean();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m[i], 0.0, mean_tolerance(std::sqrt(S(i, i)), n));
    for (int j = 0; j < 3; ++j) {
      // Var of the product of two zero-mean normals: S_ii S_jj + S_ij^2.
      const double se = std::sqrt((S(i, i) * S(j, j) + S(i, j) * S(i, j)) / n);
      EXPECT_NEAR(C(i, j), S(i, j), kZ * se) << i << "," << j;
    }
  }
}

TEST(GaussianNoise, SemiDefiniteCovarianceGivesPerfectlyCorrelatedChannels) {
  Eigen::Matrix2d S;
  S << 1.0, 1.0, 1.0, 1.0;
  const GaussianNoise noise(S);
  Rng rng(5);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd x = noise.sample(rng);
    EXPECT_NEAR(x[0], x[1], 1e-9);
  }
  EXPECT_THROW(GaussianNoise(-Eigen::Matrix2d::Identity()), std::invalid_argument);
}

TEST(CorrelatedNoise, HeldWithinAnEpochAndRedrawnEveryTGap) {
  const double sigma = 0.3, t_gap = 1.0;
  CorrelatedNoise c(Eigen::VectorXd::Constant(1, sigma), t_gap, 11);
  // Table 2.8: the term changes once t_s > t_update + t_gap.
  const double a = c.at(0.01)[0];
  EXPECT_EQ(c.at(0.5)[0], a);
  EXPECT_EQ(c.at(1.0)[0], a);
  const double b = c.at(1.0001)[0];
  EXPECT_NE(b, a);
  EXPECT_EQ(c.at(2.0)[0], b);

  // One value per epoch: variance sigma^2, consecutive epochs uncorrelated.
  const std::size_t epochs = 50000;
  std::vector<double> values;
  for (std::size_t k = 0; k < epochs; ++k) values.push_back(c.at(2.5 + static_cast<double>(k))[0]);
  EXPECT_NEAR(variance(values), sigma * sigma, variance_tolerance(sigma * sigma, epochs));
  double lag1 = 0.0;
  for (std::size_t k = 1; k < epochs; ++k) lag1 += values[k] * values[k - 1];
  lag1 /= static_cast<double>(epochs - 1) * sigma * sigma;
  EXPECT_NEAR(lag1, 0.0, kZ / std::sqrt(static_cast<double>(epochs)));
}

TEST(CorrelatedNoise, SkippedEpochsAreStillDrawn) {
  // A sensor slower than t_gap steps over epochs; two instances sampled at different
  // instants agree wherever they look at the same epoch (shared terms stay in step).
  CorrelatedNoise fast(Eigen::VectorXd::Ones(1), 0.1, 9);
  CorrelatedNoise slow(Eigen::VectorXd::Ones(1), 0.1, 9);
  for (int k = 1; k <= 1000; ++k) {
    const double f = fast.at(0.01 * k)[0];
    if (k % 37 == 0) {
      EXPECT_EQ(slow.at(0.01 * k)[0], f) << k;
    }
  }
}

TEST(CorrelatedNoise, SharedTermAcrossSensorsScalesOneDraw) {
  SensorParams a = default_params("range1"), b = default_params("range2"),
               c = default_params("range3");
  for (auto* p : {&a, &b, &c}) {
    p->period = 0.1;
    p->correlated.sigma = Eigen::VectorXd::Constant(1, 0.2);
    p->correlated.shared = true;
  }
  b.correlated.sigma[0] = 0.4;
  c.correlated.shared = false;  // its own term
  NoiseChannel na(a, 1), nb(b, 1), nc(c, 1);
  const Eigen::VectorXd clean = Eigen::VectorXd::Constant(1, 50.0);
  const std::size_t n = 20000;
  std::vector<double> xa, xc;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 1.5 * static_cast<double>(k) + 0.25;  // a new epoch every sample
    const double ca = na.apply(t, clean).correlated[0];
    EXPECT_DOUBLE_EQ(nb.apply(t, clean).correlated[0], 2.0 * ca);
    xa.push_back(ca);
    xc.push_back(nc.apply(t, clean).correlated[0]);
  }
  double cross = 0.0;
  for (std::size_t k = 0; k < n; ++k) cross += xa[k] * xc[k];
  cross /= static_cast<double>(n) * 0.04;
  EXPECT_NEAR(cross, 0.0, kZ / std::sqrt(static_cast<double>(n)));
}

TEST(Outliers, RateMatchesTheProbability) {
  OutlierParams p;
  p.probability = 0.02;
  p.distribution = "gaussian";
  p.scale = 3.0;
  Outliers outliers(p, 2, 17);
  const std::size_t n = 200000;
  std::size_t hits = 0;
  Eigen::VectorXd offset;
  std::vector<double> sizes;
  for (std::size_t k = 0; k < n; ++k) {
    if (outliers.draw(offset)) {
      ++hits;
      sizes.push_back(offset[0]);
    } else {
      EXPECT_TRUE(offset.isZero());
    }
  }
  const double rate = static_cast<double>(hits) / n;
  EXPECT_NEAR(rate, 0.02, rate_tolerance(0.02, n));  // binomial interval
  EXPECT_NEAR(variance(sizes), 9.0, variance_tolerance(9.0, sizes.size()));
}

TEST(Outliers, SizeDistributions) {
  const std::size_t n = 100000;
  Eigen::VectorXd offset;
  auto collect = [&](const OutlierParams& p) {
    OutlierParams always = p;
    always.probability = 1.0;
    Outliers o(always, 1, 23);
    std::vector<double> x;
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_TRUE(o.draw(offset));
      x.push_back(offset[0]);
    }
    return x;
  };
  OutlierParams multipath;
  multipath.distribution = "multipath";
  multipath.low = 0.5;
  multipath.scale = 2.0;
  const auto m = collect(multipath);
  for (double v : m) ASSERT_GE(v, 0.5);  // a longer path, never shorter
  EXPECT_NEAR(mean(m), 2.5, mean_tolerance(2.0, n));  // exponential: sigma = mean

  OutlierParams uniform;
  uniform.distribution = "uniform";
  uniform.low = -1.0;
  uniform.high = 3.0;
  const auto u = collect(uniform);
  for (double v : u) ASSERT_TRUE(v >= -1.0 && v <= 3.0);
  EXPECT_NEAR(mean(u), 1.0, mean_tolerance(4.0 / std::sqrt(12.0), n));

  OutlierParams lap;
  lap.distribution = "laplace";
  lap.scale = 0.5;
  const auto l = collect(lap);
  // Laplace(b): variance 2 b^2, fourth moment 24 b^4 -> se(var) = sqrt(20 / n) b^2.
  EXPECT_NEAR(mean(l), 0.0, mean_tolerance(std::sqrt(0.5), n));
  EXPECT_NEAR(variance(l), 0.5, kZ * std::sqrt(20.0 / n) * 0.25);
}

TEST(Quantize, OutputsAreMultiplesOfTheStepWithUniformError) {
  const double step = 0.1 * M_PI / 180.0;
  const std::size_t n = 100000;
  std::vector<double> error;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = -1.0 + 2.0 * static_cast<double>(k) / n + 1e-7 * k;
    const double q = quantize(x, step);
    EXPECT_NEAR(q / step, std::round(q / step), 1e-9);
    EXPECT_LE(std::fabs(q - x), step / 2 + 1e-12);
    error.push_back(q - x);
  }
  // The ramp crosses many steps: error ~ U(-step/2, step/2), variance step^2 / 12.
  EXPECT_NEAR(variance(error), step * step / 12.0, 0.02 * step * step / 12.0);
  EXPECT_EQ(quantize(0.123, 0.0), 0.123);
}

TEST(Bias, GaussMarkovIsStationaryWithTheDesignedVarianceAndCorrelation) {
  const double sigma = 0.5, tau = 10.0, dt = 1.0;
  Bias bias(Eigen::VectorXd::Constant(1, 0.25), Eigen::VectorXd::Constant(1, sigma), tau, 31);
  const std::size_t n = 200000;
  std::vector<double> b;
  for (std::size_t k = 0; k < n; ++k) b.push_back(bias.at(dt * k)[0] - 0.25);
  const double phi = std::exp(-dt / tau);
  // AR(1) samples: the variance estimate's error grows by (1 + phi^2) / (1 - phi^2).
  const double inflation = (1 + phi * phi) / (1 - phi * phi);
  EXPECT_NEAR(variance(b), sigma * sigma,
              kZ * sigma * sigma * std::sqrt(2.0 * inflation / static_cast<double>(n)));
  double lag1 = 0.0, var = 0.0;
  for (std::size_t k = 1; k < n; ++k) lag1 += b[k] * b[k - 1];
  for (double v : b) var += v * v;
  EXPECT_NEAR(lag1 / var, phi, kZ * std::sqrt((1 - phi * phi) / static_cast<double>(n)));
}

TEST(Bias, FirstSampleIsAlreadyStationary) {
  const std::size_t runs = 20000;
  std::vector<double> first;
  for (std::size_t r = 0; r < runs; ++r) {
    Bias bias(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 2.0), 100.0, r);
    first.push_back(bias.at(0.0)[0]);
  }
  EXPECT_NEAR(variance(first), 4.0, variance_tolerance(4.0, runs));
}

TEST(Dropout, RateMatchesTheProbability) {
  Dropout dropout(0.05, 8);
  const std::size_t n = 100000;
  std::size_t lost = 0;
  for (std::size_t k = 0; k < n; ++k) lost += dropout.drop() ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.05, rate_tolerance(0.05, n));
}

TEST(NoiseChannel, ScaleFactorBiasAndRelativeNoise) {
  SensorParams p = default_params("dvl");
  p.period = 0.2;
  p.scale_factor = 0.003;
  p.bias.constant = Eigen::Vector3d(0.002, -0.002, 0.001);
  NoiseChannel deterministic(p, 1);
  const Eigen::Vector3d clean(1.0, 0.1, -0.05);
  const NoiseDraw d = deterministic.apply(0.2, clean);
  EXPECT_TRUE(d.measured.isApprox(1.003 * clean + p.bias.constant, 1e-12));
  EXPECT_TRUE(d.error.isApprox(0.003 * clean + p.bias.constant, 1e-12));
  EXPECT_TRUE(d.bias.isApprox(p.bias.constant));

  // Gaussian part: sigma^2 = cov_ii + (k |clean|)^2.
  SensorParams r = default_params("range1");
  r.period = 0.1;
  r.noise_covariance = Eigen::MatrixXd::Constant(1, 1, 0.015 * 0.015);
  r.relative_sigma = 0.001;
  NoiseChannel noisy(r, 2);
  const Eigen::VectorXd range = Eigen::VectorXd::Constant(1, 100.0);
  const std::size_t n = 100000;
  std::vector<double> g;
  for (std::size_t k = 0; k < n; ++k) g.push_back(noisy.apply(0.1 * k, range).error[0]);
  const double var = 0.015 * 0.015 + 0.1 * 0.1;
  EXPECT_NEAR(variance(g), var, variance_tolerance(var, n));
}

TEST(NoiseChannel, AnglesAreWrappedAndTheirErrorsToo) {
  SensorParams p = default_params("ahrs");
  p.period = 0.01;
  p.bias.constant = Eigen::VectorXd::Zero(6);
  p.bias.constant[2] = 0.05;  // yaw bias across the +-pi seam
  NoiseChannel channel(p, 1);
  Eigen::VectorXd clean = Eigen::VectorXd::Zero(6);
  clean[2] = M_PI - 0.01;
  const NoiseDraw d = channel.apply(0.01, clean);
  EXPECT_NEAR(d.measured[2], -M_PI + 0.04, 1e-12);
  EXPECT_NEAR(d.error[2], 0.05, 1e-12);
}

TEST(NoiseChannel, SwitchingOneElementOffLeavesTheOthersDrawsUnchanged) {
  SensorParams with = default_params("depth");
  with.period = 0.02;
  with.noise_covariance = Eigen::MatrixXd::Constant(1, 1, 0.04);
  with.outliers.probability = 0.2;
  with.outliers.scale = 5.0;
  SensorParams without = with;
  without.outliers.probability = 0.0;
  NoiseChannel a(with, 4), b(without, 4);
  const Eigen::VectorXd clean = Eigen::VectorXd::Constant(1, 10.0);
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(a.apply(0.02 * k, clean).gaussian[0], b.apply(0.02 * k, clean).gaussian[0]);
  }
}

// The unit's constant bias and scale factor, drawn once per run (unit_errors.hpp).
namespace {
SensorParams drawn_dvl() {
  SensorParams p = default_params("dvl");
  p.period = 0.2;
  p.bias.constant = Eigen::Vector3d(0.001, 0.0, -0.002);
  p.bias.constant_sigma = Eigen::Vector3d(0.002, 0.004, 0.001);
  p.scale_factor = 0.001;
  p.scale_factor_sigma = 0.003;
  return p;
}
}  // namespace

TEST(UnitErrors, OverSeedsTheDrawsHaveTheConfiguredMeanAndSpread) {
  // K = 4000 fixed seeds (1..K): the sample mean must be within kZ = 5 standard errors,
  // 5 sigma / sqrt(K) = 0.079 sigma, of the configured mean, and the sample variance within
  // 5 sigma^2 sqrt(2 / (K - 1)) = 0.11 sigma^2 of sigma^2 (stats.hpp).
  const SensorParams p = drawn_dvl();
  const std::size_t k = 4000;
  std::vector<double> u, v, w, s;
  for (std::size_t seed = 1; seed <= k; ++seed) {
    const UnitErrors e = draw_unit_errors(p, seed);
    u.push_back(e.bias[0]);
    v.push_back(e.bias[1]);
    w.push_back(e.bias[2]);
    s.push_back(e.scale_factor);
  }
  EXPECT_NEAR(mean(u), 0.001, mean_tolerance(0.002, k));
  EXPECT_NEAR(variance(u), 0.002 * 0.002, variance_tolerance(0.002 * 0.002, k));
  EXPECT_NEAR(mean(v), 0.0, mean_tolerance(0.004, k));
  EXPECT_NEAR(variance(v), 0.004 * 0.004, variance_tolerance(0.004 * 0.004, k));
  EXPECT_NEAR(mean(s), 0.001, mean_tolerance(0.003, k));
  EXPECT_NEAR(variance(s), 0.003 * 0.003, variance_tolerance(0.003 * 0.003, k));
  EXPECT_NEAR(mean(w), -0.002, mean_tolerance(0.001, k));
  EXPECT_NEAR(variance(w), 0.001 * 0.001, variance_tolerance(0.001 * 0.001, k));
  // The channels and the scale factor are independent draws.
  Eigen::MatrixXd samples(k, 3);
  for (std::size_t i = 0; i < k; ++i) samples.row(i) << u[i], v[i], s[i];
  const Eigen::MatrixXd c = covariance(samples);
  EXPECT_NEAR(c(0, 1), 0.0, kZ * 0.002 * 0.004 / std::sqrt(double(k)));
  EXPECT_NEAR(c(0, 2), 0.0, kZ * 0.002 * 0.003 / std::sqrt(double(k)));
}

TEST(UnitErrors, OneSeedGivesOneUnitAndEverySampleCarriesIt) {
  const SensorParams p = drawn_dvl();
  const UnitErrors a = draw_unit_errors(p, 17), b = draw_unit_errors(p, 17);
  EXPECT_EQ(a.bias, b.bias);
  EXPECT_EQ(a.scale_factor, b.scale_factor);
  const UnitErrors other = draw_unit_errors(p, 18);
  EXPECT_NE(a.bias[0], other.bias[0]);
  EXPECT_NE(a.scale_factor, other.scale_factor);
  // Another sensor of the same kind is another unit.
  SensorParams second = p;
  second.name = "dvl2";
  EXPECT_NE(draw_unit_errors(second, 17).bias[0], a.bias[0]);

  // The noise channel applies the drawn unit to every sample, for the whole run.
  NoiseChannel channel(p, 17), again(p, 17);
  EXPECT_EQ(channel.unit().bias, a.bias);
  const Eigen::Vector3d clean(1.0, 0.1, -0.05);
  for (int i = 1; i <= 50; ++i) {
    const NoiseDraw d = channel.apply(0.2 * i, clean);
    EXPECT_EQ(d.bias, a.bias);
    EXPECT_TRUE(d.error.isApprox((a.scale_factor * clean + a.bias).eval(), 1e-12));
    EXPECT_EQ(d.measured, again.apply(0.2 * i, clean).measured);
  }
}

TEST(UnitErrors, SigmaZeroKeepsTheConstantsAndEveryOtherDrawExactly) {
  SensorParams fixed = drawn_dvl();
  fixed.bias.constant_sigma << 0.002, 0.0, 0.0;  // only u drawn: v and w keep their constants
  const UnitErrors partly = draw_unit_errors(fixed, 5);
  EXPECT_NE(partly.bias[0], fixed.bias.constant[0]);
  EXPECT_EQ(partly.bias[1], fixed.bias.constant[1]);
  EXPECT_EQ(partly.bias[2], fixed.bias.constant[2]);
  fixed.bias.constant_sigma.setZero();
  fixed.scale_factor_sigma = 0.0;
  const UnitErrors e = draw_unit_errors(fixed, 5);
  EXPECT_EQ(e.bias, fixed.bias.constant);
  EXPECT_EQ(e.scale_factor, fixed.scale_factor);
  EXPECT_FALSE(draws_unit_errors(fixed));
  EXPECT_TRUE(draws_unit_errors(drawn_dvl()));

  // With noise on, the white, correlated and bias streams are the same with and without
  // the draw: the unit has its own stream.
  SensorParams noisy = fixed;
  noisy.noise_covariance = Eigen::Matrix3d::Identity() * 1e-4;
  noisy.correlated.sigma = Eigen::Vector3d::Constant(0.01);
  noisy.bias.gauss_markov_sigma = Eigen::Vector3d::Constant(0.001);
  SensorParams drawn = noisy;
  drawn.bias.constant_sigma = Eigen::Vector3d::Constant(0.002);
  drawn.scale_factor_sigma = 0.003;
  NoiseChannel a(noisy, 9), b(drawn, 9);
  const Eigen::Vector3d clean(1.0, 0.1, -0.05);
  for (int i = 1; i <= 100; ++i) {
    const NoiseDraw da = a.apply(0.2 * i, clean), db = b.apply(0.2 * i, clean);
    EXPECT_EQ(da.gaussian, db.gaussian);
    EXPECT_EQ(da.correlated, db.correlated);
    // the same Gauss-Markov part (to rounding: each is the total minus its own constant)
    EXPECT_LT(((da.bias - fixed.bias.constant) - (db.bias - b.unit().bias)).cwiseAbs().maxCoeff(),
              1e-15);
  }
}
