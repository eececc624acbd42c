#pragma once
// The Gaussian belief (x, P) that Ekf and Ukf share, with the guarded commit that keeps it
// finite and symmetric positive definite: a candidate that fails the checks is refused and the
// previous belief stays.
#include <cstdint>
#include <type_traits>

#include "kfloc/filter/detail/checks.hpp"
#include "kfloc/filter/detail/lower_triangle.hpp"
#include "kfloc/filter/fixed_copy.hpp"
#include "kfloc/filter/types.hpp"

namespace kfloc::filter::detail {

// KeepFactor: whether the belief keeps the Cholesky factor of P (the UKF draws its sigma points
// from it; the EKF does not need it, and a smaller filter is a cheaper snapshot).
template <class Process, bool KeepFactor>
class Belief {
 public:
  static constexpr int N = Process::N;
  using StateType = State<N>;
  using CovarianceType = Covariance<N>;

 protected:
  struct NoFactor {};
  static auto initial_factor() {
    if constexpr (KeepFactor) {
      return CovarianceType(CovarianceType::Identity());
    } else {
      return NoFactor{};
    }
  }

 public:
  // Sets the belief; refuses (returns false, unchanged) a non-finite x0 or a P0 that is not
  // symmetric positive definite.
  bool initialize(const StateType& x0, const CovarianceType& P0) {
    if (!all_finite(x0) || !all_finite(P0) || !P0.isApprox(P0.transpose(), 1e-9)) return false;
    CovarianceType P = P0;
    return commit(x0, P);
  }

  const StateType& state() const { return x_; }
  const CovarianceType& covariance() const { return P_; }
  // The lower Cholesky factor L of covariance() = L L', computed by the positive-definiteness
  // check of the step that set it: the UKF draws its next sigma points from it instead of
  // factorising again.
  const CovarianceType& factor() const {
    static_assert(KeepFactor, "this filter does not keep the factor of P");
    return L_;
  }
  // What the steps change: x, P, the factor and the revision. An engine that rewinds saves
  // this rather than the whole filter, whose options (and, in the UKF, the transforms'
  // weights) are fixed at construction: a smaller snapshot is a cheaper one, and one is saved
  // after every step.
  struct Saved {
    StateType x = StateType::Zero();
    CovarianceType P = CovarianceType::Identity();
    std::uint64_t revision = 0;
    std::conditional_t<KeepFactor, CovarianceType, NoFactor> L = initial_factor();
  };
  void save(Saved& s) const {
    s.x = x_;
    copy_fixed(s.P, P_);
    s.revision = revision_;
    if constexpr (KeepFactor) copy_fixed(s.L, L_);
  }
  void restore(const Saved& s) {
    x_ = s.x;
    copy_fixed(P_, s.P);
    revision_ = s.revision;
    if constexpr (KeepFactor) copy_fixed(L_, s.L);
  }

  // Incremented by every change of the belief. Innovations record it so that correct() refuses
  // one computed before the last change. (A copy keeps the number: do not apply an innovation
  // of one copy to another.)
  std::uint64_t revision() const { return revision_; }

 protected:
  // Accepts (x, P) when finite and P (symmetrised) is positive definite. P is the caller's
  // candidate, symmetrised in place (not copied: a step's candidate is a local it discards).
  // P's finiteness is part of the positive-definiteness test (ldl_lower): symmetrising puts a
  // NaN or Inf of either triangle into the lower one, which the test reads.
  bool commit(const StateType& x, CovarianceType& P) {
    symmetrize<N>(P);
    return accept(x, P);
  }

  // As commit, for a candidate formed in its lower triangle (every prediction, and the EKF's
  // update): that triangle is the covariance, the upper one is not read (and is set from the
  // lower), as LAPACK's uplo = 'L' routines read one triangle of a symmetric matrix. The step
  // may then skip the upper triangle's work (UnderwaterProcessT::propagate_covariance, the
  // EKF's outer products), and the symmetrisation's arithmetic is not paid. A NaN or Inf of
  // the lower triangle is found by the factorisation, as in commit.
  bool commit_lower(const StateType& x, CovarianceType& P) {
    mirror_lower<N>(P);
    return accept(x, P);
  }

 private:
  // Keeps (x, P) when x is finite and the symmetric P passes the factorisation's test.
  bool accept(const StateType& x, const CovarianceType& P) {
    if (!all_finite(x)) return false;
    if (!positive_definite(P)) return false;
    x_ = Process::normalize(x);
    copy_fixed(P_, P);
    ++revision_;
    return true;
  }

 protected:
  // The factorisation is the positive-definiteness (and finiteness) test of a symmetric P;
  // the filter that keeps the factor takes it (the candidate is then committed), the other
  // pays only for the pivots (the same test, without the square roots). The factor is written
  // in place; a candidate that fails leaves it partly written, so the kept P's factor is
  // computed again (the same function of the same P: the same bits). Failures are rare, and
  // the copy of a factor that passes would be paid on every step.
  bool positive_definite(const CovarianceType& P) {
    if constexpr (KeepFactor) {
      if (cholesky_lower<N>(P, L_)) return true;
      restore_factor();
      return false;
    } else {
      return positive_definite_lower<N>(P);
    }
  }

  // L_ <- the factor of the kept P_ (which passed this factorisation when it was committed).
  void restore_factor() {
    if constexpr (KeepFactor) {
      const bool kept_was_positive_definite = cholesky_lower<N>(P_, L_);
      (void)kept_was_positive_definite;
    }
  }

  StateType x_ = StateType::Zero();
  CovarianceType P_ = CovarianceType::Identity();
  std::uint64_t revision_ = 0;
  std::conditional_t<KeepFactor, CovarianceType, NoFactor> L_ = initial_factor();
};

}  // namespace kfloc::filter::detail
