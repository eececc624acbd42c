// Ekf and Ukf: exactness against the linear Kalman filter, gating, input guards, recoverable
// numeric failures, stale innovations, snapshots, angle handling, long-run positive
// definiteness.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "kfloc/models/underwater.hpp"
#include "support.hpp"

namespace kfloc::filter {
namespace {

using test::Gaussian;
using test::LinearCv;
using test::LinearCvNoiseInput;
using test::LinearMeas;
using test::ReferenceKf;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Covariance<3> meas_cov() {
  Covariance<3> R;
  R << 0.4, 0.1, 0.0, 0.1, 0.3, -0.05, 0.0, -0.05, 0.2;  // full matrix, correlated
  return R;
}

State<4> x0() { return State<4>(1.0, -2.0, 0.5, 0.3); }
Covariance<4> P0() {
  Covariance<4> P = Covariance<4>::Identity() * 2.0;
  P(0, 2) = P(2, 0) = 0.3;
  return P;
}

// Runs a filter and the reference KF side by side on a seeded linear scenario and returns the
// largest absolute difference of state and covariance seen over all steps.
// discrete_q(dt) is the discrete process noise covariance the reference uses.
template <class Filter, class Process, class DiscreteQ>
double max_difference_to_kf(Filter& filter, const Process& process, DiscreteQ discrete_q) {
  Gaussian g(42);
  ReferenceKf kf{x0(), P0()};
  EXPECT_TRUE(filter.initialize(x0(), P0()));
  const LinearMeas meas;
  const Covariance<3> R = meas_cov();
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double dt = 0.05 + 0.05 * g.uniform();
    typename Process::Input u;
    u.accel = Eigen::Vector2d(g.normal(), g.normal());
    EXPECT_EQ(filter.predict(process, u, dt), PredictStatus::Ok);
    kf.predict(LinearCv::A(dt), LinearCv::A(dt) * kf.x + LinearCv::B(dt) * u.accel,
               discrete_q(dt));
    if (k % 2 == 0) {
      const Vector<3> z = meas.h(kf.x) + g.sample<3>(R) * 3.0;
      EXPECT_EQ(filter.update(meas, z, R), UpdateStatus::Fused);
      kf.update(meas.Hm, z, R);
    }
    worst = std::max(worst, (filter.state() - kf.x).cwiseAbs().maxCoeff());
    worst = std::max(worst, (filter.covariance() - kf.P).cwiseAbs().maxCoeff());
  }
  return worst;
}

Covariance<4> additive_q(double dt) { return LinearCv{}.Q(State<4>::Zero(), {}, dt); }
Covariance<4> input_q(double dt) {
  return LinearCv::B(dt) * LinearCvNoiseInput{}.Qw * LinearCv::B(dt).transpose();
}

TEST(LinearExactness, EkfEqualsKalmanFilter) {
  Ekf<LinearCv> ekf;
  EXPECT_LT(max_difference_to_kf(ekf, LinearCv{}, additive_q), 1e-9);
}

TEST(LinearExactness, EkfWithTheStandardCovarianceUpdateEqualsKalmanFilter) {
  Ekf<LinearCv> ekf(CovarianceUpdate::Standard);
  EXPECT_EQ(ekf.covariance_update(), CovarianceUpdate::Standard);
  EXPECT_LT(max_difference_to_kf(ekf, LinearCv{}, additive_q), 1e-9);
}

// Two filters of the underwater model driven through the same steps: a prediction over 0.01 s
// with attitude_at(k), a range to one of two beacons every step and the DVL every 20th, each
// measured from a's state with seeded noise; after_predict() looks at both after each
// prediction.
template <class FA, class PA, class FB, class PB, class AttitudeAt, class AfterPredict>
void side_by_side(FA& a, const PA& pa, FB& b, const PB& pb, int steps, std::uint64_t seed,
                  AttitudeAt attitude_at, AfterPredict after_predict) {
  using namespace models;
  constexpr int N = FA::N;
  const std::array<RangeToBeaconT<N>, 2> beacons = {RangeToBeaconT<N>({0, 0, 0}),
                                                    RangeToBeaconT<N>({100, 20, 5})};
  const DvlT<N> dvl;
  Gaussian g(seed);
  for (int k = 0; k < steps; ++k) {
    const Attitude att = attitude_at(k);
    EXPECT_EQ(a.predict(pa, att, 0.01), PredictStatus::Ok);
    EXPECT_EQ(b.predict(pb, att, 0.01), PredictStatus::Ok);
    after_predict();
    const auto& beacon = beacons[static_cast<std::size_t>(k % 2)];
    const Vector<1> z = beacon.h(a.state()) + Vector<1>(0.1 * g.normal());
    EXPECT_EQ(a.update(beacon, z, Covariance<1>(0.01)), UpdateStatus::Fused);
    EXPECT_EQ(b.update(beacon, z, Covariance<1>(0.01)), UpdateStatus::Fused);
    if (k % 20 == 0) {
      const Vector<3> v = dvl.h(a.state()) + Vector<3>(0.01, -0.01, 0.0);
      EXPECT_EQ(a.update(dvl, v, Covariance<3>::Identity() * 0.01), UpdateStatus::Fused);
      EXPECT_EQ(b.update(dvl, v, Covariance<3>::Identity() * 0.01), UpdateStatus::Fused);
    }
  }
}

// On a well-conditioned nonlinear problem (the deployed 11-state underwater model, ranges and
// DVL) the Joseph and the standard covariance update give the same filter to rounding.
TEST(CovarianceUpdate, JosephAndStandardAgreeOnAWellConditionedProblem) {
  using namespace models;
  SensorErrors errors;
  for (auto& t : errors.terms) t = {0.02, 0.5};
  const UnderwaterSensorErrorProcess process(Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal(),
                                             false, errors);
  Ekf<UnderwaterSensorErrorProcess> joseph(CovarianceUpdate::Joseph);
  Ekf<UnderwaterSensorErrorProcess> standard(CovarianceUpdate::Standard);
  State<11> x = State<11>::Zero();
  x.head<6>() << 30, 40, 10, 1.0, 0.1, 0.0;
  ASSERT_TRUE(joseph.initialize(x, Covariance<11>::Identity()));
  ASSERT_TRUE(standard.initialize(x, Covariance<11>::Identity()));
  const auto attitude_at = [](int k) {
    Attitude att;
    att.yaw = 0.3 * std::sin(k * 1e-3);
    return att;
  };
  side_by_side(joseph, process, standard, process, 2000, 3, attitude_at, [] {});
  EXPECT_LT((joseph.state() - standard.state()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((joseph.covariance() - standard.covariance()).cwiseAbs().maxCoeff(),
            1e-9 * joseph.covariance().cwiseAbs().maxCoeff());
}

// A A' + 1e-3 I for a standard normal A: symmetric positive definite.
template <int N>
Covariance<N> random_positive_definite(Gaussian& g) {
  Jacobian<N, N> A;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) A(i, j) = g.normal();
  }
  return A * A.transpose() + 1e-3 * Covariance<N>::Identity();
}

// The positive-definiteness test of every step is a hand-written Cholesky factorisation:
// it must give Eigen's factor and refuse what Eigen refuses.
template <int N>
void expect_cholesky_like_eigen(Gaussian& g) {
  for (int k = 0; k < 50; ++k) {
    Covariance<N> P = random_positive_definite<N>(g);
    Covariance<N> L;
    ASSERT_TRUE(detail::cholesky_lower<N>(P, L));
    const Covariance<N> Le = Eigen::LLT<Covariance<N>>(P).matrixL();
    EXPECT_LT((L - Le).cwiseAbs().maxCoeff(), 1e-10 * Le.cwiseAbs().maxCoeff()) << N;
    // An indefinite matrix (one negative eigenvalue) and a NaN are refused.
    const Eigen::SelfAdjointEigenSolver<Covariance<N>> eig(P);
    Vector<N> lambda = eig.eigenvalues();
    lambda[k % N] = -1e-6;
    const Covariance<N> indefinite =
        eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
    EXPECT_FALSE(detail::cholesky_lower<N>(indefinite, L)) << N;
    P(N - 1, N - 1) = kNaN;
    EXPECT_FALSE(detail::cholesky_lower<N>(P, L)) << N;
  }
}

TEST(PositiveDefiniteness, CholeskyMatchesEigenAndRefusesIndefinite) {
  Gaussian g(8);
  expect_cholesky_like_eigen<1>(g);
  expect_cholesky_like_eigen<3>(g);
  expect_cholesky_like_eigen<6>(g);
  expect_cholesky_like_eigen<11>(g);
}

// The filters' commits leave P's finiteness to the factorisation: every NaN or +-Inf of the
// lower triangle must fail it, on the diagonal too (a +Inf pivot is > 0), and in the last
// row and column, which enter only the last pivot.
template <int N>
void expect_non_finite_refused(Gaussian& g) {
  const Covariance<N> P = random_positive_definite<N>(g);
  Covariance<N> L;
  ASSERT_TRUE(detail::cholesky_lower<N>(P, L));
  ASSERT_TRUE(detail::positive_definite_lower<N>(P));
  for (int j = 0; j < N; ++j) {
    for (int i = j; i < N; ++i) {
      for (const double bad : {kNaN, kInf, -kInf}) {
        Covariance<N> B = P;
        B(i, j) = bad;
        EXPECT_FALSE(detail::cholesky_lower<N>(B, L)) << N << " (" << i << ", " << j << ") " << bad;
        EXPECT_FALSE(detail::positive_definite_lower<N>(B)) << N << " (" << i << ", " << j << ")";
      }
    }
  }
}

TEST(PositiveDefiniteness, TheFactorisationRefusesEveryNonFiniteElement) {
  Gaussian g(9);
  expect_non_finite_refused<1>(g);
  expect_non_finite_refused<3>(g);
  expect_non_finite_refused<6>(g);
  expect_non_finite_refused<14>(g);
}

TEST(LinearExactness, UkfEqualsKalmanFilterForSeveralScalings) {
  for (const UnscentedParams p : {UnscentedParams{1.0, 2.0, 0.0}, UnscentedParams{0.5, 2.0, 1.0},
                                  UnscentedParams{0.1, 2.0, 0.0}}) {
    Ukf<LinearCv> ukf(p);
    EXPECT_LT(max_difference_to_kf(ukf, LinearCv{}, additive_q), 1e-9) << "alpha " << p.alpha;
  }
}

TEST(LinearExactness, AugmentedUkfAndEkfWithNonAdditiveNoiseEqualKalmanFilter) {
  static_assert(has_noise_input_v<LinearCvNoiseInput> && !has_noise_input_v<LinearCv>);
  Ukf<LinearCvNoiseInput> ukf(UnscentedParams{0.5, 2.0, 0.0});
  static_assert(decltype(ukf)::NA == 6);
  EXPECT_LT(max_difference_to_kf(ukf, LinearCvNoiseInput{}, input_q), 1e-9);
  Ekf<LinearCvNoiseInput> ekf;
  EXPECT_LT(max_difference_to_kf(ekf, LinearCvNoiseInput{}, input_q), 1e-9);
}

// The UKF predicts a model that is linear in the state (the 11-state underwater model)
// through F, because the unscented transform of a linear map is exact; and one that is
// quadratic in the state (the 14-state model: R(y - e) v) through F and the closed form of its
// second-order term. The same model with that declaration hidden takes the sigma points: both
// must give the same belief to rounding, step after step, for several scalings, with ranges,
// DVL and the turn term, from a start whose attitude errors correlate with the velocity (so
// that the second-order term is not zero).
struct UnderwaterThroughSigmaPoints : models::UnderwaterSensorErrorProcess {
  using models::UnderwaterSensorErrorProcess::UnderwaterSensorErrorProcess;
  static constexpr bool kLinearInState = false;  // hides the model's own declaration
};
struct UnderwaterAttitudeThroughSigmaPoints : models::UnderwaterAttitudeErrorProcess {
  using models::UnderwaterAttitudeErrorProcess::UnderwaterAttitudeErrorProcess;
  static constexpr bool kQuadraticInState = false;  // hides the model's own declaration
};

// A positive-definite start with every pair of states correlated.
template <int N>
Covariance<N> correlated_start(Gaussian& g) {
  Jacobian<N, N> A;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) A(i, j) = 0.3 * g.normal();
  }
  return A * A.transpose() + Covariance<N>::Identity() * 0.05;
}

struct PathDifference {
  double state = 0.0;       // m (the largest absolute difference of any state)
  double covariance = 0.0;  // relative to the largest covariance entry
};

// Runs Ukf<Closed> and Ukf<Sigma> (the same model, the sigma-point path) side by side.
template <class Closed, class Sigma>
PathDifference closed_form_against_sigma_points(const UnscentedParams& p) {
  using namespace models;
  constexpr int N = Closed::N;
  SensorErrors errors;
  for (auto& t : errors.terms) t = {0.02, 0.5};
  const Eigen::Matrix3d Sa = Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal();
  const Closed closed(Sa, false, errors, Eigen::Vector3d::Constant(0.1));
  const Sigma sigma(Sa, false, errors, Eigen::Vector3d::Constant(0.1));
  Ukf<Closed> a(p);
  Ukf<Sigma> b(p);
  Gaussian g(4);
  State<N> x = State<N>::Zero();
  x.template head<6>() << 30, 40, 10, 1.0, 0.1, 0.0;
  const Covariance<N> P = correlated_start<N>(g);
  EXPECT_TRUE(a.initialize(x, P));
  EXPECT_TRUE(b.initialize(x, P));
  const auto attitude_at = [](int k) {
    Attitude att;
    att.yaw = 0.3 * std::sin(k * 1e-2);
    att.pitch = 0.1 * std::cos(k * 3e-2);
    att.rate = Eigen::Vector3d(0.0, 0.0, 0.3e-2 * std::cos(k * 1e-2));
    return att;
  };
  PathDifference worst;
  side_by_side(a, closed, b, sigma, 500, 4, attitude_at, [&] {
    worst.state = std::max(worst.state, (a.state() - b.state()).cwiseAbs().maxCoeff());
    worst.covariance =
        std::max(worst.covariance, ((a.covariance() - b.covariance()).cwiseAbs().maxCoeff()) /
                                       b.covariance().cwiseAbs().maxCoeff());
  });
  return worst;
}

// For three scalings: the two paths give the same belief to rounding (not a different
// estimate: the positions are tens of metres), and not the same bits.
template <class Closed, class Sigma>
void expect_same_belief_as_sigma_points() {
  for (const UnscentedParams& p : {UnscentedParams{1.0, 2.0, 0.0}, UnscentedParams{0.5, 2.0, 0.0},
                                   UnscentedParams{0.1, 2.0, 1.0}}) {
    const auto worst = closed_form_against_sigma_points<Closed, Sigma>(p);
    EXPECT_LT(worst.state, 1e-9) << "alpha " << p.alpha;
    EXPECT_LT(worst.covariance, 1e-9) << "alpha " << p.alpha;
    EXPECT_GT(worst.state, 0.0) << "the two paths are different arithmetic; identical bits "
                                   "would mean the test compares a path with itself";
  }
}

TEST(LinearExactness, UkfPredictionThroughFEqualsItsSigmaPoints) {
  using namespace models;
  static_assert(is_linear_in_state_v<UnderwaterSensorErrorProcess>);
  static_assert(!is_linear_in_state_v<UnderwaterThroughSigmaPoints>);
  static_assert(!is_linear_in_state_v<UnderwaterProcessT<14>>, "R(y - e) v multiplies states");
  static_assert(!is_linear_in_state_v<LinearCv>, "undeclared: sigma points");
  expect_same_belief_as_sigma_points<UnderwaterSensorErrorProcess, UnderwaterThroughSigmaPoints>();
}

TEST(QuadraticExactness, UkfClosedFormPredictionEqualsItsSigmaPoints) {
  using namespace models;
  static_assert(is_quadratic_in_state_v<UnderwaterAttitudeErrorProcess>);
  static_assert(is_quadratic_in_state_v<UnderwaterTwoDepthErrorProcess>);
  static_assert(!is_quadratic_in_state_v<UnderwaterAttitudeThroughSigmaPoints>);
  static_assert(!is_quadratic_in_state_v<UnderwaterSensorErrorProcess>, "linear: through F");
  expect_same_belief_as_sigma_points<UnderwaterAttitudeErrorProcess,
                                     UnderwaterAttitudeThroughSigmaPoints>();
}

// The closed form's second-order term is not negligible on that start: dropping it (F P F' + Q
// alone, the EKF's prediction) moves the mean and the position covariance far beyond the
// rounding the test above allows, so that test would see a missing or wrong term.
TEST(QuadraticExactness, TheSecondOrderTermIsWhatSeparatesTheUkfFromTheLinearisation) {
  using namespace models;
  SensorErrors errors;
  for (auto& t : errors.terms) t = {0.02, 0.5};
  const UnderwaterAttitudeErrorProcess process(Eigen::Matrix3d::Identity() * 0.01, false, errors);
  Gaussian g(4);
  State<14> x = State<14>::Zero();
  x.head<6>() << 30, 40, 10, 1.0, 0.1, 0.0;
  const Covariance<14> P = correlated_start<14>(g);
  Ukf<UnderwaterAttitudeErrorProcess> ukf(UnscentedParams{0.5, 2.0, 0.0});
  Ekf<UnderwaterAttitudeErrorProcess> ekf;
  ASSERT_TRUE(ukf.initialize(x, P));
  ASSERT_TRUE(ekf.initialize(x, P));
  Attitude att;
  att.yaw = 0.3;
  ASSERT_EQ(ukf.predict(process, att, 1.0), PredictStatus::Ok);
  ASSERT_EQ(ekf.predict(process, att, 1.0), PredictStatus::Ok);
  EXPECT_GT((ukf.state() - ekf.state()).head<3>().norm(), 1e-3);
  EXPECT_EQ((ukf.state() - ekf.state()).tail<11>().cwiseAbs().maxCoeff(), 0.0)
      << "the second-order term is in the position rows only";
  const Covariance<14> dP = ukf.covariance() - ekf.covariance();
  EXPECT_GT(dP.topLeftCorner(3, 3).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(dP.bottomRightCorner(11, 11).cwiseAbs().maxCoeff(), 1e-12);
}

template <class F>
class BothFilters : public ::testing::Test {};
using FilterTypes = ::testing::Types<Ekf<LinearCv>, Ukf<LinearCv>>;
TYPED_TEST_SUITE(BothFilters, FilterTypes);

TYPED_TEST(BothFilters, InnovationIsExposedBeforeCorrection) {
  TypeParam f;
  ASSERT_TRUE(f.initialize(x0(), P0()));
  const LinearMeas meas;
  const Vector<3> z(1.5, -2.0, 0.0);
  const ChiSquareGate<3> gate(0.99);
  const auto inn = f.innovate(meas, z, meas_cov(), gate);
  ASSERT_TRUE(inn.valid());
  EXPECT_TRUE(f.state() == x0());  // innovate() does not touch the belief
  const Covariance<3> S = meas.Hm * P0() * meas.Hm.transpose() + meas_cov();
  const Vector<3> nu = z - meas.Hm * x0();
  EXPECT_TRUE(inn.nu.isApprox(nu, 1e-12));
  EXPECT_TRUE(inn.S.isApprox(S, 1e-12));
  EXPECT_NEAR(inn.nis, nu.dot(S.inverse() * nu), 1e-12);
  EXPECT_DOUBLE_EQ(inn.gate, gate.threshold());
  EXPECT_NEAR(inn.test_ratio, inn.nis / gate.threshold(), 1e-15);
  EXPECT_EQ(f.correct(inn), UpdateStatus::Fused);
  // An innovation is bound to the belief it was computed from.
  EXPECT_EQ(f.correct(inn), UpdateStatus::RejectedStale);
}

TYPED_TEST(BothFilters, NonFiniteInputsAreRejectedAndNeverReachTheState) {
  TypeParam f;
  ASSERT_TRUE(f.initialize(x0(), P0()));
  const LinearMeas meas;
  const auto x_before = f.state();
  const auto P_before = f.covariance();
  const auto rev = f.revision();
  const Covariance<3> R = meas_cov();
  for (const double bad : {kNaN, kInf, -kInf}) {
    EXPECT_EQ(f.update(meas, Vector<3>(0.0, bad, 0.0), R), UpdateStatus::RejectedInvalid);
    Covariance<3> Rbad = R;
    Rbad(1, 2) = bad;
    EXPECT_EQ(f.update(meas, Vector<3>(0.0, 0.0, 0.0), Rbad), UpdateStatus::RejectedInvalid);
    LinearCv::Input u;
    u.accel = Eigen::Vector2d(bad, 0.0);
    EXPECT_EQ(f.predict(LinearCv{}, u, 0.1), PredictStatus::RejectedInvalid);
    EXPECT_EQ(f.predict(LinearCv{}, {}, bad), PredictStatus::RejectedInvalid);
  }
  EXPECT_EQ(f.predict(LinearCv{}, {}, -0.1), PredictStatus::RejectedInvalid);
  State<4> bad_x = x0();
  bad_x[2] = kNaN;
  EXPECT_FALSE(f.initialize(bad_x, P0()));
  EXPECT_FALSE(f.initialize(x0(), -P0()));
  EXPECT_TRUE(f.state() == x_before);
  EXPECT_TRUE(f.covariance() == P_before);
  EXPECT_EQ(f.revision(), rev);
}

// A model whose Q has one non-finite element: the predicted P has it too.
struct OneBadElementOfQ : LinearCv {
  int row = 0;
  int col = 0;
  double bad = 0.0;
  bool spoiled = true;  // false: LinearCv's Q
  Covariance<4> Q(const State<4>& x, const Input& u, double dt) const {
    Covariance<4> q = LinearCv::Q(x, u, dt);
    if (spoiled) q(row, col) = bad;
    return q;
  }
};

// A prediction's covariance is its candidate's lower triangle (detail/belief.hpp,
// commit_lower): a non-finite element there is refused as invalid, one above the diagonal is
// not read, and the prediction is that of the model's Q as it is below the diagonal.
template <class Filter>
void expect_non_finite_prediction_rejected() {
  Filter f;
  ASSERT_TRUE(f.initialize(x0(), P0()));
  const auto before = f;
  Filter clean = f;
  OneBadElementOfQ unspoiled;
  unspoiled.spoiled = false;
  ASSERT_EQ(clean.predict(unspoiled, {}, 0.1), PredictStatus::Ok);
  OneBadElementOfQ process;
  for (process.row = 0; process.row < 4; ++process.row) {
    for (process.col = 0; process.col < 4; ++process.col) {
      for (const double bad : {kNaN, kInf, -kInf}) {
        process.bad = bad;
        if (process.row >= process.col) {
          EXPECT_EQ(f.predict(process, {}, 0.1), PredictStatus::RejectedInvalid)
              << "(" << process.row << ", " << process.col << ") " << bad;
          continue;
        }
        Filter g = before;
        EXPECT_EQ(g.predict(process, {}, 0.1), PredictStatus::Ok)
            << "(" << process.row << ", " << process.col << ") " << bad;
        EXPECT_TRUE(g.state() == clean.state() && g.covariance() == clean.covariance())
            << "(" << process.row << ", " << process.col << ") " << bad;
      }
    }
  }
  EXPECT_TRUE(f.state() == before.state());
  EXPECT_TRUE(f.covariance() == before.covariance());
  EXPECT_EQ(f.revision(), before.revision());
}

TEST(NonFiniteInputs, APredictionWithANonFiniteCovarianceIsRejectedInvalid) {
  expect_non_finite_prediction_rejected<Ekf<OneBadElementOfQ>>();
  expect_non_finite_prediction_rejected<Ukf<OneBadElementOfQ>>();
}

// A Q whose upper triangle differs from its lower one: the predicted P is the lower
// triangle's, mirrored, so it is exactly symmetric and the same, bit for bit, as the
// prediction with the Q that has the lower triangle on both sides.
struct LopsidedQ : LinearCv {
  bool mirrored = false;
  Covariance<4> Q(const State<4>& x, const Input& u, double dt) const {
    Covariance<4> q = LinearCv::Q(x, u, dt);
    for (int j = 0; j < 4; ++j) {
      for (int i = j + 1; i < 4; ++i) {
        q(i, j) += 1e-3 * (1 + i + j);
        q(j, i) = mirrored ? q(i, j) : q(j, i) - 2e-3;
      }
    }
    return q;
  }
};

template <class Filter>
void expect_prediction_from_the_lower_triangle() {
  Filter f;
  ASSERT_TRUE(f.initialize(x0(), P0()));
  Filter g = f;
  LopsidedQ lopsided;
  LopsidedQ mirrored;
  mirrored.mirrored = true;
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(f.predict(lopsided, {}, 0.1), PredictStatus::Ok);
    ASSERT_EQ(g.predict(mirrored, {}, 0.1), PredictStatus::Ok);
    EXPECT_TRUE(f.covariance() == f.covariance().transpose()) << k;
    EXPECT_TRUE(f.covariance() == g.covariance()) << k;
    EXPECT_TRUE(f.state() == g.state()) << k;
  }
}

TEST(PredictionCommit, ThePredictedCovarianceIsTheLowerTriangleMirrored) {
  expect_prediction_from_the_lower_triangle<Ekf<LopsidedQ>>();
  expect_prediction_from_the_lower_triangle<Ukf<LopsidedQ>>();
}

// A model whose Q is so negative that the predicted covariance is indefinite.
struct BrokenQ : LinearCv {
  Covariance<4> Q(const State<4>&, const Input&, double) const {
    return -100.0 * Covariance<4>::Identity();
  }
};

TEST(NumericFailure, IndefiniteCovarianceIsReportedAndStateKept) {
  Ekf<BrokenQ> ekf;
  Ukf<BrokenQ> ukf;
  ASSERT_TRUE(ekf.initialize(x0(), P0()));
  ASSERT_TRUE(ukf.initialize(x0(), P0()));
  const Covariance<4> L_before = ukf.factor();
  EXPECT_EQ(ekf.predict(BrokenQ{}, {}, 0.1), PredictStatus::NumericFailure);
  EXPECT_EQ(ukf.predict(BrokenQ{}, {}, 0.1), PredictStatus::NumericFailure);
  EXPECT_TRUE(ekf.state() == x0() && ekf.covariance() == P0());
  EXPECT_TRUE(ukf.state() == x0() && ukf.covariance() == P0());
  EXPECT_TRUE(ukf.factor() == L_before);
}

// Indefinite in its last component only: the factorisation of the candidate fails at its last
// pivot, after it has written the columns before it.
struct BrokenLastQ : LinearCv {
  Covariance<4> Q(const State<4>&, const Input&, double) const {
    return Eigen::Vector4d(0.0, 0.0, 0.0, -100.0).asDiagonal();
  }
};

TEST(NumericFailure, UkfKeepsTheFactorOfTheBeliefItKept) {
  Ukf<BrokenLastQ> ukf;
  ASSERT_TRUE(ukf.initialize(x0(), P0()));
  const Covariance<4> L_before = ukf.factor();
  EXPECT_EQ(ukf.predict(BrokenLastQ{}, {}, 0.1), PredictStatus::NumericFailure);
  EXPECT_TRUE(ukf.state() == x0() && ukf.covariance() == P0());
  // The failed factorisation wrote into the kept factor; it is the kept P's again, bit for
  // bit, so the next sigma points are those of the belief the filter kept.
  EXPECT_TRUE(ukf.factor() == L_before);
  EXPECT_LT((ukf.factor() * ukf.factor().transpose() - P0()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(NumericFailure, UkfAugmentedCholeskyFailureIsRecoverable) {
  Ukf<LinearCvNoiseInput> ukf;
  ASSERT_TRUE(ukf.initialize(x0(), P0()));
  LinearCvNoiseInput broken;
  broken.Qw = -Covariance<2>::Identity();  // augmented covariance not PD: Cholesky fails
  EXPECT_EQ(ukf.predict(broken, {}, 0.1), PredictStatus::NumericFailure);
  EXPECT_TRUE(ukf.state() == x0() && ukf.covariance() == P0());
  // The filter is intact: a valid step afterwards works.
  EXPECT_EQ(ukf.predict(LinearCvNoiseInput{}, {}, 0.1), PredictStatus::Ok);
}

TYPED_TEST(BothFilters, IndefiniteInnovationCovarianceIsANumericFailure) {
  TypeParam f;
  ASSERT_TRUE(f.initialize(x0(), P0()));
  const LinearMeas meas;
  const auto inn = f.innovate(meas, Vector<3>(0, 0, 0), -100.0 * Covariance<3>::Identity());
  EXPECT_EQ(inn.status, InnovationStatus::NumericFailure);
  EXPECT_EQ(f.correct(inn), UpdateStatus::NumericFailure);
  EXPECT_TRUE(f.state() == x0() && f.covariance() == P0());
  EXPECT_EQ(f.update(meas, Vector<3>(1, -2, 0), meas_cov()), UpdateStatus::Fused);
}

TYPED_TEST(BothFilters, CopyIsASnapshotForRewindAndReplay) {
  TypeParam f;
  ASSERT_TRUE(f.initialize(x0(), P0()));
  const LinearMeas meas;
  const TypeParam snapshot = f;
  ASSERT_EQ(f.predict(LinearCv{}, {}, 0.1), PredictStatus::Ok);
  ASSERT_EQ(f.update(meas, Vector<3>(1, -2, 0), meas_cov()), UpdateStatus::Fused);
  const auto x_first = f.state();
  const auto P_first = f.covariance();
  f = snapshot;  // rewind
  EXPECT_TRUE(f.state() == x0());
  ASSERT_EQ(f.predict(LinearCv{}, {}, 0.1), PredictStatus::Ok);
  ASSERT_EQ(f.update(meas, Vector<3>(1, -2, 0), meas_cov()), UpdateStatus::Fused);
  EXPECT_TRUE(f.state() == x_first);  // replay is bit-identical
  EXPECT_TRUE(f.covariance() == P_first);
}

// Seeded run of the linear model: every 10th measurement is an outlier of 30 sigma on one
// component. With a 99.9 % gate a consistent measurement is rejected with probability 0.001:
// over the 450 good ones the expected number of false rejections is 0.45, and P(X >= 5) for
// Binomial(450, 0.001) is below 2e-4, so "at most 4" is a safe bound that still catches a
// gate that is too tight.
TYPED_TEST(BothFilters, GatingRejectsOutliersAndKeepsGoodData) {
  TypeParam f;
  Gaussian g(7);
  const LinearCv process;
  const LinearMeas meas;
  const Covariance<3> R = meas_cov();
  const ChiSquareGate<3> gate(0.999);
  State<4> truth = x0();
  ASSERT_TRUE(f.initialize(truth, P0() * 0.01));
  int outliers = 0, outliers_rejected = 0, good = 0, good_rejected = 0;
  for (int k = 0; k < 500; ++k) {
    const double dt = 0.1;
    truth = process.f(truth, {}, dt) + g.sample<4>(process.Q(truth, {}, dt));
    ASSERT_EQ(f.predict(process, {}, dt), PredictStatus::Ok);
    Vector<3> z = meas.h(truth) + g.sample<3>(R);
    const bool outlier = k % 10 == 5;
    if (outlier) z[k % 3] += (k % 20 < 10 ? 30.0 : -30.0) * std::sqrt(R(k % 3, k % 3));
    const UpdateStatus s = f.update(meas, z, R, gate);
    ASSERT_TRUE(s == UpdateStatus::Fused || s == UpdateStatus::RejectedGate);
    if (outlier) {
      ++outliers;
      outliers_rejected += s == UpdateStatus::RejectedGate;
    } else {
      ++good;
      good_rejected += s == UpdateStatus::RejectedGate;
    }
  }
  EXPECT_EQ(outliers_rejected, outliers);
  EXPECT_LE(good_rejected, 4) << "of " << good;
  EXPECT_LT((f.state() - truth).template head<2>().norm(), 1.0);
}

// The gate decides at its threshold, not near it: an innovation placed at 0.99 and at 1.01 of
// the chi-square quantile (along an arbitrary direction of the measurement space) is fused and
// rejected. A gate off by any factor outside (0.99, 1.01) fails one of the two.
TYPED_TEST(BothFilters, GateDecidesAtItsThreshold) {
  const LinearMeas meas;
  const ChiSquareGate<3> gate(0.99);
  const Covariance<3> S = meas.Hm * P0() * meas.Hm.transpose() + meas_cov();
  const Vector<3> d = Vector<3>(0.3, -1.0, 0.6).normalized();
  const double unit_nis = d.dot(S.inverse() * d);
  for (const double fraction : {0.99, 1.01}) {
    TypeParam f;
    ASSERT_TRUE(f.initialize(x0(), P0()));
    const Vector<3> z = meas.h(x0()) + d * std::sqrt(fraction * gate.threshold() / unit_nis);
    const auto inn = f.innovate(meas, z, meas_cov(), gate);
    ASSERT_TRUE(inn.valid());
    EXPECT_NEAR(inn.test_ratio, fraction, 1e-9);
    const bool inside = fraction < 1.0;
    EXPECT_EQ(inn.passes_gate(), inside) << fraction;
    EXPECT_EQ(gate.accepts(inn.nis), inside) << fraction;
    EXPECT_EQ(f.update(meas, z, meas_cov(), gate),
              inside ? UpdateStatus::Fused : UpdateStatus::RejectedGate) << fraction;
  }
}

// Good data is rejected at the designed rate 1 - p, bounded on both sides: innovations drawn
// from N(0, S) (state from N(x0, P0), noise from N(0, R)), n = 20000, p = 0.99, so the count
// of rejections is binomial with mean 200 and sd sqrt(n p (1 - p)) = 14.1; the bounds are
// 4.5 sd either side (a correct gate fails with probability < 1e-5). A gate loose by a factor
// of 2 rejects about 10 (chi2_3 beyond 22.7), one tight by 2 about 1600.
TYPED_TEST(BothFilters, GoodDataIsRejectedAtTheDesignedRate) {
  TypeParam f;
  ASSERT_TRUE(f.initialize(x0(), P0()));
  const LinearMeas meas;
  const ChiSquareGate<3> gate(0.99);
  Gaussian g(2024);
  constexpr int kDraws = 20000;
  int rejected = 0;
  for (int i = 0; i < kDraws; ++i) {
    const State<4> truth = x0() + g.sample<4>(P0());
    const Vector<3> z = meas.h(truth) + g.sample<3>(meas_cov());
    const auto inn = f.innovate(meas, z, meas_cov(), gate);
    ASSERT_TRUE(inn.valid());
    rejected += !inn.passes_gate();
  }
  const double mean = kDraws * 0.01, sd = std::sqrt(kDraws * 0.01 * 0.99);
  EXPECT_GE(rejected, mean - 4.5 * sd);
  EXPECT_LE(rejected, mean + 4.5 * sd);
}

TEST(Gate, QuantileComputedAtConfiguration) {
  EXPECT_NEAR(ChiSquareGate<1>(0.95).threshold(), 3.841458820694124, 1e-9);
  EXPECT_NEAR(ChiSquareGate<3>(0.99).threshold(), 11.344866730144373, 1e-9);
  EXPECT_EQ(ChiSquareGate<2>::disabled().threshold(), kInf);
  EXPECT_THROW(ChiSquareGate<2>(0.0), std::invalid_argument);
  EXPECT_THROW(ChiSquareGate<2>(1.5), std::invalid_argument);
  EXPECT_THROW(ChiSquareGate<2>{kNaN}, std::invalid_argument);
}

// wrap_angle's shortcut for an angle already in (-pi, pi] gives the bits of the remainder it
// skips, at the edges of the range (pi, -pi, their neighbours, -0), and everywhere else the
// remainder path still runs (-pi goes to +pi, NaN stays NaN).
TEST(Angles, WrapShortcutGivesTheBitsOfTheRemainder) {
  const auto by_remainder = [](double a) {
    const double r = std::remainder(a, 2.0 * kPi);
    return r <= -kPi ? r + 2.0 * kPi : r;
  };
  const auto bits = [](double a) {
    std::uint64_t b;
    std::memcpy(&b, &a, sizeof b);
    return b;
  };
  std::vector<double> angles{0.0, -0.0, kPi, -kPi, 2.0 * kPi, -2.0 * kPi, 3.0 * kPi, 1e300,
                             -1e300, std::numeric_limits<double>::denorm_min()};
  for (double edge : {kPi, -kPi}) {
    double up = edge, down = edge;
    for (int k = 0; k < 4; ++k) {
      up = std::nextafter(up, kInf);
      down = std::nextafter(down, -kInf);
      angles.push_back(up);
      angles.push_back(down);
    }
  }
  for (int k = -4000; k <= 4000; ++k) angles.push_back(k * 1e-3 + 1e-7 * (k % 7));
  for (double a : angles) EXPECT_EQ(bits(wrap_angle(a)), bits(by_remainder(a))) << a;
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_TRUE(std::isnan(wrap_angle(kNaN)));
}

template <class F>
class AngleFilters : public ::testing::Test {};
using AngleFilterTypes = ::testing::Types<Ekf<test::Heading>, Ukf<test::Heading>>;
TYPED_TEST_SUITE(AngleFilters, AngleFilterTypes);

TYPED_TEST(AngleFilters, UpdateAcrossThePiCut) {
  TypeParam f;
  Covariance<2> P = Covariance<2>::Identity() * 0.01;
  ASSERT_TRUE(f.initialize(State<2>(kPi - 0.05, 0.0), P));
  const test::Compass compass;
  const Covariance<1> R = Covariance<1>::Identity() * 0.01;
  const auto inn = f.innovate(compass, Vector<1>(-kPi + 0.05), R);
  ASSERT_TRUE(inn.valid());
  EXPECT_NEAR(inn.nu[0], 0.1, 1e-9);  // the short way round
  ASSERT_EQ(f.correct(inn), UpdateStatus::Fused);
  // Equal weights: the estimate lands on the cut, +-pi.
  EXPECT_NEAR(std::abs(f.state()[0]), kPi, 1e-6);
  EXPECT_LE(std::abs(f.state()[0]), kPi);
}

TYPED_TEST(AngleFilters, PredictionWrapsAndKeepsSpread) {
  TypeParam f;
  Covariance<2> P;
  P << 0.04, 0.0, 0.0, 0.01;  // sigma points straddle the cut
  ASSERT_TRUE(f.initialize(State<2>(kPi - 0.02, 1.0), P));
  ASSERT_EQ(f.predict(test::Heading{}, {}, 0.1), PredictStatus::Ok);
  EXPECT_NEAR(f.state()[0], -kPi + 0.08, 1e-3);  // pi + 0.08 wrapped, not pulled towards 0
  // A linear-Gaussian spread of ~0.2 rad is barely shrunk by the circular mean.
  EXPECT_NEAR(f.covariance()(0, 0), 0.04 + 0.01 * 0.01 + 1e-5, 2e-3);
}

// Long seeded underwater run with ranges, depth and DVL: the covariance stays exactly
// symmetric and positive definite at every step, and bounded.
template <class F>
class UnderwaterFilters : public ::testing::Test {};
using UnderwaterTypes =
    ::testing::Types<Ekf<models::UnderwaterProcess>, Ukf<models::UnderwaterProcess>>;
TYPED_TEST_SUITE(UnderwaterFilters, UnderwaterTypes);

TYPED_TEST(UnderwaterFilters, CovarianceStaysSymmetricPositiveDefinite) {
  using namespace models;
  TypeParam f;
  Gaussian g(11);
  const UnderwaterProcess process(Eigen::Vector3d(0.02, 0.02, 0.005).asDiagonal(), true);
  const std::array<RangeToBeacon, 4> beacons = {
      RangeToBeacon({0, 0, 0}), RangeToBeacon({100, 0, 0}), RangeToBeacon({0, 100, 0}),
      RangeToBeacon({100, 100, 0})};
  const Dvl dvl;
  const Depth depth;
  State<6> truth;
  truth << 30, 40, 10, 1.0, 0.1, 0.0;
  Covariance<6> P0u = Covariance<6>::Identity();
  ASSERT_TRUE(f.initialize(truth, P0u));
  Attitude att;
  att.covariance = Eigen::Matrix3d::Identity() * std::pow(0.1 * kPi / 180.0, 2);
  const auto R1 = Covariance<1>::Identity() * 0.01;
  const auto Rd = Covariance<1>::Identity() * 0.04;
  const Covariance<3> Rv = Covariance<3>::Identity() * 0.01;
  for (int k = 0; k < 20000; ++k) {
    const double dt = 0.01;
    att.yaw = wrap_angle(0.2 * std::sin(k * 1e-3) + k * 2e-4);
    truth = process.f(truth, att, dt) + g.sample<6>(process.Q(truth, att, dt));
    ASSERT_EQ(f.predict(process, att, dt), PredictStatus::Ok) << k;
    if (k % 10 == 0) {
      const auto& b = beacons[(k / 10) % 4];
      ASSERT_EQ(f.update(b, b.h(truth) + Vector<1>(0.1 * g.normal()), R1), UpdateStatus::Fused);
    }
    if (k % 2 == 0) {
      ASSERT_EQ(f.update(depth, depth.h(truth) + Vector<1>(0.2 * g.normal()), Rd),
                UpdateStatus::Fused);
    }
    if (k % 20 == 0) {
      ASSERT_EQ(f.update(dvl, dvl.h(truth) + g.sample<3>(Rv), Rv), UpdateStatus::Fused);
    }
    const Covariance<6>& P = f.covariance();
    ASSERT_TRUE(P == P.transpose()) << k;
    ASSERT_EQ(Eigen::LLT<Covariance<6>>(P).info(), Eigen::Success) << k;
  }
  const Eigen::SelfAdjointEigenSolver<Covariance<6>> eig(f.covariance());
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_LT(eig.eigenvalues().maxCoeff(), 1.0);  // bounded: it converged, not diverged
  EXPECT_LT((f.state() - truth).template head<3>().norm(), 1.0);
}

}  // namespace
}  // namespace kfloc::filter
