#pragma once
/// \file
/// `dpb::discounted_mle`: the discounted penalised maximum-likelihood estimate of eq. (5).

#include <dpb/core/concepts.hpp>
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

/// A convex quadratic bᵀθ + ½ θᵀQθ added to eq. (5): the second-order model of observations
/// that are no longer summed one by one (see `preference_bandit`'s `bandit_options::exact_answers`).
/// Q is symmetric positive semi-definite; `scale` is their Σ_s w_s ‖X_s‖, which enters the
/// stopping test as the observations themselves would.
struct quadratic_term {
  Eigen::VectorXd b;  ///< linear coefficient (d)
  Eigen::MatrixXd Q;  ///< Hessian (d×d)
  double scale = 0.0;

  /// The zero term in dimension d.
  static quadratic_term zero(Eigen::Index d) { return {Eigen::VectorXd::Zero(d), Eigen::MatrixXd::Zero(d, d), 0.0}; }
  bool empty() const noexcept { return b.size() == 0; }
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

  /// Scratch of `solve`, sized on first use; a caller that solves repeatedly (the bandit, once
  /// per batch) keeps one so that no solve allocates.
  class workspace {
    friend class discounted_mle;
    struct point {  // one pass over the observations at θ
      Eigen::VectorXd z;       // Xᵀθ
      Eigen::ArrayXd c, h;     // w_s (μ(z_s) − R_s), w_s μ̇(z_s)
      Eigen::VectorXd g;       // the gradient of eq. (5)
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

   private:
    point here, trial;
    Eigen::VectorXd target, next, step, scratch;
    Eigen::ArrayXd norms;
    Eigen::MatrixXd weighted, hessian;
    Eigen::LLT<Eigen::MatrixXd> llt;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
  };

  /// One pass over the observations at θ into `ws`, as a solve that returned θ would leave it
  /// (with `tail` added to eq. (5) when it is not empty).
  template <class X, class R, class W>
  void evaluate(const X& x, const R& r, const W& w, const Eigen::VectorXd& theta, workspace& ws,
                const quadratic_term& tail = {}) const {
    evaluate(x, r, w, theta, ws.here, tail);
  }

  /// The Hessian of eq. (5), X diag(w_s μ̇(X_sᵀθ)) Xᵀ + λI (+ Q of `tail`), at the point of the
  /// last pass in `ws`.
  template <class X>
  Eigen::MatrixXd hessian(const X& x, workspace& ws, const quadratic_term& tail = {}) const {
    Eigen::MatrixXd h;
    full_hessian(x, ws.here, ws.weighted, tail, h);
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

  /// The same with the caller's scratch, and `tail` (when not empty) added to eq. (5).
  template <class X, class R, class W>
  mle_result solve(const X& x, const R& r, const W& w, const Eigen::VectorXd& start, workspace& ws,
                   const quadratic_term& tail = {}) const {
    const Eigen::Index d = start.size();
    if (!tail.empty() && (tail.b.size() != d || tail.Q.rows() != d || tail.Q.cols() != d))
      detail::fail("dpb::discounted_mle::solve", "the quadratic term is ", tail.b.size(), " + ", tail.Q.rows(), "x",
                   tail.Q.cols(), " but d = ", d);
    const double scale = 1.0 + weighted_norms(x, w, ws.norms) + (tail.empty() ? 0.0 : tail.scale);
    const double tolerance = tolerance_ * scale;
    mle_result out;
    out.theta = start;
    if (out.theta.norm() > S_) out.theta *= S_ / out.theta.norm();  // a feasible start, not the answer
    auto& here = ws.here;
    auto& trial = ws.trial;
    auto& target = ws.target;
    auto& hessian = ws.hessian;
    hessian.resize(d, d);
    evaluate(x, r, w, out.theta, here, tail);
    double best = here.residual;
    for (int step = 0; step < 200; ++step) {
      if (here.residual <= tolerance) {
        out.multiplier = here.nu;
        out.on_boundary = here.nu > 0.0;
        out.newton_steps = step;
        return out;
      }

      full_hessian(x, here, ws.weighted, tail, hessian);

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

      evaluate(x, r, w, target, trial, tail);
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
      const double f = objective_at(here.z, r, w, out.theta, tail);
      double t = 1.0, f_next = objective_at(trial.z, r, w, target, tail);
      ws.next = target;
      while (f_next > f + 1e-4 * t * slope && t > 1e-10) {
        t *= 0.5;
        ws.next = out.theta + t * ws.step;
        ws.scratch.noalias() = x.transpose() * ws.next;
        f_next = objective_at(ws.scratch, r, w, ws.next, tail);
      }
      if (t <= 1e-10) throw numerical_error("dpb::discounted_mle: the line search found no decrease of eq. (5)");
      out.theta = ws.next;
      evaluate(x, r, w, out.theta, here, tail);
      best = std::min(best, here.residual);
    }
    throw numerical_error("dpb::discounted_mle: projected Newton did not converge in 200 steps");
  }

 private:
  /// One pass over the observations at θ: z, c, h, the gradient and the KKT residual.
  template <class X, class R, class W>
  void evaluate(const X& x, const R& r, const W& w, const Eigen::VectorXd& theta, typename workspace::point& at,
                const quadratic_term& tail) const {
    margins(x, theta, at.z);
    derivatives(at.z, r, w, at.c, at.h);
    combine(x, at.c, at.g);
    at.g += lambda_ * theta;
    if (!tail.empty()) at.g += tail.b + tail.Q * theta;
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
                    const quadratic_term& tail, Eigen::MatrixXd& out) const {
    weighted_gram(x, at.h, weighted, out);
    out.diagonal().array() += lambda_;
    if (!tail.empty()) out += tail.Q;
  }

  /// The dimension of X when it is stored as a contiguous column-major d×n block with 2 ≤ d ≤ 8
  /// (as the bandit's history is), else 0: the small-d kernels below then apply.
  template <class X>
  static int packed_dim(const X& x) {
    if constexpr (requires { x.data(); x.outerStride(); x.innerStride(); }) {
      if (x.rows() >= 2 && x.rows() <= 8 && x.innerStride() == 1 && x.outerStride() == x.rows()) return int(x.rows());
    }
    return 0;
  }

  /// Calls f(std::integral_constant<int, D>) for the packed dimension D of X; false if there is none.
  template <class X, class F>
  static bool with_packed_dim(const X& x, F&& f) {
    switch (packed_dim(x)) {
      case 2: f(std::integral_constant<int, 2>{}); return true;
      case 3: f(std::integral_constant<int, 3>{}); return true;
      case 4: f(std::integral_constant<int, 4>{}); return true;
      case 5: f(std::integral_constant<int, 5>{}); return true;
      case 6: f(std::integral_constant<int, 6>{}); return true;
      case 7: f(std::integral_constant<int, 7>{}); return true;
      case 8: f(std::integral_constant<int, 8>{}); return true;
      default: return false;
    }
  }

  /// z = Xᵀθ. For small d one loop over the observations with θ in registers (a general
  /// matrix–vector product pays per column for d = 4).
  template <class X>
  static void margins(const X& x, const Eigen::VectorXd& theta, Eigen::VectorXd& z) {
    z.resize(x.cols());
    const bool packed = with_packed_dim(x, [&](auto dim) {
      constexpr int D = decltype(dim)::value;
      double t[D];
      for (int i = 0; i < D; ++i) t[i] = theta(i);
      const double* p = x.data();
      for (Eigen::Index s = 0; s < x.cols(); ++s, p += D) {
        double a = 0.0;
        for (int i = 0; i < D; ++i) a += p[i] * t[i];
        z(s) = a;
      }
    });
    if (!packed) z.noalias() = x.transpose() * theta;
  }

  /// Σ_s w_s ‖X_s‖ (`norms` is scratch), the scale of the stopping test.
  template <class X, class W>
  static double weighted_norms(const X& x, const W& w, Eigen::ArrayXd& norms) {
    norms.resize(x.cols());
    const bool packed = with_packed_dim(x, [&](auto dim) {
      constexpr int D = decltype(dim)::value;
      const double* p = x.data();
      for (Eigen::Index s = 0; s < x.cols(); ++s, p += D) norms(s) = Eigen::Matrix<double, D, 1>::Map(p).squaredNorm();
      norms = norms.sqrt();
    });
    if (!packed) norms = x.colwise().norm().transpose().array();
    return (norms * w.array()).sum();
  }

  /// g = X c (the data part of the gradient), in one loop over the observations for small d.
  template <class X>
  static void combine(const X& x, const Eigen::ArrayXd& c, Eigen::VectorXd& g) {
    g.resize(x.rows());
    const bool packed = with_packed_dim(x, [&](auto dim) {
      constexpr int D = decltype(dim)::value;
      Eigen::Matrix<double, D, 1> a = Eigen::Matrix<double, D, 1>::Zero();
      const double* p = x.data();
      for (Eigen::Index s = 0; s < x.cols(); ++s, p += D) a.noalias() += c(s) * Eigen::Matrix<double, D, 1>::Map(p);
      for (int i = 0; i < D; ++i) g(i) = a(i);  // element by element: GCC 12 misreads Eigen's packet copy of a small fixed-size object
    });
    if (!packed) g.noalias() = x * c.matrix();
  }

  /// H = X diag(h) Xᵀ. For small d one loop over the observations accumulating a fixed-size
  /// d×d sum of outer products in registers; otherwise a matrix product (`weighted` is its scratch).
  template <class X>
  static void weighted_gram(const X& x, const Eigen::ArrayXd& h, Eigen::MatrixXd& weighted, Eigen::MatrixXd& out) {
    out.resize(x.rows(), x.rows());
    const bool packed = with_packed_dim(x, [&](auto dim) {
      constexpr int D = decltype(dim)::value;
      using vector = Eigen::Matrix<double, D, 1>;
      Eigen::Matrix<double, D, D> a = Eigen::Matrix<double, D, D>::Zero();
      const double* p = x.data();
      for (Eigen::Index s = 0; s < x.cols(); ++s, p += D) {
        const auto xs = vector::Map(p);
        a.noalias() += (h(s) * xs) * xs.transpose();
      }
      for (int j = 0; j < D; ++j)
        for (int i = 0; i < D; ++i) out(i, j) = a(i, j);
    });
    if (!packed) {
      weighted = x * h.matrix().asDiagonal();
      out.noalias() = weighted * x.transpose();
    }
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

  /// Objective of eq. (5) plus `tail` from z = Xᵀθ.
  template <class R, class W>
  double objective_at(const Eigen::VectorXd& z, const R& r, const W& w, const Eigen::VectorXd& theta,
                      const quadratic_term& tail) const {
    double f = objective_at(z, r, w, theta);
    if (!tail.empty()) f += tail.b.dot(theta) + 0.5 * theta.dot(tail.Q * theta);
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
