#pragma once
// Models as types: the concepts a process model and a measurement model satisfy, and the bases
// that give them angle-aware defaults.
//
// PROCESS MODEL, additive noise (x_k+1 = f(x_k, u, dt) + q,  q ~ N(0, Q)):
//   static constexpr int N;                                         state dimension
//   using Input = <struct>;                                         control / exogenous input
//   State<N>       f(const State<N>& x, const Input& u, double dt) const;
//   Jacobian<N,N>  F(const State<N>& x, const Input& u, double dt) const;   // df/dx at x
//   Covariance<N>  Q(const State<N>& x, const Input& u, double dt) const;   // full matrix
//
// PROCESS MODEL, non-additive noise (x_k+1 = f(x_k, u, w, dt),  w ~ N(0, Qw)); the UKF then
// runs the augmented-state loop and the EKF uses F P F' + G Qw G':
//   static constexpr int N;  static constexpr int W;                noise dimension W
//   using Input = <struct>;
//   State<N>       f(const State<N>& x, const Input& u, const Noise<W>& w, double dt) const;
//   Jacobian<N,N>  F(const State<N>& x, const Input& u, double dt) const;   // df/dx at w = 0
//   Jacobian<N,W>  G(const State<N>& x, const Input& u, double dt) const;   // df/dw at w = 0
//   Covariance<W>  noise_covariance(const State<N>& x, const Input& u, double dt) const;
// The form is detected by traits.hpp (has_noise_input<P>: a static member W exists).
//
// Both forms also provide (ProcessModelBase gives them):
//   static constexpr bool is_angle(int i);                 component i is an angle (rad)
//   static State<N> residual(const State<N>& a, const State<N>& b);   a - b, angles wrapped
//   static State<N> normalize(State<N> x);                            angles wrapped
// The UKF forms the weighted mean of angle components as a circular mean
// atan2(sum w_i sin a_i, sum w_i cos a_i) and of the others as the usual weighted sum.
//
// MEASUREMENT MODEL (z = h(x) + r,  r ~ N(0, R)):
//   static constexpr int N;                                         state dimension it observes
//   static constexpr int M;                                         measurement dimension
//   Vector<M>      h(const State<N>& x) const;
//   Jacobian<M,N>  H(const State<N>& x) const;                      dh/dx at x
//   static constexpr bool is_angle(int i);  static Vector<M> residual(z, zhat);
//   static Vector<M> normalize(z);          (MeasurementModelBase gives them)
//   optional: double distance(const State<N>& x) const;  the distance (e.g. predicted range to
//             the beacon) that a distance-adaptive MeasurementNoise scales R with.
//
// Every function is const and allocation-free; models hold their parameters (beacon position,
// noise densities) as members, so a model is configured once and passed to every step.
#include "kfloc/filter/angles.hpp"
#include "kfloc/filter/types.hpp"

namespace kfloc::filter {

namespace detail {

// Angle-aware helpers over a compile-time list of angle indices.
template <int Dim, int... AngleIdx>
struct AngleComponents {
  static_assert(((AngleIdx >= 0 && AngleIdx < Dim) && ...), "angle index out of range");

  static constexpr bool is_angle(int i) { return ((i == AngleIdx) || ...); }

  static Vector<Dim> residual(const Vector<Dim>& a, const Vector<Dim>& b) {
    Vector<Dim> d = a - b;
    ((d[AngleIdx] = wrap_angle(d[AngleIdx])), ...);
    return d;
  }

  static Vector<Dim> normalize(Vector<Dim> x) {
    ((x[AngleIdx] = wrap_angle(x[AngleIdx])), ...);
    return x;
  }
};

}  // namespace detail

// Base of a process model with state dimension N_ whose components AngleIdx... are angles.
// Derive from it and add f, F and Q (or W, f with noise, F, G, noise_covariance).
template <int N_, int... AngleIdx>
struct ProcessModelBase : detail::AngleComponents<N_, AngleIdx...> {
  static constexpr int N = N_;
  using StateType = State<N_>;
  using CovarianceType = Covariance<N_>;
};

// Base of a measurement model of dimension M_ (over a state of dimension N_) whose components
// AngleIdx... are angles (e.g. a bearing).
template <int N_, int M_, int... AngleIdx>
struct MeasurementModelBase : detail::AngleComponents<M_, AngleIdx...> {
  static constexpr int N = N_;
  static constexpr int M = M_;
  using StateType = State<N_>;
  using MeasurementType = Vector<M_>;
};

}  // namespace kfloc::filter
