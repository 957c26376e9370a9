#pragma once
/// \file
/// `dpb::bayesian_learner`: a posterior-sampling preference learner composed from four policies —
/// the template behind the paper's six baselines.

#include <dpb/baselines/acquisition_function.hpp>
#include <dpb/baselines/batch_rule.hpp>
#include <dpb/baselines/detail/likelihood_kernel.hpp>
#include <dpb/baselines/detail/random.hpp>
#include <dpb/baselines/logistic_likelihood.hpp>
#include <dpb/baselines/posterior_sampler.hpp>
#include <dpb/baselines/posterior_samples.hpp>
#include <dpb/baselines/preference_likelihood.hpp>
#include <dpb/baselines/random_walk_metropolis.hpp>
#include <dpb/baselines/top_b.hpp>
#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/observation_history.hpp>
#include <dpb/core/no_discount.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/query.hpp>
#include <dpb/core/detail/check_answers.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace dpb {

/// A Bayesian preference learner: a posterior over w on the unit ball (uniform prior) from every
/// answer so far, sampled afresh after each `tell`; θ̂ = the normalised sample mean; each batch
/// picked by an acquisition and a batch rule from the samples. The first batch (before any
/// answer) is b distinct uniformly random pool candidates, as in the published experiments.
///
/// The posterior is p(w | answers) ∝ 1{‖w‖ ≤ 1} · Π_i ℓ(y_i ψ_iᵀw)^{ω_i} with ℓ the `Likelihood`,
/// y_i = +1 for label 1 (A preferred, ψ_i = X_i = Φ_A − Φ_B) and −1 for label 0, and ω_i the
/// `Discount` weight of answer i's age (0 = newest; all 1 for `no_discount`, the published
/// baselines; `geometric_discount{0.99}` gives the baselines DPB's memory). The answers are kept as
/// one d×n matrix with y folded in. For unweighted answers of the two published likelihoods the
/// log-likelihood at a proposal is one pass of a packet kernel over them, laid out in tiles once
/// per update (detail/likelihood_kernel.hpp); otherwise one matrix–vector product and the
/// likelihood's own sums.
///
/// Policies: `Acquisition` (scores, `acquisition_function` for `Pool`), `Batch` (`batch_rule`),
/// `Sampler` (`posterior_sampler`), `Likelihood` (`preference_likelihood`), `Pool`
/// (`query_pool`; Max Regret needs a `trajectory_pool`), `Discount` (`discount_scheme`). Every
/// random draw comes from one generator seeded by the constructor's `seed`.
/// Satisfies `preference_learner`; `dpb::save` and `dpb::load` (dpb/io/learner_state.hpp) keep
/// and restore it, generator and sampler included, bit-exactly.
///
///     dpb::greedy_learner greedy(dpb::pair_pool::halves(phi), /*seed=*/7);  // paper_baselines.hpp
///     std::vector<dpb::query> batch = greedy.ask(10);   // b random candidates before any answer
///     greedy.tell(batch, answers_of_the_person(batch)); // a fresh posterior sample
///     Eigen::VectorXd w = greedy.theta_hat();
template <class Acquisition, batch_rule Batch = top_b, posterior_sampler Sampler = random_walk_metropolis,
          preference_likelihood Likelihood = logistic_likelihood, query_pool Pool = pair_pool,
          discount_scheme Discount = no_discount>
  requires acquisition_function<Acquisition, Pool>
class bayesian_learner {
 public:
  using acquisition_type = Acquisition;
  using batch_type = Batch;
  using sampler_type = Sampler;
  using likelihood_type = Likelihood;
  using pool_type = Pool;
  using discount_type = Discount;

  /// Requires a non-empty pool (d ≥ 1, K ≥ 1).
  bayesian_learner(Pool pool, std::uint64_t seed, Acquisition acquisition = Acquisition{}, Batch batch = Batch{},
                   Sampler sampler = Sampler{}, Likelihood likelihood = Likelihood{}, Discount discount = Discount{})
      : pool_(std::move(pool)), acquisition_(std::move(acquisition)), batch_(std::move(batch)),
        sampler_(std::move(sampler)), likelihood_(std::move(likelihood)), discount_(std::move(discount)),
        rng_(seed), d_(pool_.dim()), answers_(d_), theta_(Eigen::VectorXd::Zero(d_)) {
    if (d_ < 1 || pool_.size() < 1)
      detail::fail(who, "the pool is ", d_, "x", pool_.size(), " but must not be empty");
    query_bound_ = detail::query_norm_factor * pool_.candidates().colwise().norm().maxCoeff();
  }

  /// The next batch of b queries, in the batch rule's order. Calls `pool().refresh()` first.
  /// Before any answer: b distinct uniformly random candidates (score 0). Throws
  /// dpb::invalid_argument unless 1 ≤ b ≤ K.
  std::vector<query> ask(Eigen::Index b) {
    constexpr const char* where = "dpb::bayesian_learner::ask";
    const Eigen::Index k = pool_.size();
    if (b < 1 || b > k) detail::fail(where, "b = ", b, " must be in [1, K = ", k, "]");
    const std::mt19937_64 rng = rng_;
    std::optional<Pool> pool;
    if constexpr (detail::stateful_pool<Pool>) pool = pool_;
    try {
      return choose(b);
    } catch (...) {  // the strong guarantee: the generator (and a pool with state) as they were
      rng_ = rng;
      if (pool) pool_ = std::move(*pool);
      throw;
    }
  }

  /// Adds the answers (label 1: A preferred, 0: B), one round per query, then draws a new
  /// posterior sample and θ̂. Throws dpb::invalid_argument for a label outside {0, 1}, a count
  /// mismatch, an empty batch, or a query of the wrong size, with a non-finite entry or with ‖X‖
  /// above 10³ times the largest ‖X‖ of the pool. Strong guarantee: if anything throws (the
  /// checks, the sampler), the learner is as it was, its generator included.
  void tell(std::span<const query> queries, std::span<const int> labels) {
    detail::check_answers("dpb::bayesian_learner::tell", queries, labels, d_, query_bound_);  // as DPB's
    answers_.reserve(Eigen::Index(queries.size()));
    const auto answers = answers_.where();
    const std::size_t t = t_;
    const std::mt19937_64 rng = rng_;
    try {
      for (std::size_t i = 0; i < queries.size(); ++i) {
        ++t_;
        answers_.push(labels[i] == 1 ? queries[i].x : Eigen::VectorXd(-queries[i].x), 1.0);
        if (static_cast<std::size_t>(answers_.size()) > discount_.horizon()) answers_.pop_oldest();
      }
      resample();
    } catch (...) {
      answers_.restore(answers);
      t_ = t;
      rng_ = rng;
      fill_weights();
      throw;
    }
  }

  /// One answered query.
  void tell(const query& q, int label) { tell(std::span<const query>(&q, 1), std::span<const int>(&label, 1)); }

  /// θ̂: the normalised mean of the posterior samples; 0 before the first answer (or if the
  /// mean is exactly 0).
  const Eigen::VectorXd& theta_hat() const noexcept { return theta_; }
  /// The current posterior samples (d×M) and their log densities; empty before the first answer.
  const posterior_samples& posterior() const noexcept { return posterior_; }

  /// The unnormalised log posterior at w: −∞ outside the unit ball, else Σ_i ω_i log ℓ(y_i ψ_iᵀw).
  double log_posterior(const Eigen::VectorXd& w) const {
    if (w.size() != d_) detail::fail("dpb::bayesian_learner::log_posterior", "w has ", w.size(), " entries but d = ", d_);
    target f(*this);
    return f(w);
  }

  /// Answers so far (after the discount's horizon), one column y_i ψ_i each, oldest first.
  const observation_history& answers() const noexcept { return answers_; }
  std::size_t round() const noexcept { return t_; }
  Eigen::Index dim() const noexcept { return d_; }
  const Pool& pool() const noexcept { return pool_; }
  const Acquisition& acquisition() const noexcept { return acquisition_; }
  const Batch& batch() const noexcept { return batch_; }
  const Sampler& sampler() const noexcept { return sampler_; }
  const Likelihood& likelihood() const noexcept { return likelihood_; }
  const Discount& discount() const noexcept { return discount_; }

  /// The name of this learner's saved state (docs/formats/state.md).
  static constexpr std::string_view state_kind = "bayesian_learner";

  /// Writes the state to, or reads it from, an archive of dpb/io/state_format.hpp; use
  /// `dpb::save` and `dpb::load`. The dimension, pool size and the sampler's settings must match
  /// (dpb::invalid_argument otherwise); the other policies are not stored: load into a learner
  /// of the same composition. Loading checks every value (dpb::format_error).
  template <class Archive>
  void serialize(Archive& ar) {
    ar.check("d", d_);
    ar.check("K", pool_.size());
    ar.value("round", t_);
    ar.value("generator", rng_);
    ar.object("answers", answers_);
    ar.value("samples", posterior_.w);
    ar.value("log_density", posterior_.log_density);
    ar.value("theta", theta_);
    ar.object("sampler", sampler_);
    ar.object("acquisition", acquisition_);
    ar.object("batch", batch_);
    ar.object("pool", pool_);
    if constexpr (Archive::loading) restored();
  }

 private:
  static constexpr const char* who = "dpb::bayesian_learner";

  /// `ask` after its check of b.
  std::vector<query> choose(Eigen::Index b) {
    constexpr const char* where = "dpb::bayesian_learner::ask";
    const Eigen::Index k = pool_.size();
    pool_.refresh();
    const Eigen::MatrixXd& x = pool_.candidates();
    if (x.rows() != d_) detail::fail(where, "the pool's candidates have ", x.rows(), " rows but d = ", d_);

    std::vector<query> out;
    out.reserve(static_cast<std::size_t>(b));
    if (t_ == 0) {
      for (Eigen::Index j : detail::random_subset(k, b, rng_)) out.push_back(pool_query(j, 0.0));
      return out;
    }

    const scored_candidates scored = acquisition_.score(pool_, posterior_, b, rng_);
    const bool own = !scored.from_pool();
    const Eigen::MatrixXd& cx = own ? scored.x : x;
    const Eigen::Index c = cx.cols();
    if (scored.score.size() != c)
      detail::fail(where, "the acquisition returned ", scored.score.size(), " scores for ", c, " candidates");
    if (own && (cx.rows() != d_ || static_cast<Eigen::Index>(scored.index.size()) != c ||
                static_cast<Eigen::Index>(scored.pair.size()) != c))
      detail::fail(where, "the acquisition's own candidates are ", cx.rows(), "x", c, " with ", scored.index.size(),
                   " indices and ", scored.pair.size(), " pairs; needs ", d_, " rows and one index and pair each");
    if (c < b) detail::fail(where, "the acquisition offered ", c, " candidates for a batch of b = ", b);

    const std::vector<Eigen::Index> chosen = batch_.select(cx, scored.score, b, rng_);
    std::vector<bool> seen(static_cast<std::size_t>(c), false);
    if (static_cast<Eigen::Index>(chosen.size()) != b)
      detail::fail(where, "the batch rule returned ", chosen.size(), " indices for b = ", b);
    for (Eigen::Index j : chosen) {
      if (j < 0 || j >= c || seen[static_cast<std::size_t>(j)])
        detail::fail(where, "the batch rule returned index ", j, ", a repeat or outside [0, ", c, ")");
      seen[static_cast<std::size_t>(j)] = true;
      const double s = scored.score(j);
      if (!own) {
        out.push_back(pool_query(j, s));
        continue;
      }
      query q;
      q.index = scored.index[static_cast<std::size_t>(j)];
      q.x = cx.col(j);
      q.score = q.exploit = s;
      q.pair = scored.pair[static_cast<std::size_t>(j)];
      out.push_back(std::move(q));
    }
    return out;
  }

  /// The log posterior as the sampler sees it. Unweighted answers of a likelihood with a packet
  /// kernel are laid out in tiles once (detail/likelihood_kernel.hpp) and each evaluation is one
  /// pass over them; otherwise the margins go to the likelihood's own sums (scratch kept here).
  struct target {
    using kernel = detail::likelihood_kernel_of<Likelihood>;

    explicit target(const bayesian_learner& l) : learner(l) {
      if constexpr (kernel::available)
        if (learner.unit_weights_) tiles.assign(learner.answers_.queries());
    }

    double operator()(const Eigen::VectorXd& w) {
      if (w.squaredNorm() > 1.0) return -std::numeric_limits<double>::infinity();
      const auto psi = learner.answers_.queries();
      if (psi.cols() == 0) return 0.0;
      if constexpr (kernel::available)
        if (learner.unit_weights_) return detail::sum_log_likelihood<kernel::term>(tiles, w.data());
      z.resize(psi.cols());
      z.matrix().noalias() = psi.transpose() * w;
      return learner.unit_weights_ ? learner.likelihood_.sum_log_prob(z)
                                   : learner.likelihood_.sum_log_prob(z, learner.weights_);
    }

    const bayesian_learner& learner;
    detail::answer_tiles tiles{};
    Eigen::ArrayXd z{};
  };

  query pool_query(Eigen::Index j, double score) const {
    query q;
    q.index = j;
    q.x = pool_.candidates().col(j);
    q.score = q.exploit = score;
    q.pair = pool_.pair(j);
    return q;
  }

  /// θ̂ from posterior samples w (d×M): their mean scaled to unit norm, 0 if the mean is 0.
  static Eigen::VectorXd normalised_mean(const Eigen::MatrixXd& w) {
    const Eigen::VectorXd mean = w.rowwise().mean();
    const double norm = mean.norm();
    return norm > 0.0 ? Eigen::VectorXd(mean / norm) : Eigen::VectorXd::Zero(w.rows());
  }

  /// ω_i of every kept answer, oldest first.
  void fill_weights() {
    const Eigen::Index n = answers_.size();
    weights_.resize(n);
    for (Eigen::Index s = 0; s < n; ++s) weights_(s) = discount_.weight(static_cast<std::size_t>(n - 1 - s));
    unit_weights_ = (weights_ == 1.0).all();
  }

  void resample() {
    fill_weights();
    target f(*this);
    Eigen::MatrixXd w = sampler_.sample(f, d_, rng_);
    if (w.rows() != d_ || w.cols() < 1)
      detail::fail(who, "the sampler returned a ", w.rows(), "x", w.cols(), " matrix; needs ", d_, " rows and >= 1 column");
    Eigen::VectorXd density(w.cols());
    for (Eigen::Index m = 0; m < w.cols(); ++m) density(m) = f(w.col(m));
    theta_ = normalised_mean(w);
    posterior_.w = std::move(w);
    posterior_.log_density = std::move(density);
  }

  /// The checks of a loaded state, then the weights recomputed.
  void restored() {
    constexpr const char* where = "dpb::bayesian_learner::load";
    const Eigen::Index n = answers_.size(), m = posterior_.w.cols();
    if (answers_.dim() != d_) detail::fail_format(where, "the answers have dimension ", answers_.dim(), ", not d = ", d_);
    if (t_ < std::size_t(n) || std::size_t(n) > discount_.horizon())
      detail::fail_format(where, "round = ", t_, " and ", n, " answers kept do not fit the discount's horizon");
    if (n > 0 && !(answers_.labels().array() == 1.0).all())
      detail::fail_format(where, "an answer has a label other than 1 (the sign is in its query)");
    if ((t_ == 0) != (m == 0) || (m > 0 && posterior_.w.rows() != d_) || posterior_.log_density.size() != m ||
        !posterior_.w.allFinite() || (posterior_.log_density.array().isNaN()).any())
      detail::fail_format(where, "the posterior samples must be d = ", d_, " finite rows with one log density each, "
                          "and present exactly when round > 0");
    if (theta_.size() != d_ || !theta_.allFinite() || theta_.norm() > 1.0 + 1e-12)
      detail::fail_format(where, "theta must hold d = ", d_, " finite entries with norm <= 1");
    for (Eigen::Index s = 0; s < n; ++s)
      if (!(answers_.queries().col(s).norm() <= query_bound_))
        detail::fail_format(where, "answer ", s, " has norm ", answers_.queries().col(s).norm(), ", beyond the ",
                            query_bound_, " that tell accepts");
    fill_weights();
    // The samples lie in the unit ball and their densities and θ̂ are what they give.
    target f(*this);
    for (Eigen::Index j = 0; j < m; ++j) {
      if (!(posterior_.w.col(j).norm() <= 1.0 + 1e-12))
        detail::fail_format(where, "posterior sample ", j, " lies outside the unit ball");
      // The answers' log density again, up to the rounding of its summation order, so that a
      // state saved by a build that summed in another order loads: equal, or both finite within
      // 1e-10·(1 + |stored|), far above that rounding (~n·1e-16 relative for n answers, every
      // term ≤ 0); a changed answer or sample passes only if it moves the density by less. An
      // infinite stored density must equal the recomputed one.
      const double density = f(posterior_.w.col(j)), stored = posterior_.log_density(j);
      const bool close = std::isfinite(density) && std::isfinite(stored) &&
                         std::abs(density - stored) <= 1e-10 * (1.0 + std::abs(stored));
      if (!(density == stored) && !close)
        detail::fail_format(where, "the log density of posterior sample ", j, " is ", posterior_.log_density(j),
                            " but the answers give ", density);
    }
    if (m > 0) {
      if (theta_ != normalised_mean(posterior_.w))
        detail::fail_format(where, "theta is not the normalised mean of the posterior samples");
    } else if (theta_.norm() != 0.0) {
      detail::fail_format(where, "theta must be 0 before the first answer");
    }
  }

  Pool pool_;
  Acquisition acquisition_;
  Batch batch_;
  Sampler sampler_;
  Likelihood likelihood_;
  Discount discount_;
  std::mt19937_64 rng_;
  Eigen::Index d_;
  double query_bound_ = 0.0;  // the largest ‖X‖ that tell accepts
  std::size_t t_ = 0;
  observation_history answers_;
  Eigen::ArrayXd weights_;
  bool unit_weights_ = true;  // every ω_i = 1: the cheaper unweighted sum
  posterior_samples posterior_;
  Eigen::VectorXd theta_;
};

}  // namespace dpb
