// Anisotropic_remeshing_3 — the vocabulary every part shares, below everything
// else: indices (mesh_data.h), points (Metric_3.h), vertex classes, the
// "no patch" id, the local face table of a tetrahedron, edge and face keys,
// and a tet to create (New_tet). The concepts (concepts.h), the models
// (Tet_mesh_3.h, the CGAL backend, a user's mesh) and the operators are
// written in these terms.
#ifndef ANISOTROPIC_REMESHING_3_MESH_VOCABULARY_H
#define ANISOTROPIC_REMESHING_3_MESH_VOCABULARY_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <array>
#include <climits>
#include <cstdint>
#include <utility>

namespace Anisotropic_remeshing_3 {

/// Rank of a vertex for the collapse rule: a vertex may only move onto one
/// of equal or higher rank.
enum class Vertex_class : std::uint8_t { interior = 0, surface = 1, ridge = 2, corner = 3 };

inline constexpr int no_patch = INT_MIN;

/// Local vertex numbers of face i (opposite vertex i), ordered so that the
/// face normal points out of a positive tet.
inline constexpr int tet_face_vertices[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

inline std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

/// Sorted vertex triple identifying a face.
using Face_key = std::array<Index, 3>;
inline Face_key face_key(Index a, Index b, Index c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

/// A tet to create: its vertices, subdomain, and the patch of each face
/// (no_patch: take it from the matching cavity face, or none). What
/// Cavity::plan (operators/cavity.h) takes, and what a mesh's optional
/// accepts_cavity() member is shown (the CGAL backend).
struct New_tet {
  std::array<Index, 4> vertices;
  int subdomain = 0;
  std::array<int, 4> patch = {no_patch, no_patch, no_patch, no_patch};
};

}  // namespace Anisotropic_remeshing_3

#endif
