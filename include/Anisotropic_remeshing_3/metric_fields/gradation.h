// Anisotropic_remeshing_3 — metric gradation (eq. 4): bounds how fast sizes
// may grow from vertex to vertex, to smooth noisy fields.
//
// For each edge (i, j), e = x_j − x_i: M_j ← M_j ∩ N(e) M_i and
// M_i ← M_i ∩ N(e) M_j, with N scaling the eigenvalues of M_i by
//   isotropic (i):   η = (1 + √(eᵀ M_i e) ln β)⁻²,        the same in all directions;
//   anisotropic (a): η_k = (1 + √λ_k ‖e‖ ln β)⁻²  per eigenvalue λ_k.
// Never the all-pairs form: sweeps over the edges of vertices changed in the
// previous sweep, a bounded number of times.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_GRADATION_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_GRADATION_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

enum class Gradation_law { isotropic, anisotropic };

struct Gradation_parameters {
  double beta = 1.5;  ///< the gradation β > 1
  Gradation_law law = Gradation_law::anisotropic;
  int max_sweeps = 50;
  /// A metric counts as changed when an eigenvalue moved by more than this (relative).
  double tolerance = 1e-3;
};

/// N(e) M: M grown along e by the law.
inline Metric_3 grow_metric(const Metric_3& m, const Vector_3& e, double log_beta, Gradation_law law) {
  if (law == Gradation_law::isotropic) {
    const double s = 1.0 + m.length(e) * log_beta;
    return m.scaled(1.0 / (s * s));
  }
  const Symmetric_eigen_3 eig = m.eigen();
  const double d = e.norm();
  Vector_3 l;
  for (int k = 0; k < 3; ++k) {
    const double s = 1.0 + std::sqrt(std::max(0.0, eig.values[k])) * d * log_beta;
    l[k] = eig.values[k] / (s * s);
  }
  return Metric_3::from_matrix(eig.vectors * l.asDiagonal() * eig.vectors.transpose());
}

/// Edges of the tets (unique, as vertex pairs).
inline std::vector<std::array<Index, 2>> unique_edges(const std::vector<std::array<Index, 4>>& tets) {
  std::vector<std::uint64_t> keys;
  keys.reserve(6 * tets.size());
  for (const auto& t : tets)
    for (const auto& ev : tet_edge_vertices) {
      Index a = t[ev[0]], b = t[ev[1]];
      if (a > b) std::swap(a, b);
      keys.push_back((std::uint64_t(a) << 32) | b);
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::array<Index, 2>> edges(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) edges[i] = {Index(keys[i] >> 32), Index(keys[i] & 0xffffffffu)};
  return edges;
}

/// Grades `metrics` (one per point) over `edges`. Returns the number of sweeps
/// that changed some metric (0 for a field already graded, although one sweep ran).
inline int gradate(std::vector<Metric_3>& metrics, const std::vector<Vector_3>& points,
                   const std::vector<std::array<Index, 2>>& edges, const Gradation_parameters& p) {
  if (!(p.beta > 1.0)) throw Error("gradation: beta must be > 1, got " + std::to_string(p.beta));
  const double log_beta = std::log(p.beta);
  const std::size_t n = metrics.size();
  // Vertex → edges (CSR).
  std::vector<Index> start(n + 1, 0), adj(2 * edges.size());
  for (const auto& e : edges) ++start[e[0] + 1], ++start[e[1] + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (Index k = 0; k < edges.size(); ++k) adj[fill[edges[k][0]]++] = k, adj[fill[edges[k][1]]++] = k;

  std::vector<std::uint8_t> changed(n, 1), next(n, 0);
  std::vector<std::uint8_t> edge_seen(edges.size(), 0);
  int sweep = 0;
  auto update = [&](Index to, Index from) {
    const Vector_3 e = points[to] - points[from];
    const Metric_3 grown = grow_metric(metrics[from], e, log_beta, p.law);
    const Metric_3 merged = intersection(metrics[to], grown);
    // Changed if some direction got noticeably smaller.
    const double before = metrics[to].determinant(), after = merged.determinant();
    if (after > before * (1.0 + p.tolerance)) {
      metrics[to] = merged;
      next[to] = 1;
    }
  };
  for (; sweep < p.max_sweeps; ++sweep) {
    bool any = false;
    std::fill(edge_seen.begin(), edge_seen.end(), 0);
    for (Index v = 0; v < n; ++v) {
      if (!changed[v]) continue;
      for (Index k = start[v]; k < start[v + 1]; ++k) {
        const Index ei = adj[k];
        if (edge_seen[ei]) continue;
        edge_seen[ei] = 1;
        update(edges[ei][1], edges[ei][0]);
        update(edges[ei][0], edges[ei][1]);
      }
    }
    for (Index v = 0; v < n; ++v) any = any || next[v];
    changed.swap(next);
    std::fill(next.begin(), next.end(), 0);
    if (!any) break;
  }
  return sweep;
}

}  // namespace Anisotropic_remeshing_3

#endif
