// The caches that let a rewind's second pass skip work (RotationCache, the process model's
// tables of exp(-dt / tau) and of the rotation derivatives, Belief::Saved) return exactly what
// a new computation would: the replay's output must not change by a bit because of them.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "kfloc/filter/ekf.hpp"
#include "kfloc/filter/ukf.hpp"
#include "kfloc/models/rotation_cache.hpp"
#include "kfloc/models/underwater_process.hpp"

namespace kfloc {
namespace {

using models::UnderwaterSensorErrorProcess;

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  static_assert(sizeof(a) == sizeof(b), "compare like with like");
  return std::memcmp(&a, &b, sizeof(a)) == 0;
}

// The lower triangles, bit for bit: the model's propagation forms that one only (the upper
// is left unspecified; the prediction reads the lower).
template <int N>
bool same_lower_bits(const filter::Covariance<N>& a, const filter::Covariance<N>& b) {
  for (int j = 0; j < N; ++j) {
    for (int i = j; i < N; ++i) {
      if (std::memcmp(&a(i, j), &b(i, j), sizeof(double)) != 0) return false;
    }
  }
  return true;
}

models::SensorErrors errors() {
  models::SensorErrors e;
  for (std::size_t i = 0; i < e.terms.size(); ++i) e.terms[i] = {0.02 + 0.01 * i, 0.5 + 0.1 * i};
  return e;
}

TEST(StepCaches, RotationCacheReturnsBodyToWorldBitForBitAfterItsSlotsWereReused) {
  models::RotationCache cache;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::vector<std::array<double, 3>> angles(500);
  for (auto& a : angles) a = {angle(rng), angle(rng), angle(rng)};
  for (int pass = 0; pass < 3; ++pass) {  // 500 attitudes in 64 slots: hits and evictions
    for (const auto& a : angles) {
      const Eigen::Matrix3d R = cache.of(a[0], a[1], a[2]);
      ASSERT_TRUE(same_bits(R, models::body_to_world(a[0], a[1], a[2])));
    }
  }
  models::Attitude u;
  u.set(0.1, -0.2, 0.3, cache.of(0.1, -0.2, 0.3));
  EXPECT_TRUE(same_bits(u.rotation(), models::body_to_world(0.1, -0.2, 0.3)));
  u.yaw = 0.4;  // a plain change of an angle is still noticed
  EXPECT_TRUE(same_bits(u.rotation(), models::body_to_world(0.1, -0.2, 0.4)));
}

TEST(StepCaches, TheDecayTableGivesTheStepsOfAFreshModel) {
  const UnderwaterSensorErrorProcess used(Eigen::Matrix3d::Identity() * 1e-4, false, errors());
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> us(1, 30000);
  std::vector<double> dts(300);
  for (double& dt : dts) dt = us(rng) * 1e-6;
  filter::State<11> x = filter::State<11>::Constant(0.3);
  models::Attitude u;
  for (int pass = 0; pass < 2; ++pass) {  // the second pass hits (or meets evicted slots)
    for (const double dt : dts) {
      const UnderwaterSensorErrorProcess fresh(Eigen::Matrix3d::Identity() * 1e-4, false,
                                               errors());
      ASSERT_TRUE(same_bits(used.f(x, u, dt), fresh.f(x, u, dt)));
      ASSERT_TRUE(same_bits(used.F(x, u, dt), fresh.F(x, u, dt)));
      ASSERT_TRUE(same_bits(used.Q(x, u, dt), fresh.Q(x, u, dt)));
    }
  }
}

// F P F' by the operations the model's propagation replaces, in the order that fixes the bits:
// Eigen's block products of the position rows with A = F's (p, v) block (and G = its (p, e)
// block at 14 states and more), then of the columns, then the error states' row and then
// column scaled by phi = F(i, i).
template <int N>
filter::Covariance<N> block_product_propagation(const filter::Covariance<N>& P,
                                                const filter::Jacobian<N, N>& F) {
  using models::uw::kBu, models::uw::kEr, models::uw::kN, models::uw::kU;
  const Eigen::Matrix3d A = F.template block<3, 3>(kN, kU);
  filter::Covariance<N> ref = P;
  if constexpr (N >= models::uw::kAttitudeErrorStateDim) {
    const Eigen::Matrix3d G = F.template block<3, 3>(kN, kEr);
    ref.template topRows<3>().noalias() +=
        A * P.template middleRows<3>(kU) + G * P.template middleRows<3>(kEr);
    ref.template leftCols<3>().noalias() += ref.template middleCols<3>(kU) * A.transpose() +
                                            ref.template middleCols<3>(kEr) * G.transpose();
  } else {
    ref.template topRows<3>().noalias() += A * P.template middleRows<3>(kU);
    ref.template leftCols<3>().noalias() += ref.template middleCols<3>(kU) * A.transpose();
  }
  for (int i = kBu; i < N; ++i) {
    ref.row(i) *= F(i, i);
    ref.col(i) *= F(i, i);
  }
  return ref;
}

// 14 states: the rotation derivatives are kept per attitude (500 attitudes in 64 slots, three
// passes: hits and evictions); f, F, Q and the covariance propagation of a used model are
// those of a fresh one, bit for bit. The propagation's lower triangle is also checked against
// the operations it replaces: Eigen's block products, then the error states' row and then
// column scaled by phi, term by term (the order that fixes the bits).
TEST(StepCaches, TheAttitudeTableGivesTheStepsOfAFreshModel) {
  using Process = models::UnderwaterAttitudeErrorProcess;
  constexpr int N = Process::N;
  models::SensorErrors e = errors();
  for (int i = 0; i < 3; ++i) e.attitude(i) = {0.003 + 0.001 * i, 1.0 + i};
  const Process used(Eigen::Matrix3d::Identity() * 1e-4, false, e);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::normal_distribution<double> normal;
  std::vector<models::Attitude> inputs(500);
  for (auto& u : inputs) {
    u.roll = angle(rng);
    u.pitch = 0.5 * angle(rng);
    u.yaw = angle(rng);
  }
  filter::State<N> x;
  for (int i = 0; i < N; ++i) x[i] = 0.3 * normal(rng);
  filter::Jacobian<N, N> B;
  for (int i = 0; i < N * N; ++i) B.data()[i] = normal(rng);
  const filter::Covariance<N> P = B * B.transpose() + filter::Covariance<N>::Identity();
  const double dt = 0.01;
  for (int pass = 0; pass < 3; ++pass) {
    for (const auto& u : inputs) {
      const Process fresh(Eigen::Matrix3d::Identity() * 1e-4, false, e);
      ASSERT_TRUE(same_bits(used.f(x, u, dt), fresh.f(x, u, dt)));
      const filter::Jacobian<N, N> F = used.F(x, u, dt);
      ASSERT_TRUE(same_bits(F, fresh.F(x, u, dt)));
      ASSERT_TRUE(same_bits(used.Q(x, u, dt), fresh.Q(x, u, dt)));
      filter::Covariance<N> a, b;
      used.propagate_covariance(x, P, u, dt, a);
      fresh.propagate_covariance(x, P, u, dt, b);
      ASSERT_TRUE(same_bits(a, b));
      if (pass > 0) continue;
      ASSERT_TRUE(same_lower_bits(a, block_product_propagation(P, F)));
    }
  }
}

// Without the attitude errors (6 and 11 states) the propagation's row pass is A (P's velocity
// rows) alone; it must give the bits of Eigen's block products too, for many attitudes, dt
// and covariances (the association of its sums is Eigen's, see add_position_rows).
template <class Process>
void expect_propagation_of_block_products(std::uint32_t seed) {
  constexpr int N = Process::N;
  const Process process(Eigen::Matrix3d::Identity() * 1e-4, false, errors());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::uniform_real_distribution<double> interval(1e-4, 0.1);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 200; ++k) {
    models::Attitude u;
    u.roll = angle(rng);
    u.pitch = 0.5 * angle(rng);
    u.yaw = angle(rng);
    const double dt = interval(rng);
    filter::State<N> x;
    for (int i = 0; i < N; ++i) x[i] = normal(rng);
    filter::Jacobian<N, N> B;
    for (int i = 0; i < N * N; ++i) B.data()[i] = normal(rng);
    const filter::Covariance<N> P = B * B.transpose() + filter::Covariance<N>::Identity();
    filter::Covariance<N> out;
    process.propagate_covariance(x, P, u, dt, out);
    ASSERT_TRUE(same_lower_bits(out, block_product_propagation(P, process.F(x, u, dt))))
        << N << " states, case " << k;
  }
}

TEST(StepCaches, ThePropagationGivesTheBitsOfTheBlockProductsAt6And11States) {
  expect_propagation_of_block_products<models::UnderwaterProcess>(11);
  expect_propagation_of_block_products<UnderwaterSensorErrorProcess>(12);
}

// 11 states: the belief's copies are Eigen's assignments; 14 (the deployed model): memcpy
// (filter/fixed_copy.hpp).
template <class Filter>
void saved_belief_round_trip(Filter f) {
  constexpr int N = Filter::N;
  const typename Filter::ProcessModel process(Eigen::Matrix3d::Identity() * 1e-4, false,
                                              errors());
  filter::Covariance<N> P0 = filter::Covariance<N>::Identity() * 0.04;
  ASSERT_TRUE(f.initialize(filter::State<N>::Constant(0.1), P0));
  models::Attitude u;
  u.yaw = 0.7;
  ASSERT_EQ(f.predict(process, u, 0.01), filter::PredictStatus::Ok);
  typename Filter::Saved s;
  f.save(s);
  Filter later = f;
  ASSERT_EQ(later.predict(process, u, 0.02), filter::PredictStatus::Ok);
  Filter copy = f;  // what the engine saved before: the whole filter
  ASSERT_EQ(copy.predict(process, u, 0.02), filter::PredictStatus::Ok);
  Filter restored = later;
  restored.restore(s);
  EXPECT_EQ(restored.revision(), f.revision());
  EXPECT_TRUE(same_bits(restored.state(), f.state()));
  EXPECT_TRUE(same_bits(restored.covariance(), f.covariance()));
  ASSERT_EQ(restored.predict(process, u, 0.02), filter::PredictStatus::Ok);
  EXPECT_TRUE(same_bits(restored.state(), copy.state()));
  EXPECT_TRUE(same_bits(restored.covariance(), copy.covariance()));
}

TEST(StepCaches, ASavedBeliefRestoresTheFilterBitForBit) {
  saved_belief_round_trip(filter::Ekf<UnderwaterSensorErrorProcess>());
  saved_belief_round_trip(filter::Ukf<UnderwaterSensorErrorProcess>(filter::UnscentedParams{0.5, 2.0, 0.0}));
  using models::UnderwaterAttitudeErrorProcess;
  saved_belief_round_trip(filter::Ekf<UnderwaterAttitudeErrorProcess>());
  saved_belief_round_trip(
      filter::Ukf<UnderwaterAttitudeErrorProcess>(filter::UnscentedParams{0.5, 2.0, 0.0}));
}

}  // namespace
}  // namespace kfloc
