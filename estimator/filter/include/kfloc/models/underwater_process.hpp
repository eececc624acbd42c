#pragma once
// Underwater vehicle process model (see docs/models.md, "Underwater").
//
// State x = [n, e, d, u, v, w]: position in the world NED frame (m) and velocity in the BODY
// frame (m/s). Input: attitude (roll, pitch, yaw in rad, from the AHRS) and optionally its
// covariance. Continuous model with the attitude held over the step:
//   p_dot = R_nb(att) v_b,   v_b_dot = a,   a ~ white noise, spectral density Sa (3x3, body
//   axes, (m/s^2)^2/Hz = m^2/s^3; full matrix allowed)
// Discrete (exact for constant R_nb over dt):
//   f(x) = [p + R v dt; v],   F = [I, R dt; 0, I]
//   Q = [R Sa R' dt^3/3, R Sa dt^2/2; Sa R' dt^2/2, Sa dt]
//       + (optional) [J Satt J' dt^2, 0; 0, 0],  J = d(R v)/d(roll,pitch,yaw)
// With a turn noise k (m/s^(1/2)), Sa is Sa + k^2 [w]x [w]x' = Sa + k^2 (|w|^2 I - w w'), w the
// AHRS's body rate (with k per body axis, Sa + K (|w|^2 I - w w') K, K = diag(k)): the body
// velocity of a vehicle that moves through the water along its own axes and is carried by a
// current c (constant in the world) changes as d(v_b)/dt = -w x (R' c), an acceleration that
// exists only while the vehicle turns, is perpendicular to w and scales with |w|
// (docs/models.md, "Process model").
// The last term carries the AHRS error (covariance Satt) through p <- p + R(att + e) v dt
// to first order; it grows with speed. It treats the attitude error as independent between
// steps, which understates a slowly varying AHRS bias; the default is therefore off.
//
// The sensor-error variant (N = 11) appends the time-correlated errors of the sensors as
// first-order Gauss-Markov states, x = [n, e, d, u, v, w, bu, bv, bw, bd, br]: the DVL error
// per body axis, the depth error and one range error common to every beacon (sound speed,
// clock). Each obeys b_dot = -b / tau + white noise with stationary standard deviation sigma:
//   b_k+1 = phi b_k,  phi = exp(-dt / tau),  Q_b = sigma^2 (1 - phi^2)   (exact)
// so the filter separates a slowly varying error from the vehicle's motion instead of
// treating every sample as independent.
//
// The attitude-error variant (N = 14) appends the AHRS's slowly varying attitude error
// e = [er, ep, ey] (measured minus true roll, pitch, yaw), three more Gauss-Markov states. The
// vehicle moves with its true attitude y - e, y the AHRS reading, so to first order in e
//   p_k+1 = p + (R - sum_i e_i D_i) v dt,   R = R_nb(y),  D_i = dR_nb/d(angle i) at y
// which couples e into the position through the velocity: a 1-degree heading error at 1 m/s
// is a 1.7 cm/s drift that a white attitude term cannot represent.
//
// The two-depth-error variant (N = 15) appends a second depth error bd2, so that a depth
// sensor with two errors of different time scales has a state for each: the depth is
// d + bd + bd2. A quartz sensor drifts over minutes (bd, tau 600 s) and has a term that holds
// for seconds (the driver's t_gap term, bd2, tau = t_gap / 2); one state cannot be both, and
// 250 samples of the fast term in a window are 250 samples of one error, not independent ones.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include <Eigen/Core>

#include "kfloc/filter/fixed_copy.hpp"
#include "kfloc/filter/model_base.hpp"
#include "kfloc/models/rotation.hpp"
#include "kfloc/models/rotation_cache.hpp"

namespace kfloc::models {

namespace uw {
// Indices into the underwater state.
enum Index : int {
  kN = 0, kE = 1, kD = 2, kU = 3, kV = 4, kW = 5,        // vehicle
  kBu = 6, kBv = 7, kBw = 8, kBd = 9, kBr = 10,          // sensor errors (N >= 11)
  kEr = 11, kEp = 12, kEy = 13,                          // attitude errors (N >= 14)
  kBd2 = 14,                                             // second depth error (N = 15)
};
inline constexpr int kStateDim = 6;
inline constexpr int kSensorErrorStateDim = 11;
inline constexpr int kAttitudeErrorStateDim = 14;
inline constexpr int kTwoDepthErrorStateDim = 15;
// The Gauss-Markov states of a model with N states: none, the five sensor errors, those and
// the three attitude errors, or all of these and a second depth error.
inline constexpr int error_terms(int n) { return n - kStateDim; }
}  // namespace uw

// A first-order Gauss-Markov error: stationary standard deviation sigma, correlation time tau.
struct GaussMarkov {
  double sigma = 0.0;
  double tau = 1.0;  // s
};

// The Gauss-Markov errors in state order: bu, bv, bw, bd, br (N >= 11), er, ep, ey (N >= 14),
// bd2 (N = 15).
struct SensorErrors {
  static constexpr int kMaxTerms = uw::error_terms(uw::kTwoDepthErrorStateDim);
  std::array<GaussMarkov, kMaxTerms> terms{};

  GaussMarkov& dvl(int axis) { return terms[static_cast<std::size_t>(axis)]; }
  GaussMarkov& depth() { return terms[3]; }
  GaussMarkov& range() { return terms[4]; }
  GaussMarkov& attitude(int axis) { return terms[static_cast<std::size_t>(5 + axis)]; }
  GaussMarkov& second_depth() { return terms[8]; }
  // The first `count` terms (those of the model's states) each have sigma > 0 and tau > 0
  // (a zero sigma would leave a state with no variance).
  bool valid(int count = 5) const {
    for (int i = 0; i < count; ++i) {
      const auto& t = terms[static_cast<std::size_t>(i)];
      if (!(t.sigma > 0.0 && t.tau > 0.0 && std::isfinite(t.sigma) && std::isfinite(t.tau))) {
        return false;
      }
    }
    return true;
  }
};

struct Attitude {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
  // Covariance of (roll, pitch, yaw) in rad^2; used only when the model inflates Q with it.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // Body angular rate (p, q, r) in rad/s from the AHRS; used only by the turn term of Q.
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();

  // Sets the angles together with their rotation R = body_to_world(roll, pitch, yaw), computed
  // elsewhere (a RotationCache): rotation() then returns it without the trigonometry.
  void set(double new_roll, double new_pitch, double new_yaw, const Eigen::Matrix3d& R) {
    roll = cached_[0] = new_roll;
    pitch = cached_[1] = new_pitch;
    yaw = cached_[2] = new_yaw;
    R_ = R;
  }

  // R_nb(roll, pitch, yaw), recomputed only when the angles changed since the last call: the
  // UKF evaluates f at 2N + 1 sigma points with the same input, and the trigonometry would
  // otherwise dominate its prediction. (The cache makes one Attitude object unsafe to share
  // between threads; copies are independent.)
  const Eigen::Matrix3d& rotation() const {
    if (roll != cached_[0] || pitch != cached_[1] || yaw != cached_[2]) {
      R_ = body_to_world(roll, pitch, yaw);
      cached_[0] = roll;
      cached_[1] = pitch;
      cached_[2] = yaw;
    }
    return R_;
  }


 private:
  mutable Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  mutable double cached_[3] = {0.0, 0.0, 0.0};  // R_ above is R_nb(0, 0, 0)
};

template <int N_>
class UnderwaterProcessT : public filter::ProcessModelBase<N_> {
  static_assert(N_ == uw::kStateDim || N_ == uw::kSensorErrorStateDim ||
                    N_ == uw::kAttitudeErrorStateDim || N_ == uw::kTwoDepthErrorStateDim,
                "the underwater state has 6 (vehicle), 11 (and sensor errors), 14 (and attitude "
                "errors) or 15 (and a second depth error) states");

 public:
  static constexpr int N = N_;
  static constexpr bool kHasSensorErrors = N_ >= uw::kSensorErrorStateDim;
  static constexpr bool kHasAttitudeErrors = N_ >= uw::kAttitudeErrorStateDim;
  static constexpr bool kHasSecondDepthError = N_ == uw::kTwoDepthErrorStateDim;
  // f is linear in x (the rotation comes from the input) except with the attitude errors,
  // whose first-order R(y - e) v multiplies states: the UKF predicts the others exactly
  // through F (filter/detail/linear_prediction.hpp), and these in closed form through F and
  // second_order() (filter/detail/quadratic_prediction.hpp).
  static constexpr bool kLinearInState = !kHasAttitudeErrors;
  static constexpr bool kQuadraticInState = kHasAttitudeErrors;
  static constexpr int kErrorTerms = uw::error_terms(N_);
  using Input = Attitude;
  using StateT = filter::State<N>;

  // accel_psd: Sa, body-frame spectral density of the acceleration (m^2/s^3). errors: the
  // Gauss-Markov terms of the N = 11, 14 or 15 state (ignored for N = 6).
  explicit UnderwaterProcessT(
      const Eigen::Matrix3d& accel_psd = Eigen::Matrix3d::Identity() * 0.01,
      bool use_attitude_covariance = false, const SensorErrors& errors = SensorErrors{},
      const Eigen::Vector3d& turn_noise = Eigen::Vector3d::Zero())
      : Sa_(accel_psd),
        use_attitude_covariance_(use_attitude_covariance),
        errors_(errors),
        turn_psd_(turn_noise * turn_noise.transpose()),
        turning_(!turn_noise.isZero()) {}

  const Eigen::Matrix3d& accel_psd() const { return Sa_; }
  // k k' of the turn term (m^2/s): Sa grows by K (|w|^2 I - w w') K = k k' .* (|w|^2 I - w w')
  // while the vehicle turns.
  const Eigen::Matrix3d& turn_psd() const { return turn_psd_; }
  // The acceleration spectral density of a step with the input's body rate w.
  Eigen::Matrix3d accel_psd(const Input& u) const {
    if (!turning_) return Sa_;
    const Eigen::Vector3d& w = u.rate;
    const Eigen::Matrix3d perpendicular =
        w.squaredNorm() * Eigen::Matrix3d::Identity() - w * w.transpose();
    return Sa_ + turn_psd_.cwiseProduct(perpendicular);
  }
  bool uses_attitude_covariance() const { return use_attitude_covariance_; }
  const SensorErrors& sensor_errors() const { return errors_; }

  StateT f(const StateT& x, const Input& u, double dt) const {
    StateT out = x;
    out.template head<3>() += true_rotation(x, u) * x.template segment<3>(uw::kU) * dt;
    if constexpr (kHasSensorErrors) {
      for (int i = 0; i < kErrorTerms; ++i) out[uw::kBu + i] *= decay(i, dt);
    }
    return out;
  }

  filter::Jacobian<N, N> F(const StateT& x, const Input& u, double dt) const {
    filter::Jacobian<N, N> J = filter::Jacobian<N, N>::Identity();
    J.template block<3, 3>(uw::kN, uw::kU) = true_rotation(x, u) * dt;
    if constexpr (kHasAttitudeErrors) {
      J.template block<3, 3>(uw::kN, uw::kEr) = attitude_coupling(x, u) * dt;
    }
    if constexpr (kHasSensorErrors) {
      for (int i = 0; i < kErrorTerms; ++i) J(uw::kBu + i, uw::kBu + i) = decay(i, dt);
    }
    return J;
  }

  // The second-order part of f: f(x + d) = f(x) + F(x) d + B(d, d) with
  // B(d, d) = [-dt sum_i d_ei D_i d_v; 0] (the position rows; the rest of f is linear), the
  // same for every x. For the UKF's closed-form prediction (N >= 14).
  Eigen::Vector3d second_order(const StateT& d, const Input& u, double dt) const {
    static_assert(kHasAttitudeErrors, "f is linear in the state without the attitude errors");
    const auto& D = rotation_derivatives(u);
    const Eigen::Vector3d dv = d.template segment<3>(uw::kU);
    return -dt * (d[uw::kEr] * (D[0] * dv) + d[uw::kEp] * (D[1] * dv) + d[uw::kEy] * (D[2] * dv));
  }

  // The lower triangle of out = F P F' (the filters' propagate_covariance contract; the upper
  // triangle is left unspecified), from the structure of
  // F = [I, A, 0, G; 0, I, 0, 0; 0, 0, D, 0; 0, 0, 0, D'], A = R dt (with the attitude errors:
  // (R - sum e_i D_i) dt), G = the attitude coupling dt (N >= 14 only), D = diag(phi): rows
  // p += A rows v (+ G rows e), then columns p += columns v A' (+ columns e G'), then rows and
  // columns of the error states scaled by phi (scaling commutes with the row and column
  // sums). O(N) 3 x 3 products instead of two dense N x N. The row pass's results in the
  // columns of the sensor errors are upper-triangle elements that the column pass does not
  // read, and the scaling of the upper triangle is not needed: both are skipped. Every
  // element of the lower triangle is computed as the full propagation computes it, so it has
  // the bits of the block products (StepCaches).
  void propagate_covariance(const StateT& x, const filter::Covariance<N>& P, const Input& u,
                            double dt, filter::Covariance<N>& out) const {
    const Eigen::Matrix3d A = scaled(true_rotation(x, u), dt);
    if constexpr (kHasAttitudeErrors) {
      const Eigen::Matrix3d G = scaled(attitude_coupling(x, u), dt);
      add_position_rows<true>(A, G, P, out);
      out.template leftCols<3>().noalias() += out.template middleCols<3>(uw::kU) * A.transpose() +
                                              out.template middleCols<3>(uw::kEr) * G.transpose();
    } else {
      add_position_rows<false>(A, A, P, out);
      out.template leftCols<3>().noalias() += out.template middleCols<3>(uw::kU) * A.transpose();
    }
    if constexpr (kHasSensorErrors) scale_error_rows_and_columns(dt, out);
  }

  filter::Covariance<N> Q(const StateT& x, const Input& u, double dt) const {
    const Eigen::Matrix3d& R = u.rotation();
    const double dt2 = dt * dt;
    const Eigen::Matrix3d Sa = accel_psd(u);
    filter::Covariance<N> q = filter::Covariance<N>::Zero();
    q.template block<3, 3>(uw::kN, uw::kN) = R * Sa * R.transpose() * (dt2 * dt / 3.0);
    q.template block<3, 3>(uw::kN, uw::kU) = R * Sa * (dt2 / 2.0);
    q.template block<3, 3>(uw::kU, uw::kN) = Sa * R.transpose() * (dt2 / 2.0);
    q.template block<3, 3>(uw::kU, uw::kU) = Sa * dt;
    if (use_attitude_covariance_) {
      const Eigen::Matrix3d J =
          rotate_jacobian(u.roll, u.pitch, u.yaw, x.template segment<3>(uw::kU));
      q.template block<3, 3>(uw::kN, uw::kN) += J * u.covariance * J.transpose() * dt2;
    }
    if constexpr (kHasSensorErrors) {
      for (int i = 0; i < kErrorTerms; ++i) {
        const double phi = decay(i, dt);
        const double sigma = errors_.terms[static_cast<std::size_t>(i)].sigma;
        q(uw::kBu + i, uw::kBu + i) = sigma * sigma * (1.0 - phi * phi);
      }
    }
    return q;
  }

 private:
  // M s, element by element. Eigen's assignment loop for `Matrix3d = M * s` was not inlined
  // at -O3 -march=native and reloaded its pointers after every store: 15 % of the 6-state EKF
  // step there in perf, more than the products that use it. The same products, so the same
  // bits.
  static Eigen::Matrix3d scaled(const Eigen::Matrix3d& M, double s) {
    Eigen::Matrix3d out;
    const double* m = M.data();
    double* o = out.data();
    for (int i = 0; i < 9; ++i) o[i] = m[i] * s;
    return out;
  }

  // out = P, then its position rows += A (P's velocity rows) [+ G (P's attitude-error rows)]
  // in the columns that the column pass reads (the vehicle's and the attitude errors'; not
  // the sensor errors', whose position rows are in the upper triangle): the rows pass of
  // propagate_covariance. Eigen's lazy products over the 3 x N row blocks
  // reload their pointers after every store, column after column (7.5 % of a log-order EKF
  // replay at 14 states in perf); here each column is two loads of three, three sums, three
  // stores. The sums are associated as Eigen's are (its rows 0 and 1 are one packet,
  // (a0 b0 + a1 b1) + a2 b2; row 2 is a reduction, a0 b0 + (a1 b1 + a2 b2); then the A term is
  // added to P before the G term), so that the -O2 build gives the bits of the block
  // products it replaces (StepCaches tests them at 6, 11 and 14 states).
  template <bool kWithG>
  static void add_position_rows(const Eigen::Matrix3d& A, const Eigen::Matrix3d& G,
                                const filter::Covariance<N>& P, filter::Covariance<N>& out) {
    filter::copy_fixed(out, P);
    const auto rows = [](const Eigen::Matrix3d& M, const double* v, double (&r)[3]) {
      r[0] = (M(0, 0) * v[0] + M(0, 1) * v[1]) + M(0, 2) * v[2];
      r[1] = (M(1, 0) * v[0] + M(1, 1) * v[1]) + M(1, 2) * v[2];
      r[2] = M(2, 0) * v[0] + (M(2, 1) * v[1] + M(2, 2) * v[2]);
    };
    const double* p = P.data();  // column-major: p[c * N + r] = P(r, c)
    double* o = out.data();
    const auto column = [&](int c) {
      double a[3];
      rows(A, p + c * N + uw::kU, a);
      double* oc = o + c * N;
      double r[3] = {oc[0] + a[0], oc[1] + a[1], oc[2] + a[2]};
      if constexpr (kWithG) {
        double g[3];
        rows(G, p + c * N + uw::kEr, g);
        for (int i = 0; i < 3; ++i) r[i] += g[i];
      } else {
        (void)G;
      }
      for (int i = 0; i < 3; ++i) oc[i] = r[i];
    };
    for (int c = 0; c < uw::kStateDim; ++c) column(c);
    if constexpr (kWithG) {
      for (int c = uw::kEr; c < uw::kEr + 3; ++c) column(c);
    }
  }

  // The lower triangle of out <- D out D for D = diag(1, ..., 1, phi_0, ..., phi_T-1) (the
  // error states, the last T of the state). It gives the bits of scaling, for i = 0, 1, ...:
  // row kBu + i by phi_i, then column kBu + i by phi_i. That order multiplies an element by
  // the phi of its lower index first, (x * p_min(r, c)) * p_max(r, c) = (x * p_c) * p_r below
  // the diagonal, which is what the loops below do, column by column through the raw array:
  // no row is read with a stride, and no store makes the compiler reload what it has read
  // (Eigen's row and column blocks did: 1.8x slower at 14 states at -O2). A factor of 1 is
  // exact, so the vehicle's rows take one phi.
  void scale_error_rows_and_columns(double dt, filter::Covariance<N>& out) const {
    static_assert(uw::kBu + kErrorTerms == N, "the error states are the last of the state");
    double p[N];
    for (int k = 0; k < uw::kBu; ++k) p[k] = 1.0;
    for (int i = 0; i < kErrorTerms; ++i) p[uw::kBu + i] = decay(i, dt);
    double* a = out.data();  // column-major: a[c * N + r] = out(r, c)
    for (int c = 0; c < uw::kBu; ++c) {
      for (int r = uw::kBu; r < N; ++r) a[c * N + r] *= p[r];
    }
    // Unrolled (as ldl_lower): the triangle's rows shorten column by column, and the loop's
    // index arithmetic was half of its instructions at 14 states.
#pragma GCC unroll 16
    for (int c = uw::kBu; c < N; ++c) {
      const double pc = p[c];
#pragma GCC unroll 16
      for (int r = c; r < N; ++r) a[c * N + r] = a[c * N + r] * pc * p[r];
    }
  }

  // The rotation the vehicle moved with: R_nb(y) at N < 14; R_nb(y) - sum_i e_i D_i, its
  // first-order expansion at the AHRS reading y, when the attitude errors e are states.
  Eigen::Matrix3d true_rotation(const StateT& x, const Input& u) const {
    if constexpr (kHasAttitudeErrors) {
      const auto& D = rotation_derivatives(u);
      return u.rotation() - x[uw::kEr] * D[0] - x[uw::kEp] * D[1] - x[uw::kEy] * D[2];
    } else {
      (void)x;
      return u.rotation();
    }
  }

  // d(p_dot)/d(e) = -[D_0 v, D_1 v, D_2 v] (N >= 14).
  Eigen::Matrix3d attitude_coupling(const StateT& x, const Input& u) const {
    const auto& D = rotation_derivatives(u);
    const Eigen::Vector3d v = x.template segment<3>(uw::kU);
    Eigen::Matrix3d G;
    for (int i = 0; i < 3; ++i) G.col(i) = -D[static_cast<std::size_t>(i)] * v;
    return G;
  }

  // dR_nb / d(roll), d(pitch), d(yaw) at the input's angles (N >= 14: every step and every
  // sigma point needs them), kept per attitude: a rewind takes the same AHRS samples again.
  // Kept here, not in Attitude, so that the engine's snapshots of the input stay small for
  // every model.
  const std::array<Eigen::Matrix3d, 3>& rotation_derivatives(const Input& u) const {
    return derivatives_.of(u.roll, u.pitch, u.yaw, [](double roll, double pitch, double yaw) {
      const RotationFactors r = rotation_factors(roll, pitch, yaw);
      return std::array<Eigen::Matrix3d, 3>{r.z * r.y * r.dx, r.z * r.dy * r.x, r.dz * r.y * r.x};
    });
  }

  // phi = exp(-dt / tau) per term, kept for the last distinct values of dt (a direct-mapped
  // table on the bits of dt, the slot used last looked at first): the UKF evaluates f at 2N + 1
  // sigma points with the same dt, F and Q need phi again, and a fusion engine's rewind
  // predicts again over the same intervals as before. A slot holds exp() of its own dt, so a
  // hit returns the value a new computation would. (As with Attitude::rotation(), the cache
  // makes one model object unsafe to share between threads.)
  double decay(int term, double dt) const {
    if (!(dt == decay_[decay_last_].dt)) decay_last_ = decay_slot(dt);
    return decay_[decay_last_].phi[static_cast<std::size_t>(term)];
  }

  std::size_t decay_slot(double dt) const {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &dt, sizeof bits);
    const auto i = static_cast<std::size_t>((bits * 0x9E3779B97F4A7C15ull) >> (64 - kDecayBits));
    DecaySlot& slot = decay_[i];
    if (!(slot.dt == dt)) {
      for (std::size_t k = 0; k < static_cast<std::size_t>(kErrorTerms); ++k) {
        slot.phi[k] = std::exp(-dt / errors_.terms[k].tau);
      }
      slot.dt = dt;
    }
    return i;
  }

  // 64 slots; the 0.5 s lag holds up to about 100 distinct intervals, and one whose slot
  // was taken is computed again (the same value): the size trades memory for hits only.
  static constexpr int kDecayBits = 6;
  struct DecaySlot {
    double dt = std::numeric_limits<double>::quiet_NaN();  // NaN == no dt: empty
    std::array<double, SensorErrors::kMaxTerms> phi{};
  };

  Eigen::Matrix3d Sa_;
  bool use_attitude_covariance_;
  SensorErrors errors_;
  Eigen::Matrix3d turn_psd_ = Eigen::Matrix3d::Zero();
  bool turning_ = false;
  mutable std::array<DecaySlot, std::size_t{1} << kDecayBits> decay_{};
  mutable std::size_t decay_last_ = 0;
  // The derivatives' table (15 KB) only where they are used.
  struct NoDerivatives {};
  mutable std::conditional_t<kHasAttitudeErrors, AttitudeTable<std::array<Eigen::Matrix3d, 3>>,
                             NoDerivatives>
      derivatives_;
};

// The vehicle alone; with its sensors' correlated errors; with the AHRS's attitude error; and
// with a second depth error.
using UnderwaterProcess = UnderwaterProcessT<uw::kStateDim>;
using UnderwaterSensorErrorProcess = UnderwaterProcessT<uw::kSensorErrorStateDim>;
using UnderwaterAttitudeErrorProcess = UnderwaterProcessT<uw::kAttitudeErrorStateDim>;
using UnderwaterTwoDepthErrorProcess = UnderwaterProcessT<uw::kTwoDepthErrorStateDim>;

}  // namespace kfloc::models
