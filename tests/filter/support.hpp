#pragma once
// Test models and helpers: linear models with a textbook Kalman filter as reference, an
// angle model, numeric differentiation, seeded Gaussian sampling.
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "kfloc/filter/filter.hpp"

namespace kfloc::filter::test {

// Linear constant-velocity model in the plane, x = [px, py, vx, vy], with an acceleration
// input and additive white-acceleration noise (full Q).
struct LinearCv : ProcessModelBase<4> {
  struct Input {
    Eigen::Vector2d accel = Eigen::Vector2d::Zero();
  };
  double q = 0.5;  // acceleration spectral density

  static Jacobian<4, 4> A(double dt) {
    Jacobian<4, 4> a = Jacobian<4, 4>::Identity();
    a(0, 2) = dt;
    a(1, 3) = dt;
    return a;
  }
  static Jacobian<4, 2> B(double dt) {
    Jacobian<4, 2> b;
    b << 0.5 * dt * dt, 0, 0, 0.5 * dt * dt, dt, 0, 0, dt;
    return b;
  }
  State<4> f(const State<4>& x, const Input& u, double dt) const { return A(dt) * x + B(dt) * u.accel; }
  Jacobian<4, 4> F(const State<4>&, const Input&, double dt) const { return A(dt); }
  Covariance<4> Q(const State<4>&, const Input&, double dt) const {
    return B(dt) * (q / dt) * B(dt).transpose() + 1e-4 * Covariance<4>::Identity() * dt;
  }
};

// The same dynamics with the noise entering through f: x' = A x + B (u + w), w ~ N(0, Qw).
struct LinearCvNoiseInput : ProcessModelBase<4> {
  static constexpr int W = 2;
  using Input = LinearCv::Input;
  Covariance<2> Qw = (Covariance<2>() << 0.3, 0.1, 0.1, 0.2).finished();

  State<4> f(const State<4>& x, const Input& u, const Noise<2>& w, double dt) const {
    return LinearCv::A(dt) * x + LinearCv::B(dt) * (u.accel + w);
  }
  Jacobian<4, 4> F(const State<4>&, const Input&, double dt) const { return LinearCv::A(dt); }
  Jacobian<4, 2> G(const State<4>&, const Input&, double dt) const { return LinearCv::B(dt); }
  Covariance<2> noise_covariance(const State<4>&, const Input&, double) const { return Qw; }
};

// Linear measurement of position plus a velocity combination (M = 3).
struct LinearMeas : MeasurementModelBase<4, 3> {
  Jacobian<3, 4> Hm = (Jacobian<3, 4>() << 1, 0, 0, 0, 0, 1, 0, 0, 0.5, 0, 1, -1).finished();
  Vector<3> h(const State<4>& x) const { return Hm * x; }
  Jacobian<3, 4> H(const State<4>&) const { return Hm; }
};

// Textbook Kalman filter, explicit inverse and all: the reference the filters must match.
struct ReferenceKf {
  State<4> x;
  Covariance<4> P;
  void predict(const Jacobian<4, 4>& A, const State<4>& x_pred, const Covariance<4>& Qd) {
    x = x_pred;
    P = A * P * A.transpose() + Qd;
  }
  void update(const Jacobian<3, 4>& H, const Vector<3>& z, const Covariance<3>& R) {
    const Covariance<3> S = H * P * H.transpose() + R;
    const Jacobian<4, 3> K = P * H.transpose() * S.inverse();
    x = x + K * (z - H * x);
    P = (Covariance<4>::Identity() - K * H) * P;
  }
};

// Heading random walk with an angle component: x = [theta, omega].
struct Heading : ProcessModelBase<2, 0> {
  struct Input {};
  State<2> f(const State<2>& x, const Input&, double dt) const {
    return State<2>(x[0] + x[1] * dt, x[1]);
  }
  Jacobian<2, 2> F(const State<2>&, const Input&, double dt) const {
    return (Jacobian<2, 2>() << 1, dt, 0, 1).finished();
  }
  Covariance<2> Q(const State<2>&, const Input&, double dt) const {
    return (Covariance<2>() << 1e-4 * dt, 0, 0, 1e-3 * dt).finished();
  }
};

// Direct measurement of the heading (an angle measurement).
struct Compass : MeasurementModelBase<2, 1, 0> {
  Vector<1> h(const State<2>& x) const { return Vector<1>(x[0]); }
  Jacobian<1, 2> H(const State<2>&) const { return Jacobian<1, 2>(1.0, 0.0); }
};

// Central-difference Jacobian of fn at x.
template <int Rows, int Cols, class Fn>
Jacobian<Rows, Cols> numeric_jacobian(Fn&& fn, const Vector<Cols>& x, double step = 1e-6) {
  Jacobian<Rows, Cols> J;
  for (int i = 0; i < Cols; ++i) {
    Vector<Cols> xp = x, xm = x;
    xp[i] += step;
    xm[i] -= step;
    J.col(i) = (fn(xp) - fn(xm)) / (2.0 * step);
  }
  return J;
}

// Seeded N(mean, cov) sampler.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  template <int N>
  Vector<N> sample(const Covariance<N>& cov) {
    const Eigen::LLT<Covariance<N>> llt(cov);
    Vector<N> n;
    for (int i = 0; i < N; ++i) n[i] = normal_(rng_);
    return llt.matrixL() * n;
  }
  double normal() { return normal_(rng_); }
  double uniform() { return uniform_(rng_); }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

// Analytic against numeric Jacobian: central differences with step 1e-6 on functions of
// magnitude <= 100 are exact to about 1e-8, far below any modelling mistake (a wrong sign
// or factor is O(0.01..1)).
template <class A, class B>
void expect_close(const A& analytic, const B& numeric, double tol = 1e-6) {
  EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), tol) << "analytic\n"
                                                             << analytic << "\nnumeric\n"
                                                             << numeric;
}

}  // namespace kfloc::filter::test
