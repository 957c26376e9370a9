#pragma once
/// \file
/// The four policy concepts of `preference_bandit` and the `preference_learner` concept that DPB
/// and every baseline model. A concept names a role; its models name what they are.

#include <dpb/core/query.hpp>

#include <Eigen/Core>

#include <concepts>
#include <cstddef>
#include <istream>
#include <optional>
#include <ostream>
#include <span>
#include <vector>

namespace dpb {

/// Link function of the preference model: P(A ≻ B) = mean(Xᵀθ), eq. (3).
/// Requires: `mean(x)` = μ(x), increasing, with μ(−x) = 1 − μ(x); `slope(x)` = μ̇(x) > 0;
/// `potential(x)` = m(x) with m' = μ (the convex term of eq. (5)); `min_slope(r)` =
/// inf_{|x| ≤ r} μ̇(x), the c_μ of Definition 1 for r = S·D. Laws the compiler cannot check
/// (monotone, symmetric, m' = μ) are tested in tests/core/link_test.cpp.
/// Optional, for speed (eq. (5)'s solver uses each when present, the scalar members otherwise):
/// `mean_and_slope(x)` → std::pair(μ(x), μ̇(x)) sharing work; `mean_and_slope(z, mean, slope)`
/// filling two Eigen::ArrayXd from an Eigen array z; `potential(z)` → Eigen::ArrayXd of m(z)
/// for an Eigen array z. Each must agree with the scalar members.
/// Models: logistic_link (the paper's, with all three), probit_link.
template <class L>
concept link_function = requires(const L& l, double x) {
  { l.mean(x) } -> std::convertible_to<double>;
  { l.slope(x) } -> std::convertible_to<double>;
  { l.potential(x) } -> std::convertible_to<double>;
  { l.min_slope(x) } -> std::convertible_to<double>;
};

/// How much an observation of age a (0 = the newest) weighs in V_t and in eq. (5).
/// Requires: `weight(a)` in [0, 1] with weight(0) = 1, non-increasing in a;
/// `effective_memory()` = N(γ) of Definition 2 (the window over which θ* must hold still);
/// `weight_sum(t)` = Σ_{a<t} weight(a) (enters α_t through log det V_t);
/// `tail_weight()` = Σ_{a ≥ N} weight(a) (the drift-bias factor of Lemma A1; 0 when nothing
/// older than N counts); `horizon()` = the age from which every weight is (numerically) zero,
/// so older observations may be forgotten.
/// Refined by `geometric_discount_scheme` (weights decay()^a).
/// Models: geometric_discount (the paper's), no_discount, sliding_window.
template <class T>
concept discount_scheme = requires(const T& d, std::size_t age) {
  { d.weight(age) } -> std::convertible_to<double>;
  { d.effective_memory() } -> std::convertible_to<std::size_t>;
  { d.weight_sum(age) } -> std::convertible_to<double>;
  { d.tail_weight() } -> std::convertible_to<double>;
  { d.horizon() } -> std::convertible_to<std::size_t>;
};

/// A `discount_scheme` whose weights are powers of one factor: weight(a) = decay()^a for
/// a < horizon() (0 beyond), decay() in (0, 1]. The bandit then updates V_t recursively
/// (V ← γV + XXᵀ + (1 − γ)λI) instead of re-summing it, predicts the next Newton start of eq. (5)
/// from the last one, and (for decay() < 1) models the aged answers of
/// `bandit_options::exact_answers`; a scheme without decay() gets the general, re-summing path.
/// Models: geometric_discount (decay γ), no_discount (decay 1), sliding_window (decay 1 up to W).
template <class T>
concept geometric_discount_scheme = discount_scheme<T> && requires(const T& d) {
  { d.decay() } -> std::convertible_to<double>;
};

/// What a confidence radius may depend on at round t (Theorem 1's ingredients).
struct radius_inputs {
  std::size_t t = 0;         ///< rounds answered so far
  Eigen::Index d = 0;        ///< feature dimension
  double lambda = 1.0;       ///< regulariser λ of eq. (5)
  double delta = 0.1;        ///< failure probability δ
  double S = 1.0;            ///< bound on ‖θ*‖ (Assumption 1)
  double D = 1.0;            ///< bound on ‖X‖ (Assumption 1)
  double c_mu = 0.25;        ///< c_μ of Definition 1
  double weight_sum = 0.0;   ///< Σ_{a<t} w(a) of the discount
  double tail_weight = 0.0;  ///< Σ_{a≥N(γ)} w(a) of the discount
};

/// The width α_t of the exploration term of eq. (4).
/// Requires: `alpha(in)` ≥ 0 for every valid `radius_inputs`.
/// Refined by `design_aware_radius` (a radius that also reads the learner's design).
/// Models: theorem1_radius (α_t as Theorem 1 prints it), design_radius, constant_radius, scaled<R>.
template <class R>
concept confidence_radius = requires(const R& r, const radius_inputs& in) {
  { r.alpha(in) } -> std::convertible_to<double>;
};

/// What a `design_aware_radius` reads of the learner's design at round t, beyond
/// `radius_inputs` (proofs/design_radius.md). With weights w(a) of the discount over the answers
/// kept, N = effective_memory() and V_t the design matrix of eq. (4):
struct design_statistics {
  /// ln det(Ṽ_t / λ), Ṽ_t = Σ_a w(a)² X Xᵀ + λI (the squared-weight design of the noise bound).
  double log_det_squared = 0.0;
  /// λ_min(V_t) (≥ λ).
  double min_eigenvalue = 1.0;
  /// λ_max(V_t^{-1/2} V^old_t V_t^{-1/2}) ∈ [0, 1], V^old_t = Σ_{a ≥ N} w(a) X Xᵀ: how much of
  /// V_t the answers older than N make up in the direction where they weigh most.
  double old_share = 0.0;
  /// Σ_{a ≥ N} w(a) (μ(S‖X‖) − μ(−S‖X‖))²: the weighted squares of the largest change of the
  /// answer probability the drift can make for each old answer.
  double old_range = 0.0;
};

/// A `confidence_radius` that can also read the design (`design_statistics`); the learner then
/// computes them once per α_t and calls `alpha(in, stats)`. `alpha(in)` alone must be a width
/// valid for every design that `radius_inputs` allows (every statistic at its worst case).
/// Models: design_radius, scaled<R> of a design_aware_radius R.
template <class R>
concept design_aware_radius =
    confidence_radius<R> && requires(const R& r, const radius_inputs& in, const design_statistics& s) {
      { r.alpha(in, s) } -> std::convertible_to<double>;
    };

/// The candidate set 𝒳 at the current round, one candidate query vector per column (d×K).
/// Requires: `dim()` = d, `size()` = K ≥ 1, `candidates()` the d×K matrix (finite entries),
/// `pair(j)` the two trajectories behind column j when the pool knows them, and `refresh()`,
/// called once before each batch is chosen (a pool that draws fresh candidates does so there).
/// Models: fixed_pool, pair_pool, resampled_pool.
template <class P>
concept query_pool = requires(P& p, const P& cp, Eigen::Index j) {
  { cp.dim() } -> std::convertible_to<Eigen::Index>;
  { cp.size() } -> std::convertible_to<Eigen::Index>;
  { cp.candidates() } -> std::convertible_to<const Eigen::MatrixXd&>;
  { cp.pair(j) } -> std::same_as<std::optional<trajectory_pair>>;
  p.refresh();
};

namespace detail {
/// A `query_pool` with state of its own (`resampled_pool`: its generator and pairs), which a
/// learner saves with itself and puts back when a call throws.
template <class P>
concept stateful_pool = query_pool<P> && requires(P& p, const P& cp, std::ostream& o, std::istream& i) {
  cp.save_state(o);
  p.load_state(i);
};
}  // namespace detail

/// Anything that learns θ* from answered queries: DPB and each baseline.
/// Requires: `ask(b)` the next batch of b queries; `tell(queries, labels)` the answers
/// (label 1: the person preferred A, 0: B), one round per query; `theta_hat()` the current
/// estimate; `dim()` and `round()` (queries answered so far).
template <class L>
concept preference_learner =
    requires(L& l, const L& cl, Eigen::Index b, std::span<const query> qs, std::span<const int> labels) {
      { l.ask(b) } -> std::same_as<std::vector<query>>;
      l.tell(qs, labels);
      { cl.theta_hat() } -> std::convertible_to<const Eigen::VectorXd&>;
      { cl.dim() } -> std::convertible_to<Eigen::Index>;
      { cl.round() } -> std::convertible_to<std::size_t>;
    };

}  // namespace dpb
