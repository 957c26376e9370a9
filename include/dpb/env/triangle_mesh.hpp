#pragma once
/// \file
/// `dpb::env::triangle_mesh`: a triangle soup in double precision, and the exact point–triangle
/// distance that every distance backend reports its final answer with.

#include <dpb/core/error.hpp>
#include <dpb/detail/hash.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace dpb::env {

/// A triangle soup: `vertices` is 3×V (metres), `triangles` is 3×T, each column the indices of one
/// triangle's three vertices. The surface need not be closed; distances are to the surface.
struct triangle_mesh {
  Eigen::Matrix3Xd vertices;                        ///< 3×V vertex coordinates
  Eigen::Matrix<int, 3, Eigen::Dynamic> triangles;  ///< 3×T vertex indices, one triangle per column

  /// Number of triangles T.
  Eigen::Index size() const noexcept { return triangles.cols(); }

  /// Corner `k` ∈ {0, 1, 2} of triangle `t`.
  Eigen::Vector3d corner(Eigen::Index t, int k) const { return vertices.col(triangles(k, t)); }

  /// Appends `other`'s triangles (its vertex indices shifted past this mesh's vertices).
  void append(const triangle_mesh& other) {
    const auto v0 = static_cast<int>(vertices.cols());
    const Eigen::Index t0 = triangles.cols();
    vertices.conservativeResize(3, vertices.cols() + other.vertices.cols());
    vertices.rightCols(other.vertices.cols()) = other.vertices;
    triangles.conservativeResize(3, t0 + other.triangles.cols());
    triangles.rightCols(other.triangles.cols()) = other.triangles.array() + v0;
  }

  /// A 64-bit FNV-1a hash of the vertex coordinates' bytes and the indices, for cache keys.
  std::uint64_t checksum() const noexcept {
    const std::uint64_t h =
        dpb::detail::fnv1a64(vertices.data(), static_cast<std::size_t>(vertices.size()) * sizeof(double));
    return dpb::detail::fnv1a64(triangles.data(), static_cast<std::size_t>(triangles.size()) * sizeof(int), h);
  }
};

/// Rejects an empty mesh, a non-finite vertex, an index outside [0, V) and a degenerate triangle
/// (area ≤ 1e-12 of its longest edge squared), naming `who` and the offending entry.
inline void check_mesh(std::string_view who, const triangle_mesh& mesh) {
  if (mesh.size() == 0) dpb::detail::fail(who, "mesh has no triangles");
  dpb::detail::require_finite(who, "mesh.vertices", mesh.vertices);
  const auto nv = mesh.vertices.cols();
  for (Eigen::Index t = 0; t < mesh.size(); ++t) {
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles(k, t) < 0 || mesh.triangles(k, t) >= nv)
        dpb::detail::fail(who, "mesh.triangles(", k, ", ", t, ") = ", mesh.triangles(k, t),
                     " must index a vertex in [0, ", nv, ")");
    const Eigen::Vector3d a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
    const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!((b - a).cross(c - a).norm() > 1e-12 * longest))
      dpb::detail::fail(who, "mesh triangle ", t, " is degenerate (zero area)");
  }
}

/// The point of triangle (a, b, c) closest to p: the Voronoi-region case analysis of Ericson,
/// *Real-Time Collision Detection* (2005) §5.1.5, in double precision. Requires a non-degenerate
/// triangle.
inline Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;                      // vertex region a
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;                       // vertex region b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;  // edge ab
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;                       // vertex region c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)     // edge bc
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);                  // interior
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Squared Euclidean distance from p to triangle (a, b, c).
inline double point_triangle_squared_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                              const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (p - closest_point_on_triangle(p, a, b, c)).squaredNorm();
}

/// Squared distance from p to triangle `t` of `mesh`.
inline double point_triangle_squared_distance(const Eigen::Vector3d& p, const triangle_mesh& mesh,
                                              Eigen::Index t) {
  return point_triangle_squared_distance(p, mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2));
}

}  // namespace dpb::env
