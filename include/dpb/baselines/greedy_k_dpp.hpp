#pragma once
/// \file
/// `dpb::greedy_k_dpp`: the DPP baseline's batch — the greedy mode of a k-DPP over the best B candidates.

#include <dpb/baselines/detail/ranking.hpp>
#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace dpb {

/// Takes the top B candidates by score (B = 600 published; max(B, b) capped at C) and returns b
/// of them by the greedy MAP of a k-DPP with kernel
///   L_ij = s_i exp(−‖ψ_i − ψ_j‖² / (2R²)) s_j,   s_i = score_i^q (quality, q = 1/4 published),
/// R = (V_box / (2b))^{1/d} with V_box the volume of the B candidates' bounding box (an axis on
/// which they all agree has no extent and is left out of V_box and of d). Greedy MAP adds, b
/// times, the item of largest Schur complement L_ii − L_iS L_SS⁻¹ L_Si, i.e. of largest
/// det L_{S∪i} / det L_S, kept current by an incremental Cholesky factor (O(B·b) per step); ties
/// go to the lower index. When no remaining item adds volume (every complement ≤ 1e-12 · max L_ii,
/// e.g. duplicates or zero quality) the rest of the batch is filled by score.
/// Returns the batch in the order chosen. Requires every score ≥ 0.
/// Models `batch_rule`.
///
///     dpb::bayesian_learner<dpb::volume_removal, dpb::greedy_k_dpp, dpb::adaptive_metropolis,
///                           dpb::clipped_exponential_likelihood>
///         dpp(dpb::pair_pool::halves(phi), /*seed=*/7, {}, dpb::greedy_k_dpp(/*B=*/600, /*q=*/0.25));
///     std::vector<dpb::query> batch = dpp.ask(10);   // after an answer: 10 diverse of the top 600 by vr
class greedy_k_dpp {
 public:
  /// The published settings: B = 600, q = 1/4.
  greedy_k_dpp() : greedy_k_dpp(600) {}
  /// Requires B ≥ 1 and a finite quality exponent q ≥ 0.
  explicit greedy_k_dpp(Eigen::Index B, double quality_exponent = 0.25) : B_(B), q_(quality_exponent) {
    if (B < 1) detail::fail(who, "B = ", B, " must be >= 1");
    if (!(quality_exponent >= 0.0) || !std::isfinite(quality_exponent))
      detail::fail(who, "quality_exponent = ", quality_exponent, " must be finite and >= 0");
  }

  Eigen::Index B() const noexcept { return B_; }
  double quality_exponent() const noexcept { return q_; }

  /// The batch (see the class comment). Keeps its B×B kernel between calls, so repeated calls
  /// allocate nothing large; the result depends only on the arguments.
  std::vector<Eigen::Index> select(const Eigen::MatrixXd& x, const Eigen::VectorXd& score, Eigen::Index b,
                                   std::mt19937_64& /*rng*/) {
    constexpr const char* where = "dpb::greedy_k_dpp::select";
    detail::check_batch_input(where, x, score, b);
    for (Eigen::Index j = 0; j < score.size(); ++j)
      if (score(j) < 0.0) detail::fail(where, "score(", j, ") = ", score(j), " must be >= 0 (it is a quality)");
    const Eigen::Index n = std::min(x.cols(), std::max(B_, b));
    const std::vector<Eigen::Index> top = detail::top_indices(score, n);
    points_.resize(x.rows(), n);
    quality_.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      points_.col(i) = x.col(top[static_cast<std::size_t>(i)]);
      quality_(i) = std::pow(score(top[static_cast<std::size_t>(i)]), q_);
    }
    kernel(points_, quality_, bandwidth(points_, b), kernel_);
    const std::vector<Eigen::Index> chosen = greedy_map(kernel_, b);
    std::vector<Eigen::Index> out;
    out.reserve(chosen.size());
    for (Eigen::Index i : chosen) out.push_back(top[static_cast<std::size_t>(i)]);
    return out;
  }

  /// R = (V_box / (2b))^{1/d′} over the d′ axes on which the columns of `points` have positive
  /// extent; 1 when there is none (all points equal, every distance 0).
  static double bandwidth(const Eigen::MatrixXd& points, Eigen::Index b) {
    const Eigen::VectorXd extent = points.rowwise().maxCoeff() - points.rowwise().minCoeff();
    double log_volume = 0.0;
    Eigen::Index axes = 0;
    for (Eigen::Index k = 0; k < extent.size(); ++k)
      if (extent(k) > 0.0) {
        log_volume += std::log(extent(k));
        ++axes;
      }
    if (axes == 0) return 1.0;
    return std::exp((log_volume - std::log(2.0 * static_cast<double>(b))) / static_cast<double>(axes));
  }

  /// L_ij = s_i exp(−‖ψ_i − ψ_j‖² / (2R²)) s_j for the columns ψ of `points` and qualities s, into L.
  static void kernel(const Eigen::MatrixXd& points, const Eigen::VectorXd& quality, double R, Eigen::MatrixXd& L) {
    const Eigen::Index n = points.cols();
    L.resize(n, n);
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = j; i < n; ++i) {
        const double k = std::exp(-(points.col(i) - points.col(j)).squaredNorm() / (2.0 * R * R));
        L(i, j) = L(j, i) = quality(i) * k * quality(j);
      }
  }

  /// The greedy MAP of a k-DPP with kernel L (n×n, symmetric positive semi-definite): k distinct
  /// indices in the order chosen, each the argmax of the Schur complement given those before it,
  /// with the fall-back described in the class comment. Requires 1 ≤ k ≤ n.
  static std::vector<Eigen::Index> greedy_map(const Eigen::MatrixXd& L, Eigen::Index k) {
    const Eigen::Index n = L.rows();
    if (L.cols() != n) detail::fail("dpb::greedy_k_dpp::greedy_map", "L is ", n, "x", L.cols(), " but must be square");
    if (k < 1 || k > n) detail::fail("dpb::greedy_k_dpp::greedy_map", "k = ", k, " must be in [1, n = ", n, "]");
    // Row s of c holds the s-th column of the Cholesky factor of L_SS extended to every item:
    // c(s, i) = (L_{j_s i} − Σ_{r<s} c(r, j_s) c(r, i)) / sqrt(d²_{j_s}), and d²_i = L_ii − Σ_s c(s, i)².
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(k, n);
    Eigen::VectorXd d2 = L.diagonal();
    const double floor = 1e-12 * std::max(0.0, d2.maxCoeff());
    std::vector<bool> taken(static_cast<std::size_t>(n), false);
    std::vector<Eigen::Index> out;
    out.reserve(static_cast<std::size_t>(k));
    for (Eigen::Index s = 0; s < k; ++s) {
      Eigen::Index j = -1;
      for (Eigen::Index i = 0; i < n; ++i)
        if (!taken[static_cast<std::size_t>(i)] && (j < 0 || d2(i) > d2(j))) j = i;
      if (!(d2(j) > floor)) break;
      taken[static_cast<std::size_t>(j)] = true;
      out.push_back(j);
      const double root = std::sqrt(d2(j));
      for (Eigen::Index i = 0; i < n; ++i) {
        if (taken[static_cast<std::size_t>(i)]) continue;
        const double e = (L(j, i) - c.col(j).head(s).dot(c.col(i).head(s))) / root;
        c(s, i) = e;
        d2(i) -= e * e;
      }
    }
    // Nothing left adds volume: the rest by the diagonal (quality), then by index.
    while (static_cast<Eigen::Index>(out.size()) < k) {
      Eigen::Index j = -1;
      for (Eigen::Index t = 0; t < n; ++t)
        if (!taken[static_cast<std::size_t>(t)] && (j < 0 || L(t, t) > L(j, j))) j = t;
      taken[static_cast<std::size_t>(j)] = true;
      out.push_back(j);
    }
    return out;
  }

 private:
  static constexpr const char* who = "dpb::greedy_k_dpp";
  Eigen::Index B_;
  double q_;
  Eigen::MatrixXd points_;   // scratch: the top-B candidates
  Eigen::VectorXd quality_;  // scratch: their qualities
  Eigen::MatrixXd kernel_;   // scratch: L
};

}  // namespace dpb
