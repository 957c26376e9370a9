#pragma once
/// \file
/// The passes of eq. (5) over the observations (d×n, one per column): margins Xᵀθ, the weighted
/// norms Σ w‖X‖, the gradient's data part X c and the Hessian's X diag(h) Xᵀ. For a contiguous
/// block with 2 ≤ d ≤ 8 (the bandit's history) each is one loop over the observations with the
/// d-vector in registers, X c and X diag(h) Xᵀ in the same loop; otherwise an Eigen matrix
/// product. For d = 4 the margins and the X c / X diag(h) Xᵀ loop have AVX2 twins
/// (dpb/detail/avx2.hpp) with the portable loops' operations in the same order, so the same bits.

#include <dpb/detail/avx2.hpp>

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

/// z_s = Σ_i p_si t_i for n observations of dimension Dim stored one after another at p, each
/// sum from 0 in the order i = 0 … Dim − 1.
template <int Dim>
void margins_portable(const double* p, Eigen::Index n, const double* t, double* z) {
  for (Eigen::Index s = 0; s < n; ++s, p += Dim) {
    double a = 0.0;
    for (int i = 0; i < Dim; ++i) a += p[i] * t[i];
    z[s] = a;
  }
}

#ifdef DPB_AVX2_DISPATCH
/// z_s = Σ_i p_si t_i for n four-dimensional observations at p, four at a time (transposed in
/// registers), summed from 0 in the order i = 0 … 3 as the portable loop does.
__attribute__((target("avx2"))) inline void margins4_avx2(const double* p, Eigen::Index n, const double* t,
                                                           double* z) {
  Eigen::Index s = 0;
  for (; s + 4 <= n; s += 4, p += 16) {
    avx2_v4 rows[4];
    transpose4_avx2(p, rows);
    avx2_v4 a = avx2_v4{} + rows[0] * t[0];
    a += rows[1] * t[1];
    a += rows[2] * t[2];
    a += rows[3] * t[3];
    _mm256_storeu_pd(z + s, a);
  }
  margins_portable<4>(p, n - s, t, z + s);
}

/// g = Σ_s c_s X_s and H = Σ_s (h_s X_s) X_sᵀ for four-dimensional observations in one loop,
/// each sum from 0 one observation per step: column j of H gains (h_s X_s) x_sj.
__attribute__((target("avx2"))) inline void combine_gram4_avx2(const double* p, Eigen::Index n, const double* c,
                                                                const double* h, double* g, double* gram) {
  avx2_v4 a = {}, a0 = {}, a1 = {}, a2 = {}, a3 = {};
  for (Eigen::Index s = 0; s < n; ++s, p += 4) {
    const avx2_v4 xs = _mm256_loadu_pd(p);
    a += c[s] * xs;
    const avx2_v4 u = h[s] * xs;
    a0 += u * p[0];
    a1 += u * p[1];
    a2 += u * p[2];
    a3 += u * p[3];
  }
  _mm256_storeu_pd(g, a);
  _mm256_storeu_pd(gram, a0);
  _mm256_storeu_pd(gram + 4, a1);
  _mm256_storeu_pd(gram + 8, a2);
  _mm256_storeu_pd(gram + 12, a3);
}
#endif

/// z = Xᵀθ (a general matrix–vector product pays per column for d = 4).
template <class X>
void margins(const X& x, const Eigen::VectorXd& theta, Eigen::VectorXd& z) {
  z.resize(x.cols());
  const bool packed = with_packed_dim(x, [&](auto dim) {
    constexpr int Dim = decltype(dim)::value;
    double t[Dim];
    for (int i = 0; i < Dim; ++i) t[i] = theta(i);
#ifdef DPB_AVX2_DISPATCH
    if constexpr (Dim == 4) {
      if (use_avx2()) return margins4_avx2(x.data(), x.cols(), t, z.data());
    }
#endif
    margins_portable<Dim>(x.data(), x.cols(), t, z.data());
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

/// g = Σ_s c_s X_s and H = Σ_s (h_s X_s) X_sᵀ (column-major) for n observations of dimension
/// Dim stored one after another at p, in one loop, each sum from 0 one observation per step.
template <int Dim>
void combine_gram_portable(const double* p, Eigen::Index n, const double* c, const double* h, double* g,
                           double* gram) {
  using vector = Eigen::Matrix<double, Dim, 1>;
  vector a = vector::Zero();
  Eigen::Matrix<double, Dim, Dim> H = Eigen::Matrix<double, Dim, Dim>::Zero();
  for (Eigen::Index s = 0; s < n; ++s, p += Dim) {
    const auto xs = vector::Map(p);
    a.noalias() += c[s] * xs;
    H.noalias() += (h[s] * xs) * xs.transpose();
  }
  // element by element: GCC 12 misreads Eigen's packet copy of a small fixed-size object
  for (int i = 0; i < Dim; ++i) g[i] = a(i);
  for (int j = 0; j < Dim; ++j)
    for (int i = 0; i < Dim; ++i) gram[j * Dim + i] = H(i, j);
}

/// g = X c, and for a packed block (`packed_dim(x) > 0`) H = X diag(h) Xᵀ in the same loop;
/// otherwise H is untouched and `weighted_gram` computes it when it is needed.
template <class X>
void combine_and_gram(const X& x, const Eigen::ArrayXd& c, const Eigen::ArrayXd& h, Eigen::VectorXd& g,
                      Eigen::MatrixXd& gram) {
  g.resize(x.rows());
  const bool packed = with_packed_dim(x, [&](auto dim) {
    constexpr int Dim = decltype(dim)::value;
    gram.resize(Dim, Dim);
#ifdef DPB_AVX2_DISPATCH
    if constexpr (Dim == 4) {
      if (use_avx2()) return combine_gram4_avx2(x.data(), x.cols(), c.data(), h.data(), g.data(), gram.data());
    }
#endif
    combine_gram_portable<Dim>(x.data(), x.cols(), c.data(), h.data(), g.data(), gram.data());
  });
  if (!packed) g.noalias() = x * c.matrix();
}

/// H = X diag(h) Xᵀ by a matrix product (`weighted` is its scratch): for the blocks that
/// `combine_and_gram` does not pack.
template <class X>
void weighted_gram(const X& x, const Eigen::ArrayXd& h, Eigen::MatrixXd& weighted, Eigen::MatrixXd& out) {
  weighted = x * h.matrix().asDiagonal();
  out.noalias() = weighted * x.transpose();
}

}  // namespace dpb::detail
