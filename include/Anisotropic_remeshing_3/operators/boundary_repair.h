// Anisotropic_remeshing_3 — putting back on the true geometry a boundary
// vertex whose projection was refused (issue 17: a vertex left off its face
// must not outlive the run, or the next run cannot match the mesh to the model).
//
// The projection of a boundary vertex v onto its patch (or ridge) is refused
// when a tet of v's ball would not stay positive: an interior vertex sits
// between v and its target. Two local fixes, tried in order, each keeping
// every tet positive by exact predicates (and the backend's accepts_move):
//   1. carry along: the interior vertices of the tets that block the move
//      are moved by the same displacement as v (first them, one by one, each
//      with its ball positive, then v); undone in reverse order when v still
//      cannot move, so the mesh is as it was;
//   2. remove v: collapse it onto a neighbour of equal or higher rank on its
//      patch (the collapse operator's own checks: rank, link, orientation,
//      45°, quality); a later split puts a new point on the geometry.
// Used by the driver's boundary projection (adapt.h, project_boundary_vertices).
#ifndef ANISOTROPIC_REMESHING_3_OPERATORS_BOUNDARY_REPAIR_H
#define ANISOTROPIC_REMESHING_3_OPERATORS_BOUNDARY_REPAIR_H

#include <Anisotropic_remeshing_3/operators/cavity.h>
#include <Anisotropic_remeshing_3/operators/collapse_edge.h>

#include <algorithm>
#include <type_traits>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// What repair_off_surface_vertex() did.
enum class Boundary_repair { none, carried, collapsed };

/// Moves boundary vertex v onto `target` (its projection, refused as it
/// stands) by one of the two local fixes above; `none` when neither applies
/// (the mesh is then unchanged).
template <class Context>
Boundary_repair repair_off_surface_vertex(Context& ctx, Index v, const Vector_3& target) {
  auto& mesh = ctx.mesh();
  const Vector_3 x = mesh.point(v);
  const Vector_3 d = target - x;
  std::vector<Index> ball;
  mesh.ball(v, ball);
  auto ball_positive = [&](Index w, const Vector_3& p, std::vector<Index>& b) {
    mesh.ball(w, b);
    for (Index t : b)
      if (!ctx.is_positive_with(mesh.tet_vertices(t), w, p)) return false;
    if constexpr (Move_vetoing_mesh_3<std::remove_cvref_t<decltype(mesh)>>)
      if (!mesh.accepts_move(w, p)) return false;
    return true;
  };
  // 1. Carry the blocking interior vertices along.
  std::vector<Index> blockers;
  for (Index t : ball)
    if (!ctx.is_positive_with(mesh.tet_vertices(t), v, target))
      for (Index w : mesh.tet_vertices(t))
        if (w != v && mesh.vertex_class(w) == Vertex_class::interior) blockers.push_back(w);
  std::sort(blockers.begin(), blockers.end());
  blockers.erase(std::unique(blockers.begin(), blockers.end()), blockers.end());
  if (!blockers.empty()) {
    std::vector<std::pair<Index, Vector_3>> moved;
    std::vector<Index> b;
    bool ok = true;
    for (Index w : blockers) {
      const Vector_3 old = mesh.point(w);
      if (!ball_positive(w, Vector_3(old + d), b)) {
        ok = false;
        break;
      }
      mesh.set_point(w, Vector_3(old + d));
      moved.push_back({w, old});
    }
    if (ok && ball_positive(v, target, b)) {
      mesh.set_point(v, target);
      return Boundary_repair::carried;
    }
    for (auto it = moved.rbegin(); it != moved.rend(); ++it) mesh.set_point(it->first, it->second);
  }
  // 2. Remove v onto a neighbour on its patch (the nearest first).
  std::vector<std::pair<double, Index>> neighbours;
  for (Index t : ball)
    for (Index w : mesh.tet_vertices(t))
      if (w != v && mesh.vertex_class(w) != Vertex_class::interior) neighbours.push_back({(mesh.point(w) - x).norm(), w});
  std::sort(neighbours.begin(), neighbours.end());
  neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
  static thread_local Cavity cavity;
  for (const auto& [length, w] : neighbours)
    if (mesh.is_vertex_alive(w) && collapse_edge(ctx, cavity, v, w)) return Boundary_repair::collapsed;
  mesh.ball(v, ctx.ball);  // the caller's ball of v (the collapse attempts may have used it)
  return Boundary_repair::none;
}

}  // namespace Anisotropic_remeshing_3

#endif
