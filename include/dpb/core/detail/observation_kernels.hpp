#pragma once
/// \file
/// The passes of eq. (5) over the observations (d×n, one per column): margins Xᵀθ, the weighted
/// norms Σ w‖X‖, the gradient's data part X c and the Hessian's X diag(h) Xᵀ. For a contiguous
/// block with 2 ≤ d ≤ 8 (the bandit's history) each is one loop over the observations with the
/// d-vector in registers; otherwise an Eigen matrix product.

#include <Eigen/Core>

#include <type_traits>

namespace dpb::detail {

/// The dimension of X when it is stored as a contiguous column-major d×n block with 2 ≤ d ≤ 8,
/// else 0.
template <class X>
int packed_dim(const X& x) {
  if constexpr (requires { x.data(); x.outerStride(); x.innerStride(); }) {
    if (x.rows() >= 2 && x.rows() <= 8 && x.innerStride() == 1 && x.outerStride() == x.rows()) return int(x.rows());
  }
  return 0;
}

/// Calls f(std::integral_constant<int, Dim>) for the packed dimension Dim of X; false if there is none.
template <class X, class F>
bool with_packed_dim(const X& x, F&& f) {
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

/// z = Xᵀθ (a general matrix–vector product pays per column for d = 4).
template <class X>
void margins(const X& x, const Eigen::VectorXd& theta, Eigen::VectorXd& z) {
  z.resize(x.cols());
  const bool packed = with_packed_dim(x, [&](auto dim) {
    constexpr int Dim = decltype(dim)::value;
    double t[Dim];
    for (int i = 0; i < Dim; ++i) t[i] = theta(i);
    const double* p = x.data();
    for (Eigen::Index s = 0; s < x.cols(); ++s, p += Dim) {
      double a = 0.0;
      for (int i = 0; i < Dim; ++i) a += p[i] * t[i];
      z(s) = a;
    }
  });
  if (!packed) z.noalias() = x.transpose() * theta;
}

/// Σ_s w_s ‖X_s‖ (`norms` is scratch).
template <class X, class W>
double weighted_norms(const X& x, const W& w, Eigen::ArrayXd& norms) {
  norms.resize(x.cols());
  const bool packed = with_packed_dim(x, [&](auto dim) {
    constexpr int Dim = decltype(dim)::value;
    const double* p = x.data();
    for (Eigen::Index s = 0; s < x.cols(); ++s, p += Dim) norms(s) = Eigen::Matrix<double, Dim, 1>::Map(p).squaredNorm();
    norms = norms.sqrt();
  });
  if (!packed) norms = x.colwise().norm().transpose().array();
  return (norms * w.array()).sum();
}

/// g = X c.
template <class X>
void combine(const X& x, const Eigen::ArrayXd& c, Eigen::VectorXd& g) {
  g.resize(x.rows());
  const bool packed = with_packed_dim(x, [&](auto dim) {
    constexpr int Dim = decltype(dim)::value;
    Eigen::Matrix<double, Dim, 1> a = Eigen::Matrix<double, Dim, 1>::Zero();
    const double* p = x.data();
    for (Eigen::Index s = 0; s < x.cols(); ++s, p += Dim) a.noalias() += c(s) * Eigen::Matrix<double, Dim, 1>::Map(p);
    for (int i = 0; i < Dim; ++i) g(i) = a(i);  // element by element: GCC 12 misreads Eigen's packet copy of a small fixed-size object
  });
  if (!packed) g.noalias() = x * c.matrix();
}

/// H = X diag(h) Xᵀ: a fixed-size d×d sum of outer products in registers, or a matrix product
/// (`weighted` is its scratch).
template <class X>
void weighted_gram(const X& x, const Eigen::ArrayXd& h, Eigen::MatrixXd& weighted, Eigen::MatrixXd& out) {
  out.resize(x.rows(), x.rows());
  const bool packed = with_packed_dim(x, [&](auto dim) {
    constexpr int Dim = decltype(dim)::value;
    using vector = Eigen::Matrix<double, Dim, 1>;
    Eigen::Matrix<double, Dim, Dim> a = Eigen::Matrix<double, Dim, Dim>::Zero();
    const double* p = x.data();
    for (Eigen::Index s = 0; s < x.cols(); ++s, p += Dim) {
      const auto xs = vector::Map(p);
      a.noalias() += (h(s) * xs) * xs.transpose();
    }
    for (int j = 0; j < Dim; ++j)
      for (int i = 0; i < Dim; ++i) out(i, j) = a(i, j);
  });
  if (!packed) {
    weighted = x * h.matrix().asDiagonal();
    out.noalias() = weighted * x.transpose();
  }
}

}  // namespace dpb::detail
