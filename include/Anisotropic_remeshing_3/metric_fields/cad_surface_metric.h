// Anisotropic_remeshing_3 — the surface-deviation metric (eq. 10) from the
// CAD's own curvatures instead of the local quadric fit (issue "CAD geometry").
//
// At a boundary vertex x of patch P, with CAD face F = the patch's face: the
// closest point of F gives (u, v), BRepLProp_SLProps the principal curvatures
// κ1, κ2, their directions d1, d2 and the normal n. The height field of F in
// the frame (d1, d2, n) is σ ≈ ½ (κ1 u² + κ2 v²): the quadric of eqs. 8–10
// with a = κ1/2, b = κ2/2, c = 0 and no fitting. The metric is then the one
// surface_metric() builds from a quadric (same sizes, so the two compare
// directly): tangential eigenvalues max(|κ_k|/2 / ε, hmax⁻²), normal hmax⁻²,
// bounded by hmin when given; a vertex on several patches gets the
// intersection of its patches' metrics; interior vertices hmax⁻² I. ε is the
// user's tolerance, or (0) the input mesh's own deviation as surface_metric()
// measures it. Where the curvature is not defined (a cone's apex) the
// patch's metric is hmax⁻² I and the vertex is counted in `unfitted`.
//
// Needs OpenCASCADE (AR3_HAVE_OCCT), like geometry/cad_geometry_3.h.
#ifndef ANISOTROPIC_REMESHING_3_METRIC_FIELDS_CAD_SURFACE_METRIC_H
#define ANISOTROPIC_REMESHING_3_METRIC_FIELDS_CAD_SURFACE_METRIC_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/cad_geometry_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/metric_fields/surface_metric.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The quadric of eqs. 8–10 a face's curvatures give at a point (a = κ1/2,
/// b = κ2/2, c = 0 in the principal frame); not `fitted` where undefined.
inline Local_quadric cad_local_quadric(const Cad_curvature& c) {
  Local_quadric q;
  if (!c.defined) return q;
  q.u = c.d_max, q.v = c.d_min, q.n = c.normal;
  q.a = 0.5 * c.k_max, q.b = 0.5 * c.k_min, q.c = 0.0;
  q.fitted = true;
  return q;
}

/// The curvature of the patch's CAD face at boundary vertex v of `mesh`
/// (the face's closest point to it).
inline Cad_curvature cad_vertex_curvature(const Mesh_data& mesh, const Cad_geometry_3& g, Index v, int patch) {
  const Vector_3 x(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]);
  const int face = g.face_of(patch);
  const Cad_location l = g.model().project_on_face(face, x);
  return g.model().curvature(face, l.u, l.v);
}

/// The surface metric at every vertex of `mesh` from the CAD curvatures
/// (interior vertices: hmax⁻² I). `report->unfitted` counts the (vertex,
/// patch) pairs where the curvature is not defined.
inline std::vector<Metric_3> cad_surface_metric(const Mesh_data& mesh, const Cad_geometry_3& g,
                                                const Surface_metric_parameters& p,
                                                Surface_metric_report* report = nullptr) {
  if (!(p.hmax > 0.0) || !std::isfinite(p.hmax)) throw Error("CAD surface metric: hmax must be a positive number");
  if (!(p.hmin >= 0.0 && p.hmin <= p.hmax)) throw Error("CAD surface metric: need 0 <= hmin <= hmax");
  if (!(p.hausdorff >= 0.0) || !std::isfinite(p.hausdorff))
    throw Error("CAD surface metric: the Hausdorff tolerance must be a positive number (or 0: the mesh's own deviation)");
  Surface_metric_report r;
  r.input_deviation = surface_deviation(mesh, boundary_geometry(mesh));
  r.hausdorff = p.hausdorff > 0.0 ? p.hausdorff : r.input_deviation;
  const cad_detail::Boundary_topology topo = cad_detail::boundary_topology(mesh);
  std::vector<Metric_3> metrics(mesh.points.size(), Metric_3::isotropic(p.hmax));
  for (Index v = 0; v < mesh.points.size(); ++v) {
    if (topo.patches[v].empty()) continue;
    ++r.surface_vertices;
    bool first = true;
    for (int patch : topo.patches[v]) {
      if (!g.has_patch(patch)) continue;
      const Local_quadric q = cad_local_quadric(cad_vertex_curvature(mesh, g, v, patch));
      if (!q.fitted) ++r.unfitted;
      const Metric_3 m = quadric_metric(q, r.hausdorff, p.hmin, p.hmax);
      metrics[v] = first ? m : intersection(metrics[v], m);
      first = false;
    }
  }
  if (report) *report = r;
  return metrics;
}

}  // namespace Anisotropic_remeshing_3

#endif
