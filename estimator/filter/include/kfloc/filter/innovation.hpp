#pragma once
// Step results and the innovation, which the filters expose BEFORE the correction so that an
// engine can gate, log and report it (PX4 EKF2 style aiding status: innovation, its variance,
// test ratio) and then decide whether to correct.
//
//   Innovation<N, M>   nu = z - h(x) (angle-aware), S = cov(nu), nis = nu' S^-1 nu,
//                      gate = chi-square threshold, test_ratio = nis / gate (<= 1 passes)
//   PredictStatus      Ok | RejectedInvalid (non-finite/negative dt, non-finite input or result)
//                      | NumericFailure (factorisation failed, covariance not PD)
//   UpdateStatus       Fused | RejectedGate | RejectedInvalid (non-finite z or R)
//                      | NumericFailure (S or the corrected P not PD) | RejectedStale (the
//                      innovation was computed against an older state than the filter's)
// On every status other than Ok / Fused the filter state and covariance are unchanged.
#include <cstdint>
#include <limits>

#include <Eigen/Cholesky>

#include "kfloc/filter/detail/checks.hpp"
#include "kfloc/filter/types.hpp"

namespace kfloc::filter {

enum class PredictStatus { Ok, RejectedInvalid, NumericFailure };
enum class UpdateStatus { Fused, RejectedGate, RejectedInvalid, NumericFailure, RejectedStale };
enum class InnovationStatus { Ok, RejectedInvalid, NumericFailure };
// The EKF's covariance correction: Joseph form (robust) or the standard form (cheaper; equal in
// exact arithmetic for the optimal gain).
enum class CovarianceUpdate { Joseph, Standard };

inline const char* to_string(PredictStatus s) {
  switch (s) {
    case PredictStatus::Ok: return "ok";
    case PredictStatus::RejectedInvalid: return "rejected_invalid";
    case PredictStatus::NumericFailure: return "numeric_failure";
  }
  return "unknown";
}

inline const char* to_string(UpdateStatus s) {
  switch (s) {
    case UpdateStatus::Fused: return "fused";
    case UpdateStatus::RejectedGate: return "rejected_gate";
    case UpdateStatus::RejectedInvalid: return "rejected_invalid";
    case UpdateStatus::NumericFailure: return "numeric_failure";
    case UpdateStatus::RejectedStale: return "rejected_stale";
  }
  return "unknown";
}

template <int N, int M>
struct Innovation {
  InnovationStatus status = InnovationStatus::RejectedInvalid;
  Vector<M> z = Vector<M>::Zero();      // the measurement
  Vector<M> zhat = Vector<M>::Zero();   // predicted measurement
  Vector<M> nu = Vector<M>::Zero();     // innovation z - zhat (angles wrapped)
  Covariance<M> S = Covariance<M>::Zero();  // innovation covariance
  double nis = 0.0;         // normalised innovation squared nu' S^-1 nu
  double gate = 0.0;        // chi-square threshold used
  double test_ratio = 0.0;  // nis / gate; passes when <= 1 (0 when the gate is disabled)

  bool valid() const { return status == InnovationStatus::Ok; }
  bool passes_gate() const { return valid() && nis <= gate; }

  // Filled by the filter for its correct(); not part of the reporting interface.
  Jacobian<N, M> cross_covariance = Jacobian<N, M>::Zero();  // P H' (EKF) or P_xz (UKF)
  Jacobian<M, N> H = Jacobian<M, N>::Zero();                 // EKF only (Joseph form)
  Covariance<M> R = Covariance<M>::Zero();                   // EKF only (Joseph form)
  Covariance<M> S_inverse = Covariance<M>::Zero();  // from the Cholesky factor of S
  std::uint64_t revision = 0;  // filter revision the innovation belongs to
};

namespace detail {

// Factorises S, inverts it, and fills nis / test_ratio; marks the innovation as a numeric
// failure when S is not finite or not positive definite.
template <int N, int M>
void finish_innovation(Innovation<N, M>& inn, double gate) {
  inn.gate = gate;
  if (!all_finite(inn.S) || !all_finite(inn.nu) || !all_finite(inn.cross_covariance)) {
    inn.status = InnovationStatus::NumericFailure;
    return;
  }
  symmetrize<M>(inn.S);
  // S^-1 = L^-T L^-1 from the Cholesky factor (the test that S is positive definite); M is 1
  // to 3, so the small inverse is cheaper than solving with the factor for every use.
  Covariance<M> L;
  if (!cholesky_lower<M>(inn.S, L)) {
    inn.status = InnovationStatus::NumericFailure;
    return;
  }
  Covariance<M> Linv = Covariance<M>::Zero();
  for (int j = 0; j < M; ++j) {
    Linv(j, j) = 1.0 / L(j, j);
    for (int i = j + 1; i < M; ++i) {
      double s = 0.0;
      for (int k = j; k < i; ++k) s -= L(i, k) * Linv(k, j);
      Linv(i, j) = s / L(i, i);
    }
  }
  inn.S_inverse.noalias() = Linv.transpose() * Linv;
  inn.nis = inn.nu.dot(inn.S_inverse * inn.nu);
  inn.test_ratio = gate == std::numeric_limits<double>::infinity() ? 0.0 : inn.nis / gate;
  inn.status = InnovationStatus::Ok;
}

template <int N, int M>
UpdateStatus to_update_status(const Innovation<N, M>& inn) {
  return inn.status == InnovationStatus::RejectedInvalid ? UpdateStatus::RejectedInvalid
                                                         : UpdateStatus::NumericFailure;
}

}  // namespace detail
}  // namespace kfloc::filter
