#pragma once
/// \file
/// `dpb::discounted_mle`: the discounted penalised maximum-likelihood estimate of eq. (5).

#include <dpb/core/concepts.hpp>
#include <dpb/core/detail/observation_kernels.hpp>
#include <dpb/core/error.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

namespace dpb {

/// The solution of eq. (5) and how it was reached.
struct mle_result {
  Eigen::VectorXd theta;    ///< θ̂_t
  double multiplier = 0.0;  ///< KKT multiplier ν ≥ 0 of ‖θ‖ ≤ S (0 inside the ball)
  int newton_steps = 0;     ///< Newton iterations over all inner solves
  bool on_boundary = false; ///< ‖θ̂‖ = S with ν > 0
};

/// The aged answers of eq. (5): the answers no longer summed one by one (older than
/// `bandit_options::exact_answers`), each replaced by the second-order Taylor model of its term
/// at the θ̂ of the round it aged, and summed into one convex quadratic bᵀθ + ½ θᵀQθ, discounted
/// on like the answers. Q is symmetric positive semi-definite; `scale` is their Σ_s w_s ‖X_s‖,
/// which enters the stopping test as the answers themselves would. Empty (b of size 0) while
/// there are none. docs/theory.md bounds its effect on θ̂.
///
///     dpb::aged_answer_model aged = dpb::aged_answer_model::zero(d);
///     aged.discount(0.99);                       // one round later
///     mle.age(aged, x, r, w, theta_hat);         // one more answer ages (dpb::discounted_mle::age)
///     mle.solve(x_exact, r_exact, w_exact, theta_hat, scratch, aged);
struct aged_answer_model {
  Eigen::VectorXd b;  ///< linear coefficient (d)
  Eigen::MatrixXd Q;  ///< Hessian (d×d)
  double scale = 0.0;

  /// The model of no answer in dimension d.
  static aged_answer_model zero(Eigen::Index d) { return {Eigen::VectorXd::Zero(d), Eigen::MatrixXd::Zero(d, d), 0.0}; }
  bool empty() const noexcept { return b.size() == 0; }
  /// Every aged answer's weight times `factor` (the discount of elapsed rounds).
  void discount(double factor) {
    b *= factor;
    Q *= factor;
    scale *= factor;
  }
};

/// Eq. (5): θ̂ = argmin_{‖θ‖₂ ≤ S} Σ_s w_s [m(X_sᵀθ) − R_s X_sᵀθ] + (λ/2)‖θ‖²,
/// with m the link's potential and w_s the discount weights.
///
/// Solved exactly, not by clamping: projected Newton steps (see `solve`) that meet the KKT
/// conditions ∇f(θ) + νθ = 0, ν ≥ 0, ν(‖θ‖ − S) = 0 to the requested tolerance.
template <link_function Link>
class discounted_mle {
 public:
  /// `tolerance`: Newton stops when the KKT residual ‖∇ + νθ‖₂ ≤ tolerance · (1 + Σ_s w_s ‖X_s‖).
  discounted_mle(Link link, double lambda, double S, double tolerance = 1e-13)
      : link_(std::move(link)), lambda_(lambda), S_(S), tolerance_(tolerance) {}

  /// Objective of eq. (5) plus (ν/2)‖θ‖².
  template <class X, class R, class W>
  double objective(const X& x, const R& r, const W& w, const Eigen::VectorXd& theta, double nu = 0.0) const {
    const Eigen::VectorXd z = x.transpose() * theta;
    return objective_at(z, r, w, theta, nu);
  }

  /// Gradient of eq. (5) plus νθ: Σ_s w_s (μ(X_sᵀθ) − R_s) X_s + (λ + ν)θ.
  template <class X, class R, class W>
  Eigen::VectorXd gradient(const X& x, const R& r, const W& w, const Eigen::VectorXd& theta, double nu = 0.0) const {
    const Eigen::VectorXd z = x.transpose() * theta;
    Eigen::ArrayXd c, h;
    derivatives(z, r, w, c, h);
    return x * c.matrix() + (lambda_ + nu) * theta;
  }

  /// One answer's term of eq. (5) at z = Xᵀθ: its gradient coefficient c = w (μ(z) − R) and
  /// curvature h = w μ̇(z), so that the term's gradient is c X and its Hessian h X Xᵀ.
  std::pair<double, double> term(double z, double r, double w) const {
    return {w * (link_.mean(z) - r), w * link_.slope(z)};
  }

  /// Adds the answer (x, r) of weight w to the aged answers: the second-order Taylor model of its
  /// term w [m(Xᵀθ) − R Xᵀθ] at θ (z = Xᵀθ): b += (c − h z) X, Q += h X Xᵀ, so the model's
  /// gradient b + Qθ and Hessian Q equal the term's at θ.
  template <class X>
  void age(aged_answer_model& aged, const X& x, double r, double w, const Eigen::VectorXd& theta) const {
    const double z = x.dot(theta);
    const auto [c, h] = term(z, r, w);
    aged.b.noalias() += (c - h * z) * x;
    aged.Q.noalias() += h * x * x.transpose();
    aged.scale += w * x.norm();
  }

  /// The Newton point at θ of eq. (5) after one more batch, from the gradient g and Hessian H
  /// the last solve left at θ and the batch alone: with every old weight scaled by `decay` (the
  /// discount of the batch's rounds) the data parts of g and H scale by it and the regulariser
  /// stays, and the new answers (x_new, r_new, w_new) add their terms. Costs O(m d²) for m new
  /// answers instead of a pass over every answer; θ itself when the predicted Hessian is not
  /// positive definite.
  template <class X, class R, class W>
  Eigen::VectorXd predicted_start(const Eigen::VectorXd& theta, const Eigen::VectorXd& gradient,
                                  const Eigen::MatrixXd& hessian, double decay, const X& x_new, const R& r_new,
                                  const W& w_new) const {
    Eigen::VectorXd g = decay * (gradient - lambda_ * theta) + lambda_ * theta;
    Eigen::MatrixXd h = decay * hessian;
    h.diagonal().array() += (1.0 - decay) * lambda_;
    for (Eigen::Index a = x_new.cols() - 1; a >= 0; --a) {  // newest first
      const auto x = x_new.col(a);
      const auto [c, curvature] = term(x.dot(theta), r_new(a), w_new(a));
      g += c * x;
      h.noalias() += curvature * x * x.transpose();
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(h);
    if (llt.info() != Eigen::Success) return theta;
    return theta - llt.solve(g);
  }

  /// Scratch of `solve`, sized on first use; a caller that solves repeatedly (the bandit, once
  /// per batch) keeps one so that no solve allocates.
  class workspace {
    friend class discounted_mle;
    struct point {  // one pass over the observations at θ
      Eigen::VectorXd z;       // Xᵀθ
      Eigen::ArrayXd c, h;     // w_s (μ(z_s) − R_s), w_s μ̇(z_s)
      Eigen::VectorXd g;       // the gradient of eq. (5)
      Eigen::MatrixXd gram;    // X diag(h) Xᵀ, kept by a pass over a packed block
      double nu = 0.0;         // the KKT multiplier that fits g best (0 inside the ball)
      double residual = 0.0;   // ρ = ‖g + νθ‖
    };
   public:
    workspace() = default;
    // Scratch only: a copy starts empty (which also never copies a factorisation not yet computed).
    workspace(const workspace&) {}
    workspace(workspace&&) noexcept {}
    workspace& operator=(const workspace&) { return *this; }
    workspace& operator=(workspace&&) noexcept { return *this; }
    ~workspace() = default;

    /// The gradient of eq. (5) at the point of the last pass: the θ the last `solve` returned,
    /// or the θ given to `evaluate`.
    const Eigen::VectorXd& gradient() const noexcept { return here.g; }
    /// The KKT residual ‖∇ + νθ‖ at that point.
    double residual() const noexcept { return here.residual; }

   private:
    point here, trial;
    Eigen::VectorXd target, next, step, scratch;
    Eigen::ArrayXd norms;
    Eigen::MatrixXd weighted, hessian;
    Eigen::LLT<Eigen::MatrixXd> llt;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
  };

  /// One pass over the observations at θ into `ws`, as a solve that returned θ would leave it
  /// (with `aged` added to eq. (5) when it is not empty).
  template <class X, class R, class W>
  void evaluate(const X& x, const R& r, const W& w, const Eigen::VectorXd& theta, workspace& ws,
                const aged_answer_model& aged = {}) const {
    evaluate(x, r, w, theta, ws.here, aged);
  }

  /// Whether θ solves eq. (5) as `solve` would return it: its KKT residual within the rounding
  /// floor 10⁻⁷ · (1 + Σ_s w_s ‖X_s‖ + the aged answers' Σ w‖X‖) at which `solve` stops. Leaves
  /// `ws` as `evaluate` does.
  template <class X, class R, class W>
  bool is_solution(const X& x, const R& r, const W& w, const Eigen::VectorXd& theta, workspace& ws,
                   const aged_answer_model& aged = {}) const {
    evaluate(x, r, w, theta, ws.here, aged);
    const double scale = 1.0 + detail::weighted_norms(x, w, ws.norms) + (aged.empty() ? 0.0 : aged.scale);
    return ws.here.residual <= 1e-7 * scale;
  }

  /// The Hessian of eq. (5), X diag(w_s μ̇(X_sᵀθ)) Xᵀ + λI (+ Q of `aged`), at the point of the
  /// last pass in `ws`; `x` must be that pass's observations (a packed pass kept X diag(h) Xᵀ).
  template <class X>
  Eigen::MatrixXd hessian(const X& x, workspace& ws, const aged_answer_model& aged = {}) const {
    Eigen::MatrixXd h;
    full_hessian(x, ws.here, ws.weighted, aged, h);
    return h;
  }

  /// Solves eq. (5) for observations X (d×n), labels R (n) and weights w (n), from `start`.
  ///
  /// Projected Newton: at θ_k the quadratic model q(θ) of eq. (5) (exact gradient g and Hessian
  /// H) is minimised over the ball. Inside, that is the Newton point θ_k − H⁻¹g; otherwise it is
  /// θ(ν) = (H + νI)⁻¹(Hθ_k − g) with ‖θ(ν)‖ = S, found from H's eigendecomposition by Newton's
  /// method on the secular equation 1/S − 1/‖θ(ν)‖ = 0 (Moré and Sorensen), which converges
  /// monotonically from ν = 0. The step to the model minimiser stays in the (convex) ball.
  ///
  /// Progress is measured by the KKT residual ρ(θ) = ‖g + νθ‖, with ν = 0 inside the ball and,
  /// on the sphere, the ν ≥ 0 that fits g best. A full step is kept when it at least halves the
  /// smallest ρ so far (near the solution Newton's steps do much better), so a warm start
  /// costs one pass over the observations per step and no objective values; otherwise the step
  /// is damped by an Armijo search on eq. (5), which makes the method globally convergent.
  /// At ρ ≤ tolerance the KKT conditions g + νθ = 0, ν ≥ 0, ν(‖θ‖ − S) = 0 hold, ν the multiplier.
  template <class X, class R, class W>
  mle_result solve(const X& x, const R& r, const W& w, const Eigen::VectorXd& start) const {
    workspace scratch;
    return solve(x, r, w, start, scratch);
  }

  /// The same with the caller's scratch, and `aged` (when not empty) added to eq. (5).
  template <class X, class R, class W>
  mle_result solve(const X& x, const R& r, const W& w, const Eigen::VectorXd& start, workspace& ws,
                   const aged_answer_model& aged = {}) const {
    const Eigen::Index d = start.size();
    if (!aged.empty() && (aged.b.size() != d || aged.Q.rows() != d || aged.Q.cols() != d))
      detail::fail("dpb::discounted_mle::solve", "the aged answers' model is ", aged.b.size(), " + ", aged.Q.rows(), "x",
                   aged.Q.cols(), " but d = ", d);
    const double scale = 1.0 + detail::weighted_norms(x, w, ws.norms) + (aged.empty() ? 0.0 : aged.scale);
    const double tolerance = tolerance_ * scale;
    mle_result out;
    out.theta = start;
    if (out.theta.norm() > S_) out.theta *= S_ / out.theta.norm();  // a feasible start, not the answer
    auto& here = ws.here;
    auto& trial = ws.trial;
    auto& target = ws.target;
    auto& hessian = ws.hessian;
    hessian.resize(d, d);
    evaluate(x, r, w, out.theta, here, aged);
    double best = here.residual;
    for (int step = 0; step < 200; ++step) {
      if (here.residual <= tolerance) {
        out.multiplier = here.nu;
        out.on_boundary = here.nu > 0.0;
        out.newton_steps = step;
        return out;
      }

      full_hessian(x, here, ws.weighted, aged, hessian);

      // The model minimiser over the ball.
      ws.llt.compute(hessian);
      if (ws.llt.info() != Eigen::Success)
        throw numerical_error("dpb::discounted_mle: the Hessian of eq. (5) is not positive definite");
      target = out.theta - ws.llt.solve(here.g);
      if (target.norm() > S_) {
        ws.eigen.compute(hessian);
        const Eigen::VectorXd lambda = ws.eigen.eigenvalues();
        const Eigen::VectorXd coef = ws.eigen.eigenvectors().transpose() * (hessian * out.theta - here.g);
        double nu = 0.0;
        for (int k = 0; k < 100; ++k) {  // Newton on ψ(ν) = 1/S − 1/‖θ(ν)‖
          const Eigen::ArrayXd inv = 1.0 / (lambda.array() + nu);
          const double norm = std::sqrt((coef.array().square() * inv.square()).sum());
          const double psi = 1.0 / S_ - 1.0 / norm;
          const double dnorm = -(coef.array().square() * inv.cube()).sum() / norm;
          const double next_nu = nu - psi / (dnorm / (norm * norm));
          if (!(next_nu > nu)) break;  // converged: ψ is convex and decreasing, the iterates rise to the root
          nu = next_nu;
        }
        target = ws.eigen.eigenvectors() * (coef.array() / (lambda.array() + nu)).matrix();
      }

      evaluate(x, r, w, target, trial, aged);
      if (trial.residual <= 0.5 * best) {  // the full step
        out.theta = target;
        std::swap(here, trial);
        best = here.residual;
        continue;
      }
      if (here.residual <= 1e-7 * scale) {  // rounding floor: no step can reduce ρ further
        out.multiplier = here.nu;
        out.on_boundary = here.nu > 0.0;
        out.newton_steps = step;
        return out;
      }

      // Far from the solution: Armijo backtracking on eq. (5) along the step.
      ws.step = target - out.theta;
      const double slope = here.g.dot(ws.step);  // < 0: the model decreases along the step
      const double f = objective_at(here.z, r, w, out.theta, aged);
      double t = 1.0, f_next = objective_at(trial.z, r, w, target, aged);
      ws.next = target;
      while (f_next > f + 1e-4 * t * slope && t > 1e-10) {
        t *= 0.5;
        ws.next = out.theta + t * ws.step;
        ws.scratch.noalias() = x.transpose() * ws.next;
        f_next = objective_at(ws.scratch, r, w, ws.next, aged);
      }
      if (t <= 1e-10) throw numerical_error("dpb::discounted_mle: the line search found no decrease of eq. (5)");
      out.theta = ws.next;
      evaluate(x, r, w, out.theta, here, aged);
      best = std::min(best, here.residual);
    }
    throw numerical_error("dpb::discounted_mle: projected Newton did not converge in 200 steps");
  }

 private:
  /// One pass over the observations at θ: z, c, h, the gradient and the KKT residual.
  template <class X, class R, class W>
  void evaluate(const X& x, const R& r, const W& w, const Eigen::VectorXd& theta, typename workspace::point& at,
                const aged_answer_model& aged) const {
    detail::margins(x, theta, at.z);
    derivatives(at.z, r, w, at.c, at.h);
    detail::combine_and_gram(x, at.c, at.h, at.g, at.gram);
    at.g += lambda_ * theta;
    if (!aged.empty()) at.g += aged.b + aged.Q * theta;
    if (!at.g.allFinite()) throw numerical_error("dpb::discounted_mle: the gradient of eq. (5) is not finite");
    at.nu = 0.0;
    at.residual = at.g.norm();
    if (std::abs(theta.norm() - S_) <= 1e-12 * S_) {  // on the sphere: the multiplier that fits g best
      at.nu = std::max(0.0, -at.g.dot(theta) / theta.squaredNorm());
      at.residual = (at.g + at.nu * theta).norm();
    }
  }

  /// H = X diag(h) Xᵀ + λI + Q at the point `at`.
  template <class X>
  void full_hessian(const X& x, const typename workspace::point& at, Eigen::MatrixXd& weighted,
                    const aged_answer_model& aged, Eigen::MatrixXd& out) const {
    if (detail::packed_dim(x) > 0) out = at.gram;  // the pass's loop formed it
    else detail::weighted_gram(x, at.h, weighted, out);
    out.diagonal().array() += lambda_;
    if (!aged.empty()) out += aged.Q;
  }

  /// c_s = w_s (μ(z_s) − R_s) and h_s = w_s μ̇(z_s); all at once where the link has a batch form.
  template <class R, class W>
  void derivatives(const Eigen::VectorXd& z, const R& r, const W& w, Eigen::ArrayXd& c, Eigen::ArrayXd& h) const {
    if constexpr (requires(const Eigen::VectorXd& v, Eigen::ArrayXd& m, Eigen::ArrayXd& s) {
                    link_.mean_and_slope(v.array(), m, s);
                  }) {
      link_.mean_and_slope(z.array(), c, h);
      c = w.array() * (c - r.array());
      h *= w.array();
    } else {
      c.resize(z.size());
      h.resize(z.size());
      for (Eigen::Index s = 0; s < z.size(); ++s) {
        const auto [mean, slope] = mean_and_slope(z(s));
        c(s) = w(s) * (mean - r(s));
        h(s) = w(s) * slope;
      }
    }
  }

  /// Objective of eq. (5) plus `aged` from z = Xᵀθ.
  template <class R, class W>
  double objective_at(const Eigen::VectorXd& z, const R& r, const W& w, const Eigen::VectorXd& theta,
                      const aged_answer_model& aged) const {
    double f = objective_at(z, r, w, theta);
    if (!aged.empty()) f += aged.b.dot(theta) + 0.5 * theta.dot(aged.Q * theta);
    return f;
  }

  /// Objective of eq. (5) plus (ν/2)‖θ‖² from z = Xᵀθ.
  template <class R, class W>
  double objective_at(const Eigen::VectorXd& z, const R& r, const W& w, const Eigen::VectorXd& theta,
                      double nu = 0.0) const {
    double f = 0.0;
    if constexpr (requires(const Eigen::VectorXd& v) {
                    { link_.potential(v.array()) } -> std::convertible_to<Eigen::ArrayXd>;
                  }) {
      f = (w.array() * (link_.potential(z.array()) - r.array() * z.array())).sum();
    } else {
      for (Eigen::Index s = 0; s < z.size(); ++s) f += w(s) * (link_.potential(z(s)) - r(s) * z(s));
    }
    return f + 0.5 * (lambda_ + nu) * theta.squaredNorm();
  }

  /// μ and μ̇ together; a link may offer `mean_and_slope` to share the work (one exp for logistic).
  std::pair<double, double> mean_and_slope(double z) const {
    if constexpr (requires { link_.mean_and_slope(z); }) return link_.mean_and_slope(z);
    else return {link_.mean(z), link_.slope(z)};
  }

  Link link_;
  double lambda_;
  double S_;
  double tolerance_;
};

}  // namespace dpb
