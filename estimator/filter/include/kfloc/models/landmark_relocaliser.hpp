#pragma once
// Relocalisation of the indoor robot from one LRF scan against the landmark map
// (docs/models.md, "Loss of track and relocalisation"). Used when the track is lost and at
// start-up without an initial pose (global localisation).
//
// Hypotheses from PAIRS of observations. An observation k (range r_k, bearing b_k) is the
// point p_k = r_k [cos b_k, sin b_k] in the robot frame. Two observations i, j that are
// landmarks a, b fix the pose:
//   theta = atan2(L_b - L_a) - atan2(p_j - p_i),   t = (L_a + L_b) / 2 - R(theta) (p_i + p_j) / 2
// - ids known (both >= 0 and in the map): one hypothesis per observation pair;
// - ids unknown (-1): every landmark pair whose separation |L_a - L_b| matches |p_i - p_j|
//   within the pair tolerance, in both orders (a RANSAC over landmark pairs, enumerated in a
//   fixed order rather than sampled: the same scan gives the same answer live and in replay).
//   The landmark pairs are sorted by separation once, at construction, so the candidates of an
//   observation pair are a binary search and a contiguous run.
// Observation pairs are tried best first: long baseline against short ranges (the pose error
// from one pair grows with the ranges' noise over the baseline); pairs closer than
// min_baseline give no hypothesis.
//
// Score: the number of observations a hypothesis EXPLAINS: observation k, put into the world
// at the hypothesis, lies within inlier_distance + inlier_slope r_k of a landmark (its own for
// a known id, the nearest one not yet taken for an unknown id; each landmark explains one
// observation at most). A hypothesis that puts the robot outside the landmarks' bounding box
// (grown by 2 m) is discarded. (No line-of-sight check: the estimator knows the landmarks,
// not the walls.)
//
// The best kTop distinct hypotheses (distinct: further apart than distinct_distance or
// distinct_angle) are refined by Gauss-Newton on their inliers (range-bearing h, H and R of
// the filter's noise policy, indoor_landmark.hpp) and scored again. Accepted when the best has
// at least min_inliers inliers, at least min_inlier_fraction of the usable observations, and
// `margin` more than every distinct other hypothesis (an ambiguous scan is not used: the next
// scan, from a moved robot, is tried instead). Its covariance is the Gauss-Newton
// information's inverse times covariance_inflation (the quality of the fit: few or far
// landmarks give a wide P) plus a floor diag(min_position_sigma^2, .., min_heading_sigma^2),
// so the filter re-initialised with it accepts the next scans.
//
// Cost per scan, bounded whatever the scan holds: at most kMaxObservations observations are
// used, at most max_hypotheses hypotheses (and the current pose) are scored, each against
// every observation and landmark: O(max_hypotheses kMaxObservations landmarks). Memory: the
// pair table and scratch are allocated at construction; relocalise() allocates nothing.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "kfloc/filter/angles.hpp"
#include "kfloc/filter/measurement_noise.hpp"
#include "kfloc/filter/types.hpp"
#include "kfloc/models/indoor_landmark.hpp"

namespace kfloc::models {

struct ScanObservation {
  double range = 0.0;    // m
  double bearing = 0.0;  // rad, CCW from the robot's forward axis
  int id = -1;           // landmark id, -1 unknown
};

struct RelocaliserParams {
  int max_hypotheses = 2000;         // scored per scan
  int min_inliers = 4;               // observations the accepted pose must explain
  double min_inlier_fraction = 0.5;  // of the usable observations of the scan
  int margin = 1;                    // inliers over every distinct other hypothesis
  double min_baseline = 1.0;         // m between the two observations of a pair
  double pair_tolerance = 0.3;       // m: |L_a - L_b| vs |p_i - p_j|, plus inlier_slope (r_i + r_j)
  double inlier_distance = 0.3;      // m: an observation is explained within this
  double inlier_slope = 0.05;        //   plus this per metre of its range
  double distinct_distance = 1.0;    // m: hypotheses further apart are different answers
  double distinct_angle = 0.3;       // rad
  double covariance_inflation = 4.0; // P = inflation x (Gauss-Newton information)^-1
  double min_position_sigma = 0.05;  // m, and
  double min_heading_sigma = 0.0175; // rad: added in quadrature (P += diag(s^2)), so that a
                                     // filter with an over-confident R is not re-initialised
                                     // over-confident
};

struct Relocalisation {
  bool found = false;
  filter::State<3> x = filter::State<3>::Zero();
  filter::Covariance<3> P = filter::Covariance<3>::Identity();
  int usable = 0;       // observations of the scan used
  int inliers = 0;      // of the best hypothesis (after refinement)
  int runner_up = 0;    // inliers of the best distinct other hypothesis
  int hypotheses = 0;   // scored
};

class LandmarkRelocaliser {
 public:
  static constexpr int kMaxObservations = 32;
  static constexpr int kTop = 8;
  // Chi-square gate (2 dof, probability 0.999) of an explained observation at a refined pose.
  static constexpr double kGate = 13.8155;

  LandmarkRelocaliser() = default;
  LandmarkRelocaliser(std::vector<RangeBearing> landmarks, filter::MeasurementNoise<2> noise,
                      RelocaliserParams params)
      : landmarks_(std::move(landmarks)), noise_(noise), params_(params),
        taken_(landmarks_.size(), 0) {
    for (std::size_t a = 0; a < landmarks_.size(); ++a) {
      for (std::size_t b = a + 1; b < landmarks_.size(); ++b) {
        pairs_.push_back({(landmarks_[b].landmark() - landmarks_[a].landmark()).norm(),
                          static_cast<int>(a), static_cast<int>(b)});
      }
    }
    std::sort(pairs_.begin(), pairs_.end(),
              [](const LandmarkPair& p, const LandmarkPair& q) { return p.distance < q.distance; });
    if (!landmarks_.empty()) {
      lo_ = hi_ = landmarks_.front().landmark();
      for (const auto& lm : landmarks_) {
        lo_ = lo_.cwiseMin(lm.landmark());
        hi_ = hi_.cwiseMax(lm.landmark());
      }
      lo_.array() -= 2.0;
      hi_.array() += 2.0;
      max_range_ = (hi_ - lo_).norm();
    }
  }

  const RelocaliserParams& params() const { return params_; }
  std::size_t landmark_count() const { return landmarks_.size(); }

  // The pose explaining the scan best, if it is good and unambiguous enough (see above).
  // `current`, when given (the filter's pose while it still has one), competes as one more
  // hypothesis: another pose is accepted only if it explains `margin` more observations than
  // the current one, so an ambiguous scan cannot move a filter that is on track.
  Relocalisation relocalise(const ScanObservation* observations, int count,
                            const filter::State<3>* current = nullptr) {
    Relocalisation out;
    if (landmarks_.size() < 2 || observations == nullptr) return out;
    // The usable observations, at most kMaxObservations: a positive range no longer than the
    // map (no landmark is farther from any pose inside it), a bearing in [-2 pi, 2 pi], and an
    // id the map has or none. The others cannot be a landmark of this map and do not count
    // in min_inlier_fraction either (junk must not outvote the landmarks).
    n_ = 0;
    for (int k = 0; k < count && n_ < kMaxObservations; ++k) {
      const ScanObservation& o = observations[k];
      if (!(std::isfinite(o.range) && std::isfinite(o.bearing) && o.range > 0.0 &&
            o.range <= max_range_ && std::fabs(o.bearing) <= 2.0 * filter::kPi)) {
        continue;
      }
      int landmark = -1;
      if (o.id >= 0) {
        for (std::size_t j = 0; j < landmarks_.size(); ++j) {
          if (landmarks_[j].id() == o.id) landmark = static_cast<int>(j);
        }
        if (landmark < 0) continue;  // an id the map does not have
      }
      Obs& s = obs_[static_cast<std::size_t>(n_++)];
      s.z = o;
      s.p = Eigen::Vector2d(o.range * std::cos(o.bearing), o.range * std::sin(o.bearing));
      s.tolerance = params_.inlier_distance + params_.inlier_slope * o.range;
      s.landmark = landmark;
    }
    out.usable = n_;
    if (n_ < 2) return out;

    // Observation pairs, best conditioned first.
    int np = 0;
    for (int i = 0; i < n_; ++i) {
      for (int j = i + 1; j < n_; ++j) {
        const Obs& a = obs_[static_cast<std::size_t>(i)];
        const Obs& b = obs_[static_cast<std::size_t>(j)];
        const double baseline = (b.p - a.p).norm();
        if (baseline < params_.min_baseline) continue;
        obs_pairs_[static_cast<std::size_t>(np++)] = {
            baseline / (params_.pair_tolerance + params_.inlier_slope * (a.z.range + b.z.range)),
            i, j};
      }
    }
    std::sort(obs_pairs_.begin(), obs_pairs_.begin() + np,
              [](const ObsPair& p, const ObsPair& q) {
                return p.quality > q.quality || (p.quality == q.quality &&
                                                 (p.i < q.i || (p.i == q.i && p.j < q.j)));
              });

    top_count_ = 0;
    int scored = 0;
    for (int q = 0; q < np && scored < params_.max_hypotheses; ++q) {
      const Obs& oi = obs_[static_cast<std::size_t>(obs_pairs_[static_cast<std::size_t>(q)].i)];
      const Obs& oj = obs_[static_cast<std::size_t>(obs_pairs_[static_cast<std::size_t>(q)].j)];
      const double d = (oj.p - oi.p).norm();
      const double tol = params_.pair_tolerance + params_.inlier_slope * (oi.z.range + oj.z.range);
      if (oi.landmark >= 0 && oj.landmark >= 0) {
        if (oi.landmark == oj.landmark) continue;
        const double dl = (landmarks_[static_cast<std::size_t>(oj.landmark)].landmark() -
                           landmarks_[static_cast<std::size_t>(oi.landmark)].landmark()).norm();
        if (std::fabs(dl - d) > tol) continue;
        consider(oi, oj, oi.landmark, oj.landmark);
        ++scored;
        continue;
      }
      auto it = std::lower_bound(pairs_.begin(), pairs_.end(), d - tol,
                                 [](const LandmarkPair& p, double v) { return p.distance < v; });
      for (; it != pairs_.end() && it->distance <= d + tol && scored < params_.max_hypotheses;
           ++it) {
        for (int order = 0; order < 2 && scored < params_.max_hypotheses; ++order) {
          const int la = order == 0 ? it->a : it->b;
          const int lb = order == 0 ? it->b : it->a;
          if (oi.landmark >= 0 && oi.landmark != la) continue;  // one id known: respect it
          if (oj.landmark >= 0 && oj.landmark != lb) continue;
          consider(oi, oj, la, lb);
          ++scored;
        }
      }
    }
    if (current != nullptr && current->allFinite()) {
      Candidate cand;
      cand.x = *current;
      score(cand);
      insert(cand);
      ++scored;
    }
    out.hypotheses = scored;
    if (top_count_ == 0) return out;

    // Refine the best distinct hypotheses and score them again.
    for (int t = 0; t < top_count_; ++t) {
      Candidate& c = top_[static_cast<std::size_t>(t)];
      refine(c);
    }
    std::sort(top_.begin(), top_.begin() + top_count_, better);
    const Candidate& best = top_[0];
    int runner_up = 0;
    for (int t = 1; t < top_count_; ++t) {
      const Candidate& c = top_[static_cast<std::size_t>(t)];
      if (distinct(c.x, best.x)) runner_up = std::max(runner_up, c.inliers);
    }
    out.inliers = best.inliers;
    out.runner_up = runner_up;
    out.x = best.x;
    out.P = best.P;
    out.found = best.refined && best.inliers >= params_.min_inliers &&
                best.inliers >= params_.min_inlier_fraction * n_ &&
                best.inliers >= runner_up + params_.margin;
    return out;
  }

 private:
  struct LandmarkPair {
    double distance;
    int a, b;
  };
  struct Obs {
    ScanObservation z;
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    double tolerance = 0.0;
    int landmark = -1;  // index into landmarks_ (-1: unknown id)
  };
  struct ObsPair {
    double quality;
    int i, j;
  };
  struct Candidate {
    filter::State<3> x = filter::State<3>::Zero();
    filter::Covariance<3> P = filter::Covariance<3>::Identity();
    int inliers = 0;
    double cost = 0.0;     // sum of squared normalised distances of the inliers
    bool refined = false;
    std::array<int, kMaxObservations> match{};  // landmark index per observation, -1 none
  };

  static bool better(const Candidate& a, const Candidate& b) {
    return a.inliers > b.inliers || (a.inliers == b.inliers && a.cost < b.cost);
  }

  bool distinct(const filter::State<3>& a, const filter::State<3>& b) const {
    return (a.head<2>() - b.head<2>()).norm() > params_.distinct_distance ||
           std::fabs(filter::wrap_angle(a[2] - b[2])) > params_.distinct_angle;
  }

  // The pose at which observations i, j are landmarks a, b; scored and kept among the top.
  void consider(const Obs& i, const Obs& j, int a, int b) {
    const Eigen::Vector2d La = landmarks_[static_cast<std::size_t>(a)].landmark();
    const Eigen::Vector2d Lb = landmarks_[static_cast<std::size_t>(b)].landmark();
    const Eigen::Vector2d dl = Lb - La, dp = j.p - i.p;
    const double theta =
        filter::wrap_angle(std::atan2(dl.y(), dl.x()) - std::atan2(dp.y(), dp.x()));
    const double c = std::cos(theta), s = std::sin(theta);
    const Eigen::Vector2d mid_p = 0.5 * (i.p + j.p);
    const Eigen::Vector2d rotated(c * mid_p.x() - s * mid_p.y(), s * mid_p.x() + c * mid_p.y());
    const Eigen::Vector2d t = 0.5 * (La + Lb) - rotated;
    if ((t.array() < lo_.array()).any() || (t.array() > hi_.array()).any()) return;
    Candidate cand;
    cand.x = filter::State<3>(t.x(), t.y(), theta);
    score(cand);
    insert(cand);
  }

  // Keeps the kTop best hypotheses that are distinct from each other.
  void insert(const Candidate& cand) {
    if (cand.inliers < 2) return;
    for (int k = 0; k < top_count_; ++k) {
      Candidate& other = top_[static_cast<std::size_t>(k)];
      if (!distinct(other.x, cand.x)) {  // the same answer: keep the better of the two
        if (better(cand, other)) other = cand;
        return;
      }
    }
    if (top_count_ < kTop) {
      top_[static_cast<std::size_t>(top_count_++)] = cand;
      return;
    }
    std::size_t worst = 0;
    for (std::size_t k = 1; k < static_cast<std::size_t>(top_count_); ++k) {
      if (better(top_[worst], top_[k])) worst = k;
    }
    if (better(cand, top_[worst])) top_[worst] = cand;
  }

  // Inliers of the pose cand.x: each observation put into the world, matched to its landmark
  // (known id) or the nearest untaken one (unknown id) within its tolerance. With the pose's
  // covariance `pose_P` (after refinement) a match must also pass the chi-square gate of its
  // innovation, nu' (H P H' + R)^-1 nu <= kGate: the distance tolerance only has to be loose
  // for the coarse pose of a pair.
  void score(Candidate& cand, const filter::Covariance<3>* pose_P = nullptr) {
    const double c = std::cos(cand.x[2]), s = std::sin(cand.x[2]);
    std::fill(taken_.begin(), taken_.end(), 0);
    cand.inliers = 0;
    cand.cost = 0.0;
    // Known ids first, so that an unknown observation cannot take their landmark.
    for (int pass = 0; pass < 2; ++pass) {
      for (int k = 0; k < n_; ++k) {
        const Obs& o = obs_[static_cast<std::size_t>(k)];
        if ((pass == 0) != (o.landmark >= 0)) continue;
        cand.match[static_cast<std::size_t>(k)] = -1;
        const Eigen::Vector2d w(cand.x[0] + c * o.p.x() - s * o.p.y(),
                                cand.x[1] + s * o.p.x() + c * o.p.y());
        int m = -1;
        double best = o.tolerance * o.tolerance;
        if (o.landmark >= 0) {
          const double d2 =
              (landmarks_[static_cast<std::size_t>(o.landmark)].landmark() - w).squaredNorm();
          if (d2 <= best && !taken_[static_cast<std::size_t>(o.landmark)]) {
            m = o.landmark;
            best = d2;
          }
        } else {
          for (std::size_t j = 0; j < landmarks_.size(); ++j) {
            if (taken_[j]) continue;
            const double d2 = (landmarks_[j].landmark() - w).squaredNorm();
            if (d2 <= best) {
              best = d2;
              m = static_cast<int>(j);
            }
          }
        }
        if (m < 0) continue;
        if (pose_P != nullptr) {
          const RangeBearing& lm = landmarks_[static_cast<std::size_t>(m)];
          const filter::Vector<2> nu =
              RangeBearing::residual(filter::Vector<2>(o.z.range, o.z.bearing), lm.h(cand.x));
          const filter::Jacobian<2, 3> H = lm.H(cand.x);
          const filter::Covariance<2> S =
              H * *pose_P * H.transpose() + noise_.covariance_for(lm, cand.x);
          const Eigen::LDLT<filter::Covariance<2>> ldlt(S);
          if (ldlt.info() != Eigen::Success || !(nu.dot(ldlt.solve(nu)) <= kGate)) continue;
        }
        taken_[static_cast<std::size_t>(m)] = 1;
        cand.match[static_cast<std::size_t>(k)] = m;
        ++cand.inliers;
        cand.cost += best / (o.tolerance * o.tolerance);
      }
    }
  }

  // Gauss-Newton on the range-bearing residuals of the inliers, then scored again at the
  // refined pose with the gate (three times: the matches can change once the pose is better).
  void refine(Candidate& cand) {
    for (int round = 0; round < 3; ++round) {
      filter::Covariance<3> info;
      for (int it = 0; it < 5; ++it) {
        info.setZero();
        filter::Vector<3> g = filter::Vector<3>::Zero();
        for (int k = 0; k < n_; ++k) {
          const int m = cand.match[static_cast<std::size_t>(k)];
          if (m < 0) continue;
          const RangeBearing& lm = landmarks_[static_cast<std::size_t>(m)];
          const Obs& o = obs_[static_cast<std::size_t>(k)];
          const filter::Vector<2> z(o.z.range, o.z.bearing);
          const filter::Vector<2> nu = RangeBearing::residual(z, lm.h(cand.x));
          const filter::Jacobian<2, 3> H = lm.H(cand.x);
          const filter::Covariance<2> Ri = noise_.covariance_for(lm, cand.x).inverse();
          info += H.transpose() * Ri * H;
          g += H.transpose() * Ri * nu;
        }
        const Eigen::LDLT<filter::Covariance<3>> ldlt(info);
        if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0.0).all()) {
          cand.refined = false;
          return;
        }
        const filter::Vector<3> dx = ldlt.solve(g);
        if (!dx.allFinite()) {
          cand.refined = false;
          return;
        }
        cand.x += dx;
        cand.x[2] = filter::wrap_angle(cand.x[2]);
        if (dx.norm() < 1e-9) break;
      }
      const filter::Covariance<3> P_fit = info.inverse();
      score(cand, &P_fit);
      if (cand.inliers < 2) {
        cand.refined = false;
        return;
      }
      filter::Covariance<3> P = P_fit * params_.covariance_inflation;
      P.diagonal() += filter::Vector<3>(params_.min_position_sigma * params_.min_position_sigma,
                                        params_.min_position_sigma * params_.min_position_sigma,
                                        params_.min_heading_sigma * params_.min_heading_sigma);
      P = 0.5 * (P + P.transpose()).eval();
      if (!P.allFinite() || Eigen::LLT<filter::Covariance<3>>(P).info() != Eigen::Success) {
        cand.refined = false;
        return;
      }
      cand.P = P;
      cand.refined = true;
    }
  }

  std::vector<RangeBearing> landmarks_;
  filter::MeasurementNoise<2> noise_ = filter::MeasurementNoise<2>::fixed(
      filter::Covariance<2>::Identity());
  RelocaliserParams params_;
  std::vector<LandmarkPair> pairs_;   // every landmark pair, by separation
  std::vector<char> taken_;           // scratch of score(), one flag per landmark
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();
  double max_range_ = 0.0;  // the bounding box's diagonal: no landmark is farther
  // Scratch of relocalise(), fixed size.
  int n_ = 0;
  std::array<Obs, kMaxObservations> obs_{};
  std::array<ObsPair, kMaxObservations * (kMaxObservations - 1) / 2> obs_pairs_{};
  std::array<Candidate, kTop> top_{};
  int top_count_ = 0;
};

}  // namespace kfloc::models
