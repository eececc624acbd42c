#pragma once
// Initialisation of the underwater position from >= 3 beacon ranges plus depth.
//
// Weighted least squares over p = (n, e, d):
//   minimise  sum_k (r_k - |p - b_k|)^2 / sigma_k^2  +  (z_d - p_d)^2 / sigma_d^2
// solved by Gauss-Newton: with g_k = (p - b_k)' / |p - b_k| (the range Jacobian) and
// g_d = (0, 0, 1),  A = sum w g' g,  b = sum w g' e,  p <- p + A^-1 b  until |step| < tol.
// The covariance of the solution is A^-1 at convergence (the usual Gauss-Newton estimate).
//
// Starting point: depth fixed at z_d, the horizontal position from the linear system obtained
// by differencing squared ranges against the first beacon,
//   2 (b_k - b_1)_h' p_h = r_1^2 - r_k^2 + |b_k|^2 - |b_1|^2 - 2 (b_k - b_1)_d z_d,
// or the beacons' centroid when that system is singular.
//
// Failures are statuses, not exceptions: too few ranges, non-finite or non-positive input,
// degenerate geometry (beacons horizontally collinear or coincident: with depth known the
// position is then ambiguous, mirrored about the beacons' line; or A singular), no
// convergence. Runs once at start-up; it may allocate (it takes a std::vector).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace kfloc::models {

struct BeaconRange {
  Eigen::Vector3d beacon = Eigen::Vector3d::Zero();  // NED position of the beacon (m)
  double range = 0.0;                                // measured slant range (m)
  double sigma = 0.1;                                // its standard deviation (m)
};

struct TrilaterationOptions {
  int max_iterations = 30;
  double tolerance = 1e-9;          // stop when the Gauss-Newton step is below this (m)
  double min_beacon_spread = 1e-3;  // smallest horizontal spread of the beacons (m)
  double min_rcond = 1e-12;         // smallest eigenvalue ratio of A accepted
};

enum class TrilaterationStatus { Ok, TooFewRanges, InvalidInput, DegenerateGeometry, NotConverged };

inline const char* to_string(TrilaterationStatus s) {
  switch (s) {
    case TrilaterationStatus::Ok: return "ok";
    case TrilaterationStatus::TooFewRanges: return "too_few_ranges";
    case TrilaterationStatus::InvalidInput: return "invalid_input";
    case TrilaterationStatus::DegenerateGeometry: return "degenerate_geometry";
    case TrilaterationStatus::NotConverged: return "not_converged";
  }
  return "unknown";
}

struct TrilaterationResult {
  TrilaterationStatus status = TrilaterationStatus::InvalidInput;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  int iterations = 0;
  double rms_normalized_residual = 0.0;  // sqrt(cost / number of measurements)
  bool ok() const { return status == TrilaterationStatus::Ok; }
};

inline TrilaterationResult trilaterate(const std::vector<BeaconRange>& ranges, double depth,
                                       double depth_sigma, const TrilaterationOptions& opt = {}) {
  TrilaterationResult res;
  if (ranges.size() < 3) {
    res.status = TrilaterationStatus::TooFewRanges;
    return res;
  }
  if (!std::isfinite(depth) || !(depth_sigma > 0.0) || !std::isfinite(depth_sigma)) return res;
  for (const auto& m : ranges) {
    if (!m.beacon.allFinite() || !std::isfinite(m.range) || m.range < 0.0 ||
        !(m.sigma > 0.0) || !std::isfinite(m.sigma)) {
      return res;
    }
  }

  // Horizontal spread of the beacons: collinear beacons leave a mirror ambiguity.
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& m : ranges) centroid += m.beacon.head<2>();
  centroid /= static_cast<double>(ranges.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& m : ranges) {
    const Eigen::Vector2d c = m.beacon.head<2>() - centroid;
    scatter += c * c.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> spread(scatter);
  const double min_spread = std::sqrt(std::max(0.0, spread.eigenvalues()[0]) /
                                      static_cast<double>(ranges.size()));
  if (min_spread < opt.min_beacon_spread) {
    res.status = TrilaterationStatus::DegenerateGeometry;
    return res;
  }

  // Linear start from differenced squared ranges (depth known).
  Eigen::Vector3d p(centroid.x(), centroid.y(), depth);
  {
    const Eigen::Vector3d& b1 = ranges[0].beacon;
    const double r1 = ranges[0].range;
    Eigen::Matrix2d AtA = Eigen::Matrix2d::Zero();
    Eigen::Vector2d Atb = Eigen::Vector2d::Zero();
    for (std::size_t k = 1; k < ranges.size(); ++k) {
      const Eigen::Vector3d& bk = ranges[k].beacon;
      const double rk = ranges[k].range;
      const Eigen::Vector2d a = 2.0 * (bk - b1).head<2>();
      const double rhs = r1 * r1 - rk * rk + bk.squaredNorm() - b1.squaredNorm() -
                         2.0 * (bk.z() - b1.z()) * depth;
      AtA += a * a.transpose();
      Atb += a * rhs;
    }
    const Eigen::LDLT<Eigen::Matrix2d> ldlt(AtA);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && std::abs(AtA.determinant()) > 1e-12) {
      const Eigen::Vector2d ph = ldlt.solve(Atb);
      if (ph.allFinite()) p.head<2>() = ph;
    }
  }

  const double wd = 1.0 / (depth_sigma * depth_sigma);
  Eigen::Matrix3d A;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    A.setZero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    double cost = 0.0;
    for (const auto& m : ranges) {
      const Eigen::Vector3d delta = p - m.beacon;
      const double rho = delta.norm();
      const double w = 1.0 / (m.sigma * m.sigma);
      const double e = m.range - rho;
      cost += w * e * e;
      if (rho < 1e-9) continue;  // at a beacon: no direction information from this range
      const Eigen::Vector3d g = delta / rho;
      A += w * g * g.transpose();
      b += w * g * e;
    }
    const double ed = depth - p.z();
    cost += wd * ed * ed;
    A(2, 2) += wd;
    b.z() += wd * ed;

    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
    const Eigen::Vector3d ev = eig.eigenvalues();
    if (!(ev[0] > opt.min_rcond * ev[2])) {
      res.status = TrilaterationStatus::DegenerateGeometry;
      return res;
    }
    const Eigen::Vector3d step = A.llt().solve(b);
    p += step;
    res.iterations = it;
    res.rms_normalized_residual =
        std::sqrt(cost / static_cast<double>(ranges.size() + 1));
    if (!p.allFinite()) return res;  // InvalidInput: should not happen with validated input
    if (step.norm() < opt.tolerance) {
      res.status = TrilaterationStatus::Ok;
      res.position = p;
      res.covariance = A.llt().solve(Eigen::Matrix3d::Identity());
      return res;
    }
  }
  res.status = TrilaterationStatus::NotConverged;
  res.position = p;
  return res;
}

}  // namespace kfloc::models
