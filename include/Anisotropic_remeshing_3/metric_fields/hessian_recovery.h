// Anisotropic_remeshing_3 — recovery of the Hessian of a scalar vertex field
// u on a tetrahedral mesh (the H_R of eq. 6). Two methods:
//
//  * least squares: at vertex i, fit
//      u(x) ≈ u_i + g·(x−x_i) + ½ (x−x_i)ᵀ H (x−x_i)
//    over the neighbours (9 unknowns). The 1-ring is used when it has at
//    least 12 vertices, i is interior and the fit is well conditioned;
//    otherwise the 2-ring (and the 3-ring as a last resort). Exact for
//    quadratic u wherever the fit has full rank.
//
//  * double L2 projection (the Green-formula recovery the paper uses): the
//    constant gradient of the linear interpolant on each tet, projected to the
//    vertices by volume-weighted averaging (lumped L2 projection); the same for
//    each component of that vertex gradient gives the Hessian rows, then
//    symmetrized. The one-sided averages of a boundary vertex are only first
//    order, which would spoil the Hessian of the first interior layer and
//    leave the boundary Hessians O(1) wrong; so boundary vertices take the
//    least-squares gradient (second order) in the first stage, and the
//    average of their interior neighbours' Hessians in the second (the
//    least-squares Hessian when they have no interior neighbour).
//
// Adjacency (vertex → tets, vertex → vertices, boundary flags) is built once,
// in O(n log n), as CSR arrays.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_HESSIAN_RECOVERY_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_HESSIAN_RECOVERY_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

enum class Hessian_method {
  least_squares,         ///< quadratic fit on the vertex ball (2-ring when needed)
  double_l2_projection,  ///< Green formula / double L2 projection (the paper's)
};

/// Vertex adjacency of a tet mesh as CSR arrays.
struct Vertex_adjacency {
  std::vector<Index> tet_start, tets;            ///< tets incident to v: tets[tet_start[v] .. tet_start[v+1])
  std::vector<Index> neighbor_start, neighbors;  ///< vertices sharing an edge with v, sorted
  std::vector<std::uint8_t> on_boundary;         ///< v lies on a face that belongs to one tet only

  std::span<const Index> tets_of(Index v) const {
    return {tets.data() + tet_start[v], tets.data() + tet_start[v + 1]};
  }
  std::span<const Index> neighbors_of(Index v) const {
    return {neighbors.data() + neighbor_start[v], neighbors.data() + neighbor_start[v + 1]};
  }

  static Vertex_adjacency build(const Mesh_data& mesh) {
    const std::size_t n = mesh.points.size();
    Vertex_adjacency a;
    for (const auto& t : mesh.tetrahedra)
      for (Index v : t)
        if (v >= n)
          throw Error("Hessian recovery: a tetrahedron refers to vertex " + std::to_string(v + 1) + " of " +
                      std::to_string(n));
    // Vertex → tets by counting sort.
    a.tet_start.assign(n + 1, 0);
    for (const auto& t : mesh.tetrahedra)
      for (Index v : t) ++a.tet_start[v + 1];
    for (std::size_t i = 0; i < n; ++i) a.tet_start[i + 1] += a.tet_start[i];
    a.tets.resize(a.tet_start[n]);
    std::vector<Index> fill(a.tet_start.begin(), a.tet_start.end() - 1);
    for (Index k = 0; k < mesh.tetrahedra.size(); ++k)
      for (Index v : mesh.tetrahedra[k]) a.tets[fill[v]++] = k;
    // Vertex → vertices: the other corners of the incident tets, sorted and made unique per vertex.
    a.neighbor_start.assign(n + 1, 0);
    std::vector<Index> scratch;
    for (Index v = 0; v < n; ++v) {
      scratch.clear();
      for (Index t : a.tets_of(v))
        for (Index w : mesh.tetrahedra[t])
          if (w != v) scratch.push_back(w);
      std::sort(scratch.begin(), scratch.end());
      scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
      a.neighbors.insert(a.neighbors.end(), scratch.begin(), scratch.end());
      a.neighbor_start[v + 1] = Index(a.neighbors.size());
    }
    // Boundary: faces seen once (sorted keys; internal faces appear twice).
    std::vector<std::array<Index, 3>> faces;
    faces.reserve(4 * mesh.tetrahedra.size());
    for (const auto& t : mesh.tetrahedra)
      for (int i = 0; i < 4; ++i) {
        std::array<Index, 3> f{t[(i + 1) % 4], t[(i + 2) % 4], t[(i + 3) % 4]};
        std::sort(f.begin(), f.end());
        faces.push_back(f);
      }
    std::sort(faces.begin(), faces.end());
    a.on_boundary.assign(n, 0);
    for (std::size_t i = 0; i < faces.size();) {
      std::size_t j = i + 1;
      while (j < faces.size() && faces[j] == faces[i]) ++j;
      if (j - i == 1)
        for (Index v : faces[i]) a.on_boundary[v] = 1;
      i = j;
    }
    return a;
  }
};

/// Per-vertex result of a recovery.
struct Recovered_derivatives {
  std::vector<Vector_3> gradients;
  std::vector<Symmetric_3> hessians;
};

namespace detail {

inline Vector_3 point_of(const Mesh_data& mesh, Index v) {
  const auto& p = mesh.points[v];
  return {p[0], p[1], p[2]};
}

inline void require_field(const Mesh_data& mesh, std::span<const double> u, const char* who) {
  if (u.size() != mesh.points.size())
    throw Error(std::string(who) + ": the field has " + std::to_string(u.size()) + " values but the mesh has " +
                std::to_string(mesh.points.size()) + " vertices");
  for (std::size_t v = 0; v < u.size(); ++v)
    if (!std::isfinite(u[v]))
      throw Error(std::string(who) + ": vertex " + std::to_string(v + 1) + ": field value " + std::to_string(u[v]) +
                  " is not a finite number");
}

/// Least-squares quadratic fit at v over `stencil`. Returns false when the
/// system is rank deficient or its scaled condition is worse than `max_condition`.
/// With `force`, returns the minimum-norm solution whatever the rank.
inline bool fit_quadratic(const Mesh_data& mesh, std::span<const double> u, Index v, std::span<const Index> stencil,
                          double max_condition, bool force, Vector_3& gradient, Symmetric_3& hessian) {
  const Vector_3 xv = point_of(mesh, v);
  const Eigen::Index rows = Eigen::Index(stencil.size());
  if (rows == 0) {
    gradient.setZero(), hessian = Symmetric_3{};
    return false;
  }
  // Coordinates scaled by the RMS neighbour distance h so the 9 columns have
  // comparable sizes; then the column-pivoted R's diagonal measures the conditioning.
  double h2 = 0.0;
  for (Index w : stencil) h2 += (point_of(mesh, w) - xv).squaredNorm();
  const double h = std::sqrt(h2 / double(rows));
  if (!(h > 0.0)) return false;
  Eigen::MatrixXd a(rows, 9);
  Eigen::VectorXd b(rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Index w = stencil[std::size_t(r)];
    const Vector_3 d = (point_of(mesh, w) - xv) / h;
    a.row(r) << d[0], d[1], d[2], 0.5 * d[0] * d[0], d[0] * d[1], d[0] * d[2], 0.5 * d[1] * d[1], d[1] * d[2],
        0.5 * d[2] * d[2];
    b[r] = u[w] - u[v];
  }
  Eigen::VectorXd x;
  bool ok = rows >= 9;
  if (ok) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    const double r0 = std::abs(qr.matrixQR()(0, 0));
    const double r8 = std::abs(qr.matrixQR()(8, 8));
    ok = r0 > 0.0 && r8 * max_condition > r0;
    if (ok || force) x = qr.solve(b);
  }
  if (!ok && force) x = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(a).solve(b);
  if (!ok && !force) return false;
  gradient = Vector_3(x[0], x[1], x[2]) / h;
  const double s = 1.0 / (h * h);
  hessian = Symmetric_3{{x[3] * s, x[4] * s, x[6] * s, x[5] * s, x[7] * s, x[8] * s}};
  return ok;
}

/// The vertices within `rings` edges of v (v excluded), using `mark` (all
/// zero on entry and on exit) to keep them unique.
inline void ring_stencil(const Vertex_adjacency& adj, Index v, int rings, std::vector<Index>& out,
                         std::vector<std::uint8_t>& mark) {
  out.clear();
  mark[v] = 1;
  std::size_t begin = 0;
  out.push_back(v);  // seed, removed at the end
  for (int r = 0; r < rings; ++r) {
    const std::size_t end = out.size();
    for (std::size_t k = begin; k < end; ++k)
      for (Index w : adj.neighbors_of(out[k]))
        if (!mark[w]) mark[w] = 1, out.push_back(w);
    begin = end;
  }
  for (Index w : out) mark[w] = 0;
  out.erase(out.begin());
}

}  // namespace detail

/// Options of the recovery.
struct Hessian_recovery_options {
  Hessian_method method = Hessian_method::least_squares;
  /// The 1-ring fit is used only with at least this many neighbours.
  int min_one_ring = 12;
  /// Largest accepted ratio of the extreme pivots of the scaled fit (a condition estimate).
  double max_condition = 1e4;
};

/// Least-squares gradient and Hessian at every vertex.
inline Recovered_derivatives least_squares_derivatives(const Mesh_data& mesh, const Vertex_adjacency& adj,
                                                       std::span<const double> u,
                                                       const Hessian_recovery_options& options = {}) {
  detail::require_field(mesh, u, "Hessian recovery");
  const std::size_t n = mesh.points.size();
  Recovered_derivatives r;
  r.gradients.assign(n, Vector_3::Zero());
  r.hessians.assign(n, Symmetric_3{});
  std::vector<std::uint8_t> mark(n, 0);
  std::vector<Index> stencil;
  for (Index v = 0; v < n; ++v) {
    const auto ring = adj.neighbors_of(v);
    // Boundary balls are one-sided: the 1-ring fit there is poorly conditioned, take the 2-ring.
    if (!adj.on_boundary[v] && ring.size() >= std::size_t(options.min_one_ring) &&
        detail::fit_quadratic(mesh, u, v, ring, options.max_condition, false, r.gradients[v], r.hessians[v]))
      continue;
    bool done = false;
    for (int rings = 2; rings <= 3 && !done; ++rings) {
      detail::ring_stencil(adj, v, rings, stencil, mark);
      done = detail::fit_quadratic(mesh, u, v, stencil, options.max_condition, rings == 3, r.gradients[v],
                                   r.hessians[v]);
    }
  }
  return r;
}

/// Double L2 projection (see the file comment for the boundary treatment).
inline Recovered_derivatives double_l2_projection_derivatives(const Mesh_data& mesh, const Vertex_adjacency& adj,
                                                              std::span<const double> u,
                                                              const Hessian_recovery_options& options = {}) {
  detail::require_field(mesh, u, "Hessian recovery");
  const std::size_t n = mesh.points.size();
  const std::size_t nt = mesh.tetrahedra.size();
  // ∇λ_1..3 of each tet (∇λ_0 = −their sum) and its volume.
  std::vector<Matrix_3> inverse_transposed(nt);
  std::vector<double> volume(nt, 0.0);
  for (std::size_t k = 0; k < nt; ++k) {
    const auto& t = mesh.tetrahedra[k];
    const Vector_3 p0 = detail::point_of(mesh, t[0]);
    Matrix_3 j;
    j.col(0) = detail::point_of(mesh, t[1]) - p0;
    j.col(1) = detail::point_of(mesh, t[2]) - p0;
    j.col(2) = detail::point_of(mesh, t[3]) - p0;
    const double det = j.determinant();
    volume[k] = std::abs(det) / 6.0;
    inverse_transposed[k] = det != 0.0 ? Matrix_3(j.inverse().transpose()) : Matrix_3::Zero();
  }
  // Lumped L2 projection of a tet-wise gradient of the vertex values `f` (stride, offset).
  auto project_gradient = [&](auto value, std::vector<Vector_3>& out) {
    std::vector<Vector_3> tet_gradient(nt);
    for (std::size_t k = 0; k < nt; ++k) {
      const auto& t = mesh.tetrahedra[k];
      const double f0 = value(t[0]);
      tet_gradient[k] = inverse_transposed[k] * Vector_3(value(t[1]) - f0, value(t[2]) - f0, value(t[3]) - f0);
    }
    out.assign(n, Vector_3::Zero());
    for (Index v = 0; v < n; ++v) {
      double w = 0.0;
      Vector_3 s = Vector_3::Zero();
      for (Index k : adj.tets_of(v)) s += volume[k] * tet_gradient[k], w += volume[k];
      if (w > 0.0) out[v] = s / w;
    }
  };
  Recovered_derivatives r;
  project_gradient([&](Index v) { return u[v]; }, r.gradients);
  // Boundary gradients from the least-squares fit (second-order, see above).
  Recovered_derivatives fit;
  bool have_fit = false;
  for (Index v = 0; v < n && !have_fit; ++v) have_fit = adj.on_boundary[v];
  if (have_fit) {
    fit = least_squares_derivatives(mesh, adj, u, options);
    for (Index v = 0; v < n; ++v)
      if (adj.on_boundary[v]) r.gradients[v] = fit.gradients[v];
  }
  std::array<std::vector<Vector_3>, 3> rows;
  for (int c = 0; c < 3; ++c) project_gradient([&](Index v) { return r.gradients[v][c]; }, rows[c]);
  r.hessians.assign(n, Symmetric_3{});
  for (Index v = 0; v < n; ++v) {
    Matrix_3 h;
    h.row(0) = rows[0][v].transpose(), h.row(1) = rows[1][v].transpose(), h.row(2) = rows[2][v].transpose();
    r.hessians[v] = Symmetric_3::from_matrix(h);  // symmetrizes
  }
  for (Index v = 0; v < n; ++v) {
    if (!adj.on_boundary[v]) continue;
    Symmetric_3 sum;
    int count = 0;
    for (Index w : adj.neighbors_of(v))
      if (!adj.on_boundary[w]) sum += r.hessians[w], ++count;
    // Read only interior values, so the replacement does not depend on the visiting order.
    r.hessians[v] = count > 0 ? (1.0 / count) * sum : fit.hessians[v];
  }
  return r;
}

/// The recovered Hessian at every vertex of the scalar field u (one value per point).
/// Throws Error when u has the wrong size or a non-finite value (naming the 1-based vertex).
inline std::vector<Symmetric_3> recover_hessian(const Mesh_data& mesh, std::span<const double> u,
                                                const Hessian_recovery_options& options = {}) {
  detail::require_field(mesh, u, "Hessian recovery");
  const Vertex_adjacency adj = Vertex_adjacency::build(mesh);
  return options.method == Hessian_method::least_squares ? least_squares_derivatives(mesh, adj, u, options).hessians
                                                         : double_l2_projection_derivatives(mesh, adj, u, options).hessians;
}

inline std::vector<Symmetric_3> recover_hessian(const Mesh_data& mesh, std::span<const double> u,
                                                Hessian_method method) {
  Hessian_recovery_options options;
  options.method = method;
  return recover_hessian(mesh, u, options);
}

}  // namespace Anisotropic_remeshing_3

#endif
