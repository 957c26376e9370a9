#pragma once
/// \file
/// `dpb::preference_bandit`: Algorithm 1, the discounted preference bandit, from four policies.

#include <dpb/core/bandit_options.hpp>
#include <dpb/core/concepts.hpp>
#include <dpb/core/design_matrix.hpp>
#include <dpb/core/detail/check_answers.hpp>
#include <dpb/core/detail/design_statistics.hpp>
#include <dpb/core/detail/ucb_ranking.hpp>
#include <dpb/core/discounted_mle.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/geometric_discount.hpp>
#include <dpb/core/logistic_link.hpp>
#include <dpb/core/observation_history.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/query.hpp>
#include <dpb/core/theorem1_radius.hpp>
#include <dpb/detail/random.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace dpb {

/// The discounted preference bandit (Algorithm 1). `ask(b)` picks the top-b candidates of the
/// pool by the absolute UCB of eq. (4), `|Xᵀθ̂| + α_t ‖X‖_{V_t⁻¹}`; `tell` adds each answered
/// query as one round to V_t and re-solves eq. (5).
///
/// Policies: `Link` (μ, eq. (3)), `Discount` (the weights of V_t and eq. (5)), `Radius` (α_t),
/// `Pool` (the candidate set). Satisfies `preference_learner`; `dpb::save` and `dpb::load`
/// (dpb/io/learner_state.hpp) keep and restore it bit-exactly.
///
///     dpb::discounted_bandit bandit(dpb::pair_pool::halves(phi), dpb::geometric_discount{0.99});
///     for (int round = 0; round < 40; ++round) {
///       std::vector<dpb::query> batch = bandit.ask(10);     // eq. (4)
///       bandit.tell(batch, answers_of_the_person(batch));   // V_t and eq. (5)
///     }
///     Eigen::VectorXd w = bandit.theta_hat();
template <link_function Link = logistic_link, discount_scheme Discount = geometric_discount,
          confidence_radius Radius = theorem1_radius, query_pool Pool = pair_pool>
class preference_bandit {
 public:
  using link_type = Link;
  using discount_type = Discount;
  using radius_type = Radius;
  using pool_type = Pool;

  explicit preference_bandit(Pool pool, Discount discount = Discount{}, Radius radius = Radius{},
                             bandit_options options = {}, Link link = Link{})
      : pool_(std::move(pool)), discount_(std::move(discount)), radius_(std::move(radius)),
        options_(detail::validated(who, options)), link_(std::move(link)), d_(pool_.dim()),
        D_(options_.D ? *options_.D : largest_norm(pool_.candidates())),
        c_mu_(options_.c_mu ? *options_.c_mu : link_.min_slope(options_.S * D_)),
        exact_answers_(detail::exact_window(who, discount_, options_)), history_(d_), design_(d_, options_.lambda, discount_),
        estimator_(link_, options_.lambda, options_.S), theta_(Eigen::VectorXd::Zero(d_)),
        unit_theta_(Eigen::VectorXd::Zero(d_)) {
    if (d_ < 1 || pool_.size() < 1)
      detail::fail(who, "the pool is ", d_, "x", pool_.size(), " but must not be empty");
    detail::check_constants(who, radius_in(), link_.slope(0.0), radius_, discount_);
    query_bound_ = detail::query_norm_factor * std::max(D_, std::sqrt(options_.lambda));
  }

  /// The top-b queries by eq. (4), best first; ties go to the lower pool index.
  /// Calls `pool().refresh()` first, so a resampling pool offers fresh candidates. Strong
  /// guarantee: if it throws, a pool with state of its own is as it was.
  std::vector<query> ask(Eigen::Index b) {
    constexpr const char* where = "dpb::preference_bandit::ask";
    const Eigen::Index k = pool_.size();
    if (b < 1 || b > k) detail::fail(where, "b = ", b, " must be in [1, K = ", k, "]");
    std::optional<Pool> pool;
    if constexpr (detail::stateful_pool<Pool>) pool = pool_;
    try {
      return choose(b);
    } catch (...) {
      if (pool) pool_ = std::move(*pool);
      throw;
    }
  }

  /// Adds the answers: label 1 if the person preferred A (X = Φ_A − Φ_B), 0 if B. Each query is
  /// one round (V_t updated in turn); eq. (5) is solved once at the end, warm-started from θ̂.
  /// Refuses (dpb::invalid_argument) what `detail::check_answers` does, and a query with
  /// ‖X‖ > 10³·max(D, √λ). Strong guarantee: if it throws, the learner is as it was.
  void tell(std::span<const query> queries, std::span<const int> labels) {
    detail::check_answers("dpb::preference_bandit::tell", queries, labels, d_, query_bound_);
    history_.reserve(Eigen::Index(queries.size()));
    const rollback undo{*this};
    try {
      bool expired = false;
      for (std::size_t i = 0; i < queries.size(); ++i) expired |= observe(queries[i].x, labels[i]);
      refit(Eigen::Index(queries.size()), expired);
    } catch (...) {
      undo.restore(*this);
      throw;
    }
  }

  void tell(const query& q, int label) { tell(std::span<const query>(&q, 1), std::span<const int>(&label, 1)); }

  /// θ̂_t of eq. (5) (rescaled to unit norm with `bandit_options::normalise_theta`); 0 before
  /// the first answer.
  const Eigen::VectorXd& theta_hat() const noexcept { return options_.normalise_theta ? unit_theta_ : theta_; }
  /// V_t = Σ_{a<t} w(a) X Xᵀ + λI.
  const Eigen::MatrixXd& design() const noexcept { return design_.matrix(); }
  /// α_t of the radius policy at the current round t (a `design_aware_radius` also reads
  /// `design_statistics()`).
  double alpha() const {
    if constexpr (design_aware_radius<Radius>) return radius_.alpha(radius_in(), design_statistics());
    else return radius_.alpha(radius_in());
  }
  /// What a `design_aware_radius` reads of the design at round t, computed from the answers
  /// kept (O(n d² + d³) for n answers).
  dpb::design_statistics design_statistics() const {
    return detail::measure_design(history_, discount_, design_.matrix(), options_.lambda, link_, options_.S);
  }
  /// The inputs the radius sees at round t.
  radius_inputs radius_in() const {
    return {t_, d_, options_.lambda, options_.delta, options_.S, D_, c_mu_, discount_.weight_sum(t_),
            discount_.tail_weight()};
  }
  /// The KKT multiplier of ‖θ‖ ≤ S at the last solve (0 when θ̂ is inside the ball).
  double multiplier() const noexcept { return multiplier_; }
  std::size_t round() const noexcept { return t_; }
  Eigen::Index dim() const noexcept { return d_; }
  std::size_t effective_memory() const { return discount_.effective_memory(); }
  double c_mu() const noexcept { return c_mu_; }
  /// The bound D on ‖X‖ of Assumption 1 (the largest ‖X‖ of the pool unless given).
  double D() const noexcept { return D_; }
  const bandit_options& options() const noexcept { return options_; }
  const Pool& pool() const noexcept { return pool_; }
  const Discount& discount() const noexcept { return discount_; }
  const Radius& radius() const noexcept { return radius_; }
  /// The observations that still carry weight (oldest first).
  const observation_history& history() const noexcept { return history_; }
  /// How many of the newest answers eq. (5) sums one by one (see `bandit_options::exact_answers`).
  std::size_t exact_answers() const noexcept { return std::size_t(exact_answers_); }
  /// The model of the aged answers that eq. (5) adds (empty while there are none).
  const aged_answer_model& aged_answers() const noexcept { return aged_model_; }

  /// The name of this learner's saved state (docs/formats/state.md).
  static constexpr std::string_view state_kind = "preference_bandit";

  /// Writes the state to, or reads it from, an archive of dpb/io/state_format.hpp; use
  /// `dpb::save` and `dpb::load`. The options and the pool's size must match the saved ones
  /// (dpb::invalid_argument otherwise); the policies are not stored: load into a learner built
  /// with the same ones. Loading checks every value (dpb::format_error) and recomputes what the
  /// last solve left, so a loaded learner continues bit-identically.
  template <class Archive>
  void serialize(Archive& ar) {
    ar.check("d", d_);
    ar.check("K", pool_.size());
    ar.check("lambda", options_.lambda);
    ar.check("delta", options_.delta);
    ar.check("S", options_.S);
    ar.check("D", D_);
    ar.check("c_mu", c_mu_);
    ar.check("exact_answers", exact_answers_);
    ar.optional_check("first_batch_seed", options_.first_batch_seed);
    ar.optional_check("normalise_theta", options_.normalise_theta ? std::optional<bool>(true) : std::nullopt);
    ar.value("round", t_);
    ar.value("theta", theta_);
    ar.value("multiplier", multiplier_);
    Eigen::MatrixXd v = design_.matrix();
    ar.value("design", v);
    ar.object("answers", history_);
    ar.value("aged", aged_);
    ar.value("aged_b", aged_model_.b);
    ar.value("aged_Q", aged_model_.Q);
    ar.value("aged_scale", aged_model_.scale);
    ar.object("pool", pool_);
    if constexpr (Archive::loading) restored(std::move(v));
  }

 private:
  static constexpr const char* who = "dpb::preference_bandit";

  /// `ask` after its check of b.
  std::vector<query> choose(Eigen::Index b) {
    constexpr const char* where = "dpb::preference_bandit::ask";
    pool_.refresh();
    const Eigen::MatrixXd& x = pool_.candidates();
    if (x.rows() != d_) detail::fail(where, "the pool's candidates have ", x.rows(), " rows but d = ", d_);
    if (options_.first_batch_seed && t_ == 0) return random_batch(x, b);
    const double a = alpha();
    if (!std::isfinite(a)) throw numerical_error(detail::message(where, "alpha_t = ", a, " at round ", t_));
    const auto& top = ranking_.select(where, x, design_.cholesky(), theta_hat(), a, b);

    std::vector<query> out;
    out.reserve(top.size());
    for (const auto& [score, exploit, j] : top) {
      query q;
      q.index = j;
      q.x = x.col(j);
      q.exploit = exploit;
      q.explore = score - exploit;
      q.score = score;
      q.pair = pool_.pair(j);
      out.push_back(std::move(q));
    }
    return out;
  }

  /// The first batch with `bandit_options::first_batch_seed`: b distinct uniformly random
  /// candidates, score 0, the same for every ask before the first answer.
  std::vector<query> random_batch(const Eigen::MatrixXd& x, Eigen::Index b) const {
    std::mt19937_64 rng(*options_.first_batch_seed);
    std::vector<query> out;
    out.reserve(std::size_t(b));
    for (const Eigen::Index j : detail::random_subset(x.cols(), b, rng)) {
      query q;
      q.index = j;
      q.x = x.col(j);
      q.pair = pool_.pair(j);
      out.push_back(std::move(q));
    }
    return out;
  }

  /// θ̂ rescaled to unit norm for `bandit_options::normalise_theta` (0 stays 0).
  void rescale() {
    if (!options_.normalise_theta) return;
    const double n = theta_.norm();
    unit_theta_ = n > 0.0 ? Eigen::VectorXd(theta_ / n) : theta_;
  }

  static constexpr bool geometric = geometric_discount_scheme<Discount>;

  static double largest_norm(const Eigen::MatrixXd& x) {
    return x.size() == 0 ? 0.0 : x.colwise().norm().maxCoeff();
  }

  /// One round: the newest observation enters the history and V_t; the one reaching the
  /// discount's horizon leaves both (then true).
  bool observe(const Eigen::VectorXd& x, int label) {
    ++t_;
    history_.push(x, double(label));
    const bool expires = static_cast<std::size_t>(history_.size()) > discount_.horizon();
    if (expires) {
      expired_ = history_.queries().col(0);
      history_.pop_oldest();
      if (aged_ > 0) --aged_;  // it was aged; its part of the model weighs below 1e-16 and stays
    }
    design_.add(x, expires ? &expired_ : nullptr, history_);
    return expires;
  }

  /// Eq. (5) after m new answers (`expired`: some observation left at the horizon): the answers
  /// that aged join the model, then projected Newton from the predicted start.
  ///
  /// With weights decay^age the new objective is the old one with its data part scaled by
  /// decay^m, plus the m new terms (minus the expired ones, below 1e-16 when decay < 1), so the
  /// Newton point predicted from the last solve's gradient and Hessian and the new answers alone
  /// (`discounted_mle::predicted_start`) saves the first pass over the history. At θ̂ the model
  /// of the aged answers has the gradient and Hessian of the terms it replaces, so ageing does
  /// not change the prediction. The solution is eq. (5)'s whatever the start.
  void refit(Eigen::Index m, bool expired) {
    if (exact_answers_ != detail::every_answer) age_answers(m);
    fill_weights();
    Eigen::VectorXd start = theta_;
    if constexpr (geometric) {
      if (warm_ && m <= exact_count() && (discount_.decay() < 1.0 || !expired))
        start = estimator_.predicted_start(theta_, warm_gradient_, warm_hessian_,
                                           repeated_product(discount_.decay(), m), summed_queries().rightCols(m),
                                           summed_labels().tail(m), weights_.tail(m));
    }
    const mle_result fit = estimator_.solve(summed_queries(), summed_labels(), weights_, start, scratch_, aged_model_);
    theta_ = fit.theta;
    multiplier_ = fit.multiplier;
    rescale();
    keep_derivatives();
  }

  /// The answers eq. (5) sums one by one: the newest history_.size() − aged_.
  Eigen::Index exact_count() const noexcept { return history_.size() - aged_; }
  auto summed_queries() const { return history_.queries().rightCols(exact_count()); }
  auto summed_labels() const { return history_.labels().tail(exact_count()); }

  /// After m more rounds the model of the aged answers is discounted by decay^m, and each answer
  /// now older than `exact_answers_` joins it (`discounted_mle::age`) at the current θ̂.
  void age_answers(Eigen::Index m) {
    const double decay = detail::decay_of(discount_);
    const Eigen::Index n = history_.size(), first_exact = std::max<Eigen::Index>(0, n - exact_answers_);
    if (first_exact == aged_ && aged_model_.empty()) return;
    if (aged_model_.empty()) aged_model_ = aged_answer_model::zero(d_);
    aged_model_.discount(repeated_product(decay, m));
    for (Eigen::Index s = aged_; s < first_exact; ++s)
      estimator_.age(aged_model_, history_.queries().col(s), history_.labels()(s), std::pow(decay, double(n - 1 - s)),
                     theta_);
    aged_ = first_exact;
  }

  /// f^m by m multiplications, rounded as m rounds of the recursive updates are.
  static double repeated_product(double f, Eigen::Index m) {
    double p = 1.0;
    for (Eigen::Index a = 0; a < m; ++a) p *= f;
    return p;
  }

  /// weights_(s) = w(age of summed answer s), oldest first.
  void fill_weights() {
    const Eigen::Index n = exact_count();
    weights_.resize(n);
    if constexpr (geometric) {  // decay^age by recurrence, as V_t is built
      double w = 1.0;
      for (Eigen::Index s = n - 1; s >= 0; --s, w *= discount_.decay()) weights_(s) = w;
    } else {
      for (Eigen::Index s = 0; s < n; ++s) weights_(s) = discount_.weight(std::size_t(n - 1 - s));
    }
  }

  /// After a solve (or a load), the gradient and Hessian of eq. (5) at θ̂ for the next start.
  void keep_derivatives() {
    if constexpr (geometric) {
      warm_gradient_ = scratch_.gradient();
      warm_hessian_ = estimator_.hessian(summed_queries(), scratch_, aged_model_);
      warm_ = true;
    }
  }

  /// What `tell` changes, kept so that a `tell` that throws can put it back: O(d²), not a copy of
  /// the history (which `observation_history::reserve` lets roll back in place).
  struct rollback {
    std::size_t t;
    observation_history::position answers;
    Eigen::MatrixXd design;
    Eigen::VectorXd theta;
    double multiplier;
    Eigen::Index aged;
    aged_answer_model aged_model;
    bool warm;
    Eigen::VectorXd warm_gradient;
    Eigen::MatrixXd warm_hessian;

    explicit rollback(const preference_bandit& l)
        : t(l.t_), answers(l.history_.where()), design(l.design_.matrix()), theta(l.theta_),
          multiplier(l.multiplier_), aged(l.aged_), aged_model(l.aged_model_), warm(l.warm_),
          warm_gradient(l.warm_gradient_), warm_hessian(l.warm_hessian_) {}

    void restore(preference_bandit& l) const {
      l.t_ = t;
      l.history_.restore(answers);
      l.design_.assign(design);
      l.theta_ = theta;
      l.multiplier_ = multiplier;
      l.aged_ = aged;
      l.aged_model_ = aged_model;
      l.warm_ = warm;
      l.warm_gradient_ = warm_gradient;
      l.warm_hessian_ = warm_hessian;
      l.rescale();
    }
  };

  /// The checks of a loaded state, then what the last solve left, recomputed.
  void restored(Eigen::MatrixXd v) {
    constexpr const char* where = "dpb::preference_bandit::load";
    const Eigen::Index n = history_.size();
    if (history_.dim() != d_) detail::fail_format(where, "the answers have dimension ", history_.dim(), ", not d = ", d_);
    if (t_ < std::size_t(n)) detail::fail_format(where, "round = ", t_, " is below the ", n, " answers kept");
    for (Eigen::Index s = 0; s < n; ++s) {
      if (history_.labels()(s) != 0.0 && history_.labels()(s) != 1.0)
        detail::fail_format(where, "answer ", s, " has label ", history_.labels()(s), ", not 0 or 1");
      if (!(history_.queries().col(s).norm() <= query_bound_))
        detail::fail_format(where, "answer ", s, " has norm ", history_.queries().col(s).norm(), ", beyond the ",
                            query_bound_, " that tell accepts");
    }
    if (theta_.size() != d_ || !theta_.allFinite() || theta_.norm() > options_.S * (1.0 + 1e-12))
      detail::fail_format(where, "theta must hold d = ", d_, " finite entries with norm <= S = ", options_.S);
    if (!(multiplier_ >= 0.0) || !std::isfinite(multiplier_))
      detail::fail_format(where, "multiplier = ", multiplier_, " must be finite and >= 0");
    if (v.rows() != d_ || v.cols() != d_ || !v.allFinite() || (v - v.transpose()).norm() > 1e-12 * v.norm() ||
        Eigen::LLT<Eigen::MatrixXd>(v).info() != Eigen::Success)
      detail::fail_format(where, "design must be a finite symmetric positive-definite ", d_, "x", d_, " matrix");
    if (aged_ != std::max<Eigen::Index>(0, n - exact_answers_))
      detail::fail_format(where, "aged = ", aged_, " does not fit ", n, " answers with exact_answers = ", exact_answers_);
    const bool model = aged_model_.b.size() != 0;
    if (model && (aged_model_.b.size() != d_ || aged_model_.Q.rows() != d_ || aged_model_.Q.cols() != d_ ||
                  !aged_model_.b.allFinite() || !aged_model_.Q.allFinite() || !(aged_model_.scale >= 0.0) ||
                  !std::isfinite(aged_model_.scale)))
      detail::fail_format(where, "the aged answers' model must be d = ", d_, " finite entries, a ", d_, "x", d_,
                          " matrix and a finite scale >= 0");
    if (!model && (aged_model_.Q.size() != 0 || aged_model_.scale != 0.0 || aged_ > 0))
      detail::fail_format(where, "the aged answers' model is empty but aged = ", aged_);
    if (model && ((aged_model_.Q - aged_model_.Q.transpose()).norm() > 1e-12 * aged_model_.Q.norm() ||
                  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(aged_model_.Q, Eigen::EigenvaluesOnly)
                          .eigenvalues()
                          .minCoeff() < -1e-12 * aged_model_.Q.norm()))
      detail::fail_format(where, "the aged answers' Q must be symmetric positive semi-definite");
    if (n == 0 && (theta_.norm() != 0.0 || multiplier_ != 0.0))
      detail::fail_format(where, "theta and multiplier must be 0 before the first answer");
    design_.assign(std::move(v));
    warm_ = false;
    if (n > 0) {  // θ̂ must be eq. (5)'s solution for what was loaded; what the last solve left, recomputed
      fill_weights();
      bool solution = false;
      try {
        solution = estimator_.is_solution(summed_queries(), summed_labels(), weights_, theta_, scratch_, aged_model_);
      } catch (const numerical_error& e) {
        detail::fail_format(where, "eq. (5) cannot be evaluated at the loaded theta: ", e.what());
      }
      if (!solution)
        detail::fail_format(where, "theta is not the solution of eq. (5) for the answers kept (KKT residual ",
                            scratch_.residual(), ")");
      keep_derivatives();
    }
    rescale();
  }

  Pool pool_;
  Discount discount_;
  Radius radius_;
  bandit_options options_;
  Link link_;
  Eigen::Index d_;
  double D_;
  double c_mu_;
  std::size_t t_ = 0;
  Eigen::Index exact_answers_;  // answers summed one by one in eq. (5); detail::every_answer: all
  double query_bound_ = 0.0;    // the largest ‖X‖ that tell accepts
  observation_history history_;
  design_matrix<Discount> design_;
  discounted_mle<Link> estimator_;
  Eigen::VectorXd theta_;
  Eigen::VectorXd unit_theta_;  // θ̂ / ‖θ̂‖ with options_.normalise_theta
  double multiplier_ = 0.0;
  // The oldest aged_ answers of history_ enter eq. (5) through aged_model_ (see age_answers).
  Eigen::Index aged_ = 0;
  aged_answer_model aged_model_;
  // Scratch reused across calls, so neither ask nor tell allocates per candidate or answer.
  detail::ucb_top_b ranking_;
  Eigen::VectorXd expired_;
  Eigen::VectorXd weights_;
  typename discounted_mle<Link>::workspace scratch_;
  // Gradient and Hessian of eq. (5) at θ̂ over the current history, for the next warm start.
  bool warm_ = false;
  Eigen::VectorXd warm_gradient_;
  Eigen::MatrixXd warm_hessian_;
};

/// The paper's DPB: logistic link, geometric discount, Theorem 1's radius, pairs of trajectories.
using discounted_bandit = preference_bandit<>;

}  // namespace dpb
