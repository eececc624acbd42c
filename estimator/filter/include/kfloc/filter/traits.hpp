#pragma once
// Compile-time detection of a model's form (see model_base.hpp for the concepts).
//   has_noise_input_v<P>   P has non-additive process noise (static constexpr int W)
//   noise_dim_v<P>         W, or 0 for additive models
//   has_distance_v<Meas>   Meas has double distance(const State&) const (adaptive noise)
//   has_covariance_propagation_v<P>   P has propagate_covariance(x, P, u, dt, out),
//                                     out = F P F' from the structure of F (at least its
//                                     lower triangle: the prediction reads that one)
//   is_linear_in_state_v<P>   P declares static constexpr bool kLinearInState = true: f is
//                             linear in x (F may depend on the input), so the UKF predicts
//                             through F exactly (detail/linear_prediction.hpp)
//   is_quadratic_in_state_v<P>  P declares static constexpr bool kQuadraticInState = true and
//                             has second_order(d, u, dt): f(x + d) = f(x) + F(x) d + B(d, d)
//                             with B(d, d) (the returned leading rows; 0 below) independent
//                             of x, so the UKF predicts it in closed form
//                             (detail/quadratic_prediction.hpp)
#include <type_traits>
#include <utility>

#include "kfloc/filter/types.hpp"

namespace kfloc::filter {

template <class P, class = void>
struct has_noise_input : std::false_type {};
template <class P>
struct has_noise_input<P, std::void_t<decltype(P::W)>> : std::true_type {};
template <class P>
inline constexpr bool has_noise_input_v = has_noise_input<P>::value;

template <class P, bool = has_noise_input_v<P>>
struct noise_dim : std::integral_constant<int, 0> {};
template <class P>
struct noise_dim<P, true> : std::integral_constant<int, P::W> {};
template <class P>
inline constexpr int noise_dim_v = noise_dim<P>::value;

template <class Meas, class = void>
struct has_distance : std::false_type {};
template <class Meas>
struct has_distance<Meas, std::void_t<decltype(std::declval<const Meas&>().distance(
                              std::declval<const State<Meas::N>&>()))>> : std::true_type {};
template <class Meas>
inline constexpr bool has_distance_v = has_distance<Meas>::value;

template <class P, class = void>
struct has_covariance_propagation : std::false_type {};
template <class P>
struct has_covariance_propagation<
    P, std::void_t<decltype(std::declval<const P&>().propagate_covariance(
           std::declval<const State<P::N>&>(), std::declval<const Covariance<P::N>&>(),
           std::declval<const typename P::Input&>(),
           0.0, std::declval<Covariance<P::N>&>()))>> : std::true_type {};
template <class P>
inline constexpr bool has_covariance_propagation_v = has_covariance_propagation<P>::value;

template <class P, class = void>
struct is_linear_in_state : std::false_type {};
template <class P>
struct is_linear_in_state<P, std::void_t<decltype(P::kLinearInState)>>
    : std::bool_constant<P::kLinearInState> {};
template <class P>
inline constexpr bool is_linear_in_state_v = is_linear_in_state<P>::value;

template <class P, class = void>
struct is_quadratic_in_state : std::false_type {};
template <class P>
struct is_quadratic_in_state<P, std::void_t<decltype(P::kQuadraticInState)>>
    : std::bool_constant<P::kQuadraticInState> {};
template <class P>
inline constexpr bool is_quadratic_in_state_v = is_quadratic_in_state<P>::value;

// Whether any state component is an angle (a closed-form transform needs none: the circular
// mean and the wrapped residual are not linear in the points).
template <class P>
constexpr bool has_angle_component() {
  for (int i = 0; i < P::N; ++i) {
    if (P::is_angle(i)) return true;
  }
  return false;
}

// The distance a distance-adaptive noise policy uses: the model's distance(x), or 0.
template <class Meas>
double distance_of(const Meas& meas, const State<Meas::N>& x) {
  if constexpr (has_distance_v<Meas>) {
    return meas.distance(x);
  } else {
    (void)meas;
    (void)x;
    return 0.0;
  }
}

}  // namespace kfloc::filter
