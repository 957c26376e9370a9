#pragma once
/// \file
/// `dpb::preference_bandit`: Algorithm 1, the discounted preference bandit, from four policies.

#include <dpb/core/concepts.hpp>
#include <dpb/core/design_matrix.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/estimator.hpp>
#include <dpb/core/geometric_discount.hpp>
#include <dpb/core/history.hpp>
#include <dpb/core/logistic_link.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/query.hpp>
#include <dpb/core/theorem1_radius.hpp>
#include <dpb/detail/check_answers.hpp>
#include <dpb/io/state_format.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <istream>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dpb {

/// The constants of Algorithm 1 that are not policies.
struct bandit_options {
  double lambda = 1.0;          ///< λ > 0, the regulariser of eq. (5) and V_0 = λI
  double delta = 0.1;           ///< δ ∈ (0, 1), Theorem 1 holds with probability 1 − δ
  double S = 1.0;               ///< S > 0, the bound ‖θ*‖ ≤ S and the constraint of eq. (5)
  std::optional<double> D = std::nullopt;     ///< D > 0, the bound ‖X‖ ≤ D; default: the largest ‖X‖ of the pool
  std::optional<double> c_mu = std::nullopt;  ///< c_μ > 0 of Definition 1; default: the link's min_slope(S·D)
  /// Eq. (5) sums the newest `exact_answers` answers one by one. An older answer, whose weight is
  /// then below γ^exact_answers, enters as the second-order Taylor model of its term at the θ̂ of
  /// the round it aged out, discounted on from there; so `tell` costs O(exact_answers · d²)
  /// however long the learner runs. Needs a discount with decay γ < 1. Default for such a
  /// discount: the first age a with γ^a < 10⁻⁴ (917 for γ = 0.99, 2·N(γ) = 922), so the modelled
  /// answers hold less than 10⁻⁴ of the weight; every answer otherwise. A value at or beyond the
  /// discount's horizon sums every answer that carries weight. docs/theory.md bounds the effect
  /// on θ̂.
  std::optional<std::size_t> exact_answers = std::nullopt;
};

namespace detail {

/// Candidates scored together by eq. (4)'s tile kernels, one per vector lane.
inline constexpr int ucb_lanes = 8;

/// Eq. (4) over `tiles` consecutive tiles of `ucb_lanes` candidates starting at `x` (d × lanes
/// per tile, column-major): e = Xᵀθ̂ and q = ‖L⁻¹X‖² (V = LLᵀ) by forward substitution with the
/// candidates in the inner (vector) dimension, so a tile stays in registers and every lane does
/// the same arithmetic (equal candidates get equal scores wherever they sit). `lower` holds the
/// strictly lower rows of L packed (row i at offset i(i − 1)/2), `inv_diag` the reciprocals of
/// its diagonal. A tile where α√q < τ − |e| in every lane, tested in squares as α²q < r·|r| with
/// r = τ − |e|, is passed over; for the others `contend(tile, e, q)` returns the new τ.
/// Returns Σ (e + q), which is not finite if a candidate is not, even one passed over.
/// D > 0 fixes d at compile time. Vectorised by Eigen for the instruction set compiled for.
template <int D, class Contend>
double ucb_scan_portable(Eigen::Index d, const double* x, Eigen::Index tiles, const double* lower,
                         const double* inv_diag, const double* theta, double alpha2, double& tau, Contend&& contend) {
  if constexpr (D > 0) d = D;
  using lanes = Eigen::Array<double, ucb_lanes, 1>;
  using stride = Eigen::InnerStride<(D > 0 ? D : Eigen::Dynamic)>;
  Eigen::Array<double, ucb_lanes, (D > 0 ? D : Eigen::Dynamic)> y(ucb_lanes, d);
  lanes guard = lanes::Zero();
  alignas(64) double e_out[ucb_lanes], q_out[ucb_lanes];
  for (Eigen::Index t = 0; t < tiles; ++t, x += ucb_lanes * d) {
    lanes e = lanes::Zero(), q = lanes::Zero();
    const double* li = lower;
    for (Eigen::Index i = 0; i < d; li += i, ++i) {
      lanes acc = Eigen::Map<const lanes, 0, stride>(x + i, ucb_lanes, 1, stride(d));
      e += theta[i] * acc;
      for (Eigen::Index k = 0; k < i; ++k) acc -= li[k] * y.col(k);
      acc *= inv_diag[i];
      y.col(i) = acc;
      q += acc.square();
    }
    guard += e + q;
    const lanes r = tau - e.abs();
    if ((alpha2 * q - r * r.abs()).maxCoeff() < 0.0) continue;
    lanes::Map(e_out) = e;
    lanes::Map(q_out) = q;
    tau = contend(t, e_out, q_out);
  }
  return guard.sum();
}

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX2__)
#define DPB_UCB_AVX2_DISPATCH 1
/// Four doubles in one AVX register (GCC/Clang vector extension).
typedef double ucb_v4 __attribute__((vector_size(32)));

/// `ucb_scan_portable` for a build without AVX2 running on a processor with it: the same
/// operations in the same order on 256-bit registers (no fused multiply-add, so the results are
/// bit-identical to the portable kernel's), selected at run time by `ucb_scan`.
template <int D, class Contend>
__attribute__((target("avx2"))) double ucb_scan_avx2(Eigen::Index d, const double* x, Eigen::Index tiles,
                                                     const double* lower, const double* inv_diag,
                                                     const double* theta, double alpha2, double& tau,
                                                     Contend&& contend) {
  if constexpr (D > 0) d = D;
  ucb_v4 fixed[D > 0 ? 2 * D : 1];
  std::vector<double> scratch(D > 0 ? 0 : std::size_t(8 * d + 4));  // L⁻¹X of a tile, 32-byte aligned below
  void* raw = scratch.data();
  std::size_t space = scratch.size() * sizeof(double);
  ucb_v4* y = D > 0 ? fixed : static_cast<ucb_v4*>(std::align(32, std::size_t(8 * d) * sizeof(double), raw, space));
  ucb_v4 guard0 = {}, guard1 = {};
  alignas(64) double e_out[ucb_lanes], q_out[ucb_lanes];
  for (Eigen::Index t = 0; t < tiles; ++t, x += ucb_lanes * d) {
    ucb_v4 e0 = {}, e1 = {}, q0 = {}, q1 = {};
    const double* li = lower;
    for (Eigen::Index i = 0; i < d; li += i, ++i) {
      ucb_v4 a0 = {x[i], x[d + i], x[2 * d + i], x[3 * d + i]};
      ucb_v4 a1 = {x[4 * d + i], x[5 * d + i], x[6 * d + i], x[7 * d + i]};
      e0 += theta[i] * a0;
      e1 += theta[i] * a1;
      for (Eigen::Index k = 0; k < i; ++k) {
        a0 -= li[k] * y[2 * k];
        a1 -= li[k] * y[2 * k + 1];
      }
      a0 *= inv_diag[i];
      a1 *= inv_diag[i];
      y[2 * i] = a0;
      y[2 * i + 1] = a1;
      q0 += a0 * a0;
      q1 += a1 * a1;
    }
    guard0 += e0 + q0;
    guard1 += e1 + q1;
    const ucb_v4 r0 = tau - (e0 < 0 ? -e0 : e0), r1 = tau - (e1 < 0 ? -e1 : e1);
    const ucb_v4 m0 = alpha2 * q0 - r0 * (r0 < 0 ? -r0 : r0), m1 = alpha2 * q1 - r1 * (r1 < 0 ? -r1 : r1);
    const auto below = (m0 < 0) & (m1 < 0);
    if (below[0] && below[1] && below[2] && below[3]) continue;
    for (int l = 0; l < 4; ++l) {
      e_out[l] = e0[l];
      e_out[l + 4] = e1[l];
      q_out[l] = q0[l];
      q_out[l + 4] = q1[l];
    }
    tau = contend(t, e_out, q_out);
  }
  double guard = 0.0;
  for (int l = 0; l < 4; ++l) guard += guard0[l] + guard1[l];
  return guard;
}
#endif

/// `ucb_scan_portable`, or its AVX2 twin when the build lacks AVX2 and the processor has it.
template <int D, class Contend>
double ucb_scan(Eigen::Index d, const double* x, Eigen::Index tiles, const double* lower, const double* inv_diag,
                const double* theta, double alpha2, double& tau, Contend&& contend) {
#ifdef DPB_UCB_AVX2_DISPATCH
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return ucb_scan_avx2<D>(d, x, tiles, lower, inv_diag, theta, alpha2, tau, contend);
#endif
  return ucb_scan_portable<D>(d, x, tiles, lower, inv_diag, theta, alpha2, tau, contend);
}

}  // namespace detail

/// The discounted preference bandit (Algorithm 1). `ask(b)` picks the top-b candidates of the
/// pool by the absolute UCB of eq. (4), `|Xᵀθ̂| + α_t ‖X‖_{V_t⁻¹}`; `tell` adds each answered
/// query as one round to V_t and re-solves eq. (5).
///
/// Policies: `Link` (μ, eq. (3)), `Discount` (the weights of V_t and eq. (5)), `Radius` (α_t),
/// `Pool` (the candidate set). Satisfies `preference_learner`.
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
        options_(validated(options)), link_(std::move(link)), d_(pool_.dim()),
        D_(options_.D ? *options_.D : largest_norm(pool_.candidates())),
        c_mu_(options_.c_mu ? *options_.c_mu : link_.min_slope(options_.S * D_)),
        window_(exact_window(discount_, options_)), history_(d_), design_(d_, options_.lambda, discount_),
        estimator_(link_, options_.lambda, options_.S), theta_(Eigen::VectorXd::Zero(d_)) {
    if (d_ < 1 || pool_.size() < 1)
      detail::fail(who, "the pool is ", d_, "x", pool_.size(), " but must not be empty");
    if (!(D_ > 0.0) || !std::isfinite(D_))
      detail::fail(who, "D = ", D_, " must be finite and > 0 (the largest ‖X‖ of the pool when not given)");
    if (!(c_mu_ > 0.0) || !std::isfinite(c_mu_))
      detail::fail(who, "c_mu = ", c_mu_, " must be finite and > 0 (S·D = ", options_.S * D_, ")");
  }

  /// The top-b queries by eq. (4), best first; ties go to the lower pool index.
  /// Calls `pool().refresh()` first, so a resampling pool offers fresh candidates.
  std::vector<query> ask(Eigen::Index b) {
    pool_.refresh();
    const Eigen::Index k = pool_.size();
    if (b < 1 || b > k) detail::fail("dpb::preference_bandit::ask", "b = ", b, " must be in [1, K = ", k, "]");
    const Eigen::MatrixXd& x = pool_.candidates();
    if (x.rows() != d_)
      detail::fail("dpb::preference_bandit::ask", "the pool's candidates have ", x.rows(), " rows but d = ", d_);
    const double a = alpha();
    factor(design_.cholesky());

    // Eq. (4) tile by tile, the dimension fixed at compile time where it is small.
    top_.clear();
    switch (d_) {
      case 1: score_all<1>(x, a, b); break;
      case 2: score_all<2>(x, a, b); break;
      case 3: score_all<3>(x, a, b); break;
      case 4: score_all<4>(x, a, b); break;
      case 5: score_all<5>(x, a, b); break;
      case 6: score_all<6>(x, a, b); break;
      case 7: score_all<7>(x, a, b); break;
      case 8: score_all<8>(x, a, b); break;
      default: score_all<0>(x, a, b); break;
    }
    std::sort_heap(top_.begin(), top_.end(), better);

    std::vector<query> out;
    out.reserve(top_.size());
    for (const auto& [score, exploit, j] : top_) {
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

  /// Adds the answers: label 1 if the person preferred A (X = Φ_A − Φ_B), 0 if B. Each query is
  /// one round (V_t updated in turn); eq. (5) is solved once at the end, warm-started from θ̂.
  void tell(std::span<const query> queries, std::span<const int> labels) {
    detail::check_answers("dpb::preference_bandit::tell", queries, labels, d_);
    bool expired = false;
    for (std::size_t i = 0; i < queries.size(); ++i) expired |= observe(queries[i].x, labels[i]);
    refit(Eigen::Index(queries.size()), expired);
  }

  void tell(const query& q, int label) { tell(std::span<const query>(&q, 1), std::span<const int>(&label, 1)); }

  /// θ̂_t of eq. (5); 0 before the first answer.
  const Eigen::VectorXd& theta_hat() const noexcept { return theta_; }
  /// V_t = Σ_{a<t} w(a) X Xᵀ + λI.
  const Eigen::MatrixXd& design() const noexcept { return design_.matrix(); }
  /// α_t of the radius policy at the current round t.
  double alpha() const { return radius_.alpha(radius_in()); }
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
  double D() const noexcept { return D_; }
  const bandit_options& options() const noexcept { return options_; }
  const Pool& pool() const noexcept { return pool_; }
  const Discount& discount() const noexcept { return discount_; }
  const Radius& radius() const noexcept { return radius_; }
  /// The observations that still carry weight (oldest first).
  const observation_history& history() const noexcept { return history_; }
  /// How many of the newest answers eq. (5) sums one by one (see `bandit_options::exact_answers`).
  std::size_t exact_answers() const noexcept { return std::size_t(window_); }
  /// The Taylor model of the older answers that eq. (5) adds (empty while there are none).
  const quadratic_term& modelled_answers() const noexcept { return folded_terms_; }

  /// Writes the whole learner state (format: docs/state-format.md). A learner built with the same
  /// pool and policies that `load`s it continues bit-identically.
  void save(std::ostream& out) const {
    io::state_writer w("preference_bandit");
    w.field("dim", d_);
    w.field("pool_size", pool_.size());
    w.field("round", t_);
    w.real("lambda", options_.lambda);
    w.real("delta", options_.delta);
    w.real("S", options_.S);
    w.real("D", D_);
    w.real("c_mu", c_mu_);
    w.real("multiplier", multiplier_);
    w.reals("theta", theta_);
    w.reals("design", design_.matrix().reshaped());
    w.field("history", history_.size());
    for (Eigen::Index s = 0; s < history_.size(); ++s) {
      w.reals("x", history_.queries().col(s));
      w.real("r", history_.labels()(s));
    }
    w.field("modelled", folded_);
    if (!folded_terms_.empty()) {
      w.reals("model_b", folded_terms_.b);
      w.reals("model_Q", folded_terms_.Q.reshaped());
      w.real("model_scale", folded_terms_.scale);
    }
    if constexpr (requires(const Pool& p, std::ostream& o) { p.save_state(o); }) {
      std::ostringstream pool_state;
      pool_.save_state(pool_state);
      w.text("pool", pool_state.str());
    }
    w.finish(out);
  }

  /// Restores a state written by `save`. Throws dpb::format_error for a truncated, corrupt or
  /// other-version state, and dpb::invalid_argument when it belongs to a different learner
  /// (dimension, pool size or options differ). On error the learner is unchanged.
  void load(std::istream& in) {
    constexpr const char* where = "dpb::preference_bandit::load";
    io::state_reader r(in, "preference_bandit");
    const auto dim = r.integer("dim");
    const auto k = r.integer("pool_size");
    if (dim != d_ || k != pool_.size())
      detail::fail(where, "the state is for d = ", dim, ", K = ", k, " but this learner has d = ", d_, ", K = ",
                   pool_.size());
    const auto t = static_cast<std::size_t>(r.integer("round"));
    const double lambda = r.real("lambda"), delta = r.real("delta"), S = r.real("S"), D = r.real("D"),
                 c_mu = r.real("c_mu");
    if (lambda != options_.lambda || delta != options_.delta || S != options_.S || D != D_ || c_mu != c_mu_)
      detail::fail(where, "the state was saved with lambda = ", lambda, ", delta = ", delta, ", S = ", S,
                   ", D = ", D, ", c_mu = ", c_mu, "; this learner has ", options_.lambda, ", ", options_.delta,
                   ", ", options_.S, ", ", D_, ", ", c_mu_);
    const double multiplier = r.real("multiplier");
    const Eigen::VectorXd theta = r.reals("theta", d_);
    Eigen::MatrixXd v = r.reals("design", d_ * d_).reshaped(d_, d_);
    const auto n = r.integer("history");
    observation_history history(d_);
    for (Eigen::Index s = 0; s < n; ++s) {
      const Eigen::VectorXd x = r.reals("x", d_);
      history.push(x, r.real("r"));
    }
    const auto modelled = r.integer("modelled");
    if (modelled != std::max<Eigen::Index>(0, n - window_))
      detail::fail(where, "the state models ", modelled, " of its ", n, " answers but this learner sums the newest ",
                   window_, " exactly (bandit_options::exact_answers differs)");
    quadratic_term model;
    if (modelled > 0) {
      model.b = r.reals("model_b", d_);
      model.Q = r.reals("model_Q", d_ * d_).reshaped(d_, d_);
      model.scale = r.real("model_scale");
    }
    Pool pool = pool_;
    if constexpr (requires(Pool& p, std::istream& i) { p.load_state(i); }) {
      std::istringstream pool_state(r.text("pool"));
      pool.load_state(pool_state);
    }
    r.finish();
    pool_ = std::move(pool);
    t_ = t;
    multiplier_ = multiplier;
    theta_ = theta;
    design_.assign(std::move(v));
    history_ = std::move(history);
    folded_ = modelled;
    folded_terms_ = std::move(model);
    warm_ = false;
    if constexpr (detail::geometric_weights<Discount>) {
      if (history_.size() > 0) {  // what the last solve left, recomputed: the learner continues bit-identically
        fill_weights();
        estimator_.evaluate(summed_queries(), summed_labels(), weights_, theta_, solve_scratch_, folded_terms_);
        keep_derivatives();
      }
    }
  }

 private:
  static constexpr const char* who = "dpb::preference_bandit";

  static bandit_options validated(const bandit_options& o) {
    if (!(o.lambda > 0.0) || !std::isfinite(o.lambda)) detail::fail(who, "lambda = ", o.lambda, " must be finite and > 0");
    if (!(o.delta > 0.0 && o.delta < 1.0)) detail::fail(who, "delta = ", o.delta, " must be in (0, 1)");
    if (!(o.S > 0.0) || !std::isfinite(o.S)) detail::fail(who, "S = ", o.S, " must be finite and > 0");
    if (o.D && (!(*o.D > 0.0) || !std::isfinite(*o.D))) detail::fail(who, "D = ", *o.D, " must be finite and > 0");
    if (o.c_mu && (!(*o.c_mu > 0.0) || !std::isfinite(*o.c_mu)))
      detail::fail(who, "c_mu = ", *o.c_mu, " must be finite and > 0");
    if (o.exact_answers && *o.exact_answers < 1)
      detail::fail(who, "exact_answers = ", *o.exact_answers, " must be >= 1");
    return o;
  }

  /// The first age a at which decay^a < 10⁻⁴: the default of `bandit_options::exact_answers`.
  static std::size_t modelled_age(double decay) {
    return static_cast<std::size_t>(std::ceil(std::log(1e-4) / std::log(decay)));
  }

  /// The newest answers eq. (5) sums one by one (`bandit_options::exact_answers`).
  static Eigen::Index exact_window(const Discount& discount, const bandit_options& o) {
    constexpr auto all = std::numeric_limits<Eigen::Index>::max();
    double decay = 1.0;
    if constexpr (detail::geometric_weights<Discount>) decay = discount.decay();
    if (!(decay < 1.0)) {
      if (o.exact_answers)
        detail::fail(who, "exact_answers = ", *o.exact_answers,
                     " needs a discount with decay < 1 (this one keeps every weight, so a model of old answers would "
                     "never fade)");
      return all;
    }
    const std::size_t n = o.exact_answers ? *o.exact_answers : modelled_age(decay);
    return n >= std::size_t(all) ? all : Eigen::Index(n);
  }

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
      if (folded_ > 0) --folded_;  // it was modelled; its model term weighs below 1e-16 and stays
    }
    design_.add(x, expires ? &expired_ : nullptr, history_);
    return expires;
  }

  /// Re-solves eq. (5) over the history after `m` new answers (`expired`: some observation
  /// left at the horizon), warm-started.
  ///
  /// With weights decay^age the new objective is the old one with its data part scaled by
  /// decay^m, plus the m new terms (and minus the expired ones, negligible when decay < 1: they
  /// weigh below 1e-16). So the gradient and Hessian at θ̂ follow from those the last solve left
  /// (kept in `warm_gradient_`, `warm_hessian_`) and the m new observations alone, and the
  /// start is the Newton point they give: the first Newton step at O(m d²) rather than a pass
  /// over the history. The solution is eq. (5)'s whatever the start; the start saves one pass.
  ///
  /// Answers that age past `window_` are modelled first (see `model_aged`); at θ̂ the model has
  /// the same gradient and Hessian as the terms it replaces, so the predicted start is unchanged.
  void refit(Eigen::Index m, bool expired) {
    model_aged(m);
    const Eigen::Index n = history_.size() - folded_;
    fill_weights();
    Eigen::VectorXd start = theta_;
    if constexpr (detail::geometric_weights<Discount>) {
      if (warm_ && m <= n && (discount_.decay() < 1.0 || !expired)) start = predicted_start(m);
    }
    const mle_result fit =
        estimator_.solve(summed_queries(), summed_labels(), weights_, start, solve_scratch_, folded_terms_);
    theta_ = fit.theta;
    multiplier_ = fit.multiplier;
    keep_derivatives();
  }

  /// The answers eq. (5) sums one by one: the newest history_.size() − folded_.
  auto summed_queries() const { return history_.queries().rightCols(history_.size() - folded_); }
  auto summed_labels() const { return history_.labels().tail(history_.size() - folded_); }

  /// After m more rounds: the model of the older answers is discounted by decay^m, and each
  /// answer now older than `window_` joins it as the second-order Taylor model of its term
  /// w [m(Xᵀθ) − R Xᵀθ] at θ̂ (z = Xᵀθ̂, c = w(μ(z) − R), h = w μ̇(z)):
  /// b += (c − h z) X, Q += h X Xᵀ, so that the model's gradient is b + Qθ.
  /// Only a discount with decay < 1 has a finite window_ (see `exact_window`).
  void model_aged(Eigen::Index m) {
    if constexpr (detail::geometric_weights<Discount>) {
      if (window_ != std::numeric_limits<Eigen::Index>::max()) model_aged_by(m, discount_.decay());
    }
  }

  void model_aged_by(Eigen::Index m, double decay) {
    const Eigen::Index n = history_.size(), first_summed = std::max<Eigen::Index>(0, n - window_);
    if (first_summed == folded_ && folded_terms_.empty()) return;
    if (folded_terms_.empty()) folded_terms_ = quadratic_term::zero(d_);
    const double scale = repeated_product(decay, m);
    folded_terms_.b *= scale;
    folded_terms_.Q *= scale;
    folded_terms_.scale *= scale;
    for (Eigen::Index s = folded_; s < first_summed; ++s) {
      const auto x = history_.queries().col(s);
      const double w = std::pow(decay, double(n - 1 - s));
      const double z = x.dot(theta_), c = w * (link_.mean(z) - history_.labels()(s)), h = w * link_.slope(z);
      folded_terms_.b.noalias() += (c - h * z) * x;
      folded_terms_.Q.noalias() += h * x * x.transpose();
      folded_terms_.scale += w * x.norm();
    }
    folded_ = first_summed;
  }

  /// f^m by m multiplications, rounded as m rounds of the recursive updates are.
  static double repeated_product(double f, Eigen::Index m) {
    double p = 1.0;
    for (Eigen::Index a = 0; a < m; ++a) p *= f;
    return p;
  }

  /// weights_(s) = w(age of summed answer s), oldest first.
  void fill_weights() {
    const Eigen::Index n = history_.size() - folded_;
    weights_.resize(n);
    if constexpr (detail::geometric_weights<Discount>) {  // decay^age by recurrence, as V_t is built
      double w = 1.0;
      for (Eigen::Index s = n - 1; s >= 0; --s, w *= discount_.decay()) weights_(s) = w;
    } else {
      for (Eigen::Index s = 0; s < n; ++s) weights_(s) = discount_.weight(std::size_t(n - 1 - s));
    }
  }

  /// After a solve (or a load), the gradient and Hessian of eq. (5) at θ̂ for the next start.
  void keep_derivatives() {
    if constexpr (detail::geometric_weights<Discount>) {
      warm_gradient_ = solve_scratch_.gradient();
      warm_hessian_ = estimator_.hessian(summed_queries(), solve_scratch_, folded_terms_);
      warm_ = true;
    }
  }

  /// The Newton point at θ̂ of the objective after the m newest observations (see `refit`);
  /// weights_ covers the summed answers, the newest last.
  Eigen::VectorXd predicted_start(Eigen::Index m) const {
    const double scale = repeated_product(discount_.decay(), m);
    const double lambda = options_.lambda;
    Eigen::VectorXd g = scale * (warm_gradient_ - lambda * theta_) + lambda * theta_;
    Eigen::MatrixXd h = scale * warm_hessian_;
    h.diagonal().array() += (1.0 - scale) * lambda;
    for (Eigen::Index a = 0; a < m; ++a) {
      const Eigen::Index s = history_.size() - 1 - a;
      const auto x = history_.queries().col(s);
      const double z = x.dot(theta_), w = weights_(weights_.size() - 1 - a);
      g += w * (link_.mean(z) - history_.labels()(s)) * x;
      h.noalias() += (w * link_.slope(z)) * x * x.transpose();
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(h);
    if (llt.info() != Eigen::Success) return theta_;
    return theta_ - llt.solve(g);
  }

  /// V_t = LLᵀ as the tile kernels read it: the strictly lower rows of L packed (row i at
  /// offset i(i − 1)/2) and the reciprocals of its diagonal.
  void factor(const Eigen::LLT<Eigen::MatrixXd>& llt) {
    const Eigen::MatrixXd& l = llt.matrixLLT();  // L in the lower triangle
    lower_.resize(std::size_t(d_ * (d_ - 1) / 2));
    inv_diag_.resize(std::size_t(d_));
    for (Eigen::Index i = 0; i < d_; ++i) {
      inv_diag_[std::size_t(i)] = 1.0 / l(i, i);
      for (Eigen::Index k = 0; k < i; ++k) lower_[std::size_t(i * (i - 1) / 2 + k)] = l(i, k);
    }
  }

  /// Eq. (4) over every candidate into the top-b heap, by `detail::ucb_scan`: a tile that cannot
  /// beat τ, the worst kept score lowered by a relative 1e-10 (far above rounding, so no
  /// candidate that would enter is lost), costs no square root; in the others only the lanes
  /// that may enter get their exact score. The last, partial tile is zero-padded so it goes
  /// through the same arithmetic.
  template <int D>
  void score_all(const Eigen::MatrixXd& x, double alpha, Eigen::Index b) {
    constexpr Eigen::Index w = detail::ucb_lanes;
    const Eigen::Index k = x.cols(), full = k / w;
    const double alpha2 = alpha * alpha;
    double tau = -std::numeric_limits<double>::infinity(), guard = 0.0;
    auto scan = [&](const double* first, Eigen::Index tiles, Eigen::Index j0, Eigen::Index n) {
      auto contend = [&](Eigen::Index t, const double* e, const double* q) {
        for (Eigen::Index l = 0; l < std::min(w, n - t * w); ++l) {
          const double exploit = std::abs(e[l]), r = tau - exploit;
          if (alpha2 * q[l] < r * std::abs(r)) continue;  // this lane cannot enter
          const double s = exploit + alpha * std::sqrt(q[l]);
          if (!std::isfinite(s)) non_finite(j0 + t * w + l, s);
          offer(b, {s, exploit, j0 + t * w + l});
          if (static_cast<Eigen::Index>(top_.size()) == b) tau = top_.front().score * (1.0 - 1e-10);
        }
        return tau;
      };
      guard += detail::ucb_scan<D>(d_, first, tiles, lower_.data(), inv_diag_.data(), theta_.data(), alpha2, tau,
                                   contend);
    };
    scan(x.data(), full, 0, full * w);
    if (full * w < k) {
      tail_.setZero(d_, w);
      tail_.leftCols(k - full * w) = x.rightCols(k - full * w);
      scan(tail_.data(), 1, full * w, k - full * w);
    }
    if (!std::isfinite(guard)) {  // a non-finite candidate, or only a sum that overflowed
      const auto l = design_.cholesky().matrixL();
      for (Eigen::Index j = 0; j < k; ++j) {
        const double s = std::abs(x.col(j).dot(theta_)) + alpha * l.solve(x.col(j)).norm();
        if (!std::isfinite(s)) non_finite(j, s);
      }
    }
  }

  [[noreturn]] static void non_finite(Eigen::Index j, double s) {
    detail::fail("dpb::preference_bandit::ask", "candidate ", j, " has score ", s, " (non-finite entries in the pool?)");
  }

  struct scored {
    double score;
    double exploit;
    Eigen::Index index;
  };
  /// Strict order of the ranking: higher score first, then the lower index.
  static bool better(const scored& l, const scored& r) noexcept {
    return l.score > r.score || (l.score == r.score && l.index < r.index);
  }
  /// Keeps the b best offers in a heap whose top is the worst kept.
  void offer(Eigen::Index b, scored s) {
    if (static_cast<Eigen::Index>(top_.size()) < b) {
      top_.push_back(s);
      std::push_heap(top_.begin(), top_.end(), better);
    } else if (better(s, top_.front())) {
      std::pop_heap(top_.begin(), top_.end(), better);
      top_.back() = s;
      std::push_heap(top_.begin(), top_.end(), better);
    }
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
  Eigen::Index window_;  // answers summed one by one in eq. (5); max(): all
  observation_history history_;
  design_matrix<Discount> design_;
  discounted_mle<Link> estimator_;
  Eigen::VectorXd theta_;
  double multiplier_ = 0.0;
  // The oldest folded_ answers of history_ enter eq. (5) through folded_terms_ (see model_aged).
  Eigen::Index folded_ = 0;
  quadratic_term folded_terms_;
  // Scratch reused across calls, so ask allocates nothing per candidate.
  std::vector<scored> top_;
  std::vector<double> lower_;
  std::vector<double> inv_diag_;
  Eigen::MatrixXd tail_;
  Eigen::VectorXd expired_;
  Eigen::VectorXd weights_;
  typename discounted_mle<Link>::workspace solve_scratch_;
  // Gradient and Hessian of eq. (5) at θ̂ over the current history, for the next warm start.
  bool warm_ = false;
  Eigen::VectorXd warm_gradient_;
  Eigen::MatrixXd warm_hessian_;
};

/// The paper's DPB: logistic link, geometric discount, Theorem 1's radius, pairs of trajectories.
using discounted_bandit = preference_bandit<>;

}  // namespace dpb
