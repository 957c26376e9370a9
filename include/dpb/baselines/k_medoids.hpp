#pragma once
/// \file
/// `dpb::k_medoids`: the Medoid baseline's batch — the medoids of b clusters of the best B candidates.

#include <dpb/baselines/detail/random.hpp>
#include <dpb/baselines/detail/ranking.hpp>
#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace dpb {

/// Takes the top B candidates by score (B = 600 in the published experiments; max(B, b) capped at
/// C), clusters them into b clusters by k-medoids on Euclidean distances between the candidate
/// vectors, and returns the b medoids, best score first.
///
/// k-medoids alternates, from b distinct medoids drawn uniformly at random: assign every point to
/// its nearest medoid (ties to the lower cluster), then move each cluster's medoid to the member
/// with the least total distance to the other members (the current medoid unless another is
/// strictly better), until nothing changes or `max_iterations` passes. Each step can only lower
/// the objective Σ_i min_c D(i, medoid_c), so the result is a local optimum; with `restarts` > 1
/// the best of several random starts is kept (the published code used one).
/// Models `batch_rule`.
///
///     dpb::bayesian_learner<dpb::volume_removal, dpb::k_medoids, dpb::adaptive_metropolis,
///                           dpb::clipped_exponential_likelihood>
///         medoid(dpb::pair_pool::halves(phi), /*seed=*/7, {}, dpb::k_medoids(/*B=*/600, /*restarts=*/5));
///     std::vector<dpb::query> batch = medoid.ask(10);   // after an answer: 10 medoids of the top 600 by vr
class k_medoids {
 public:
  /// The published settings: B = 600, one start.
  k_medoids() : k_medoids(600) {}
  /// Requires B ≥ 1, restarts ≥ 1, max_iterations ≥ 1.
  explicit k_medoids(Eigen::Index B, Eigen::Index restarts = 1, Eigen::Index max_iterations = 100)
      : B_(B), restarts_(restarts), max_iterations_(max_iterations) {
    if (B < 1) detail::fail(who, "B = ", B, " must be >= 1");
    if (restarts < 1) detail::fail(who, "restarts = ", restarts, " must be >= 1");
    if (max_iterations < 1) detail::fail(who, "max_iterations = ", max_iterations, " must be >= 1");
  }

  Eigen::Index B() const noexcept { return B_; }
  Eigen::Index restarts() const noexcept { return restarts_; }
  Eigen::Index max_iterations() const noexcept { return max_iterations_; }

  /// The batch (see the class comment). Keeps its B×B distance matrix between calls, so repeated
  /// calls allocate nothing large; the result depends only on the arguments.
  std::vector<Eigen::Index> select(const Eigen::MatrixXd& x, const Eigen::VectorXd& score, Eigen::Index b,
                                   std::mt19937_64& rng) {
    detail::check_batch_input("dpb::k_medoids::select", x, score, b);
    const Eigen::Index n = std::min(x.cols(), std::max(B_, b));
    const std::vector<Eigen::Index> top = detail::top_indices(score, n);
    points_.resize(x.rows(), n);
    for (Eigen::Index i = 0; i < n; ++i) points_.col(i) = x.col(top[static_cast<std::size_t>(i)]);
    distances(points_, distances_);
    const std::vector<Eigen::Index> medoids = cluster(distances_, b, rng);
    std::vector<Eigen::Index> out;
    out.reserve(medoids.size());
    for (Eigen::Index m : medoids) out.push_back(top[static_cast<std::size_t>(m)]);
    std::sort(out.begin(), out.end(),
              [&](Eigen::Index l, Eigen::Index r) { return detail::ranks_before(score(l), l, score(r), r); });
    return out;
  }

  /// The medoids (indices into D's rows, ascending) of k clusters of the n points whose pairwise
  /// distances are D (n×n, symmetric, zero diagonal), by the alternating scheme above; the best of
  /// `restarts()` random starts by objective (the first on a tie). Requires 1 ≤ k ≤ n.
  std::vector<Eigen::Index> cluster(const Eigen::MatrixXd& D, Eigen::Index k, std::mt19937_64& rng) const {
    const Eigen::Index n = D.rows();
    if (D.cols() != n) detail::fail("dpb::k_medoids::cluster", "D is ", n, "x", D.cols(), " but must be square");
    if (k < 1 || k > n) detail::fail("dpb::k_medoids::cluster", "k = ", k, " must be in [1, n = ", n, "]");
    std::vector<Eigen::Index> best;
    double best_cost = std::numeric_limits<double>::infinity();
    for (Eigen::Index r = 0; r < restarts_; ++r) {
      std::vector<Eigen::Index> medoids = detail::random_subset(n, k, rng);
      descend(D, medoids);
      const double c = objective(D, medoids);
      if (c < best_cost) {
        best_cost = c;
        best = std::move(medoids);
      }
    }
    std::sort(best.begin(), best.end());
    return best;
  }

  /// The k-medoids objective Σ_i min_{m ∈ medoids} D(i, m).
  static double objective(const Eigen::MatrixXd& D, const std::vector<Eigen::Index>& medoids) {
    double total = 0.0;
    for (Eigen::Index i = 0; i < D.rows(); ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (Eigen::Index m : medoids) nearest = std::min(nearest, D(i, m));
      total += nearest;
    }
    return total;
  }

  /// Euclidean distances between the columns of `points` (n×n, exactly symmetric), into `D`.
  static void distances(const Eigen::MatrixXd& points, Eigen::MatrixXd& D) {
    const Eigen::Index n = points.cols();
    D.resize(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      D(j, j) = 0.0;
      for (Eigen::Index i = j + 1; i < n; ++i) D(i, j) = (points.col(i) - points.col(j)).norm();
    }
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < j; ++i) D(i, j) = D(j, i);
  }

 private:
  static constexpr const char* who = "dpb::k_medoids";

  /// The alternating descent from `medoids` (modified in place).
  void descend(const Eigen::MatrixXd& D, std::vector<Eigen::Index>& medoids) const {
    const Eigen::Index n = D.rows();
    const auto k = static_cast<Eigen::Index>(medoids.size());
    std::vector<Eigen::Index> label(static_cast<std::size_t>(n));
    std::vector<std::vector<Eigen::Index>> members(static_cast<std::size_t>(k));
    for (Eigen::Index it = 0; it < max_iterations_; ++it) {
      for (auto& c : members) c.clear();
      for (Eigen::Index i = 0; i < n; ++i) {
        Eigen::Index c = 0;
        for (Eigen::Index j = 1; j < k; ++j)
          if (D(i, medoids[static_cast<std::size_t>(j)]) < D(i, medoids[static_cast<std::size_t>(c)])) c = j;
        members[static_cast<std::size_t>(c)].push_back(i);
      }
      bool changed = false;
      for (Eigen::Index c = 0; c < k; ++c) {
        const auto& cl = members[static_cast<std::size_t>(c)];
        if (cl.empty()) continue;  // only with duplicate points; the medoid stays
        Eigen::Index& medoid = medoids[static_cast<std::size_t>(c)];
        const auto cost = [&](Eigen::Index candidate) {
          double s = 0.0;
          for (Eigen::Index i : cl) s += D(candidate, i);
          return s;
        };
        double current = cost(medoid);
        for (Eigen::Index candidate : cl) {
          const double s = cost(candidate);
          if (s < current) {
            current = s;
            medoid = candidate;
            changed = true;
          }
        }
      }
      if (!changed) break;
    }
  }

  Eigen::Index B_;
  Eigen::Index restarts_;
  Eigen::Index max_iterations_;
  Eigen::MatrixXd points_;     // scratch: the top-B candidates
  Eigen::MatrixXd distances_;  // scratch: their distances
};

}  // namespace dpb
