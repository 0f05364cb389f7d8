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

/// The curvature of the patch's CAD face at boundary vertex v of `mesh`
/// (the face's closest point to it).
inline Cad_curvature cad_vertex_curvature(const Mesh_data& mesh, const Cad_geometry_3& g, Index v, int patch) {
  return g.curvature(patch, Vector_3(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]));
}

/// The surface metric at every vertex of `mesh` from the CAD curvatures
/// (interior vertices: hmax⁻² I). `report->unfitted` counts the (vertex,
/// patch) pairs where the curvature is not defined.
inline std::vector<Metric_3> cad_surface_metric(const Mesh_data& mesh, const Cad_geometry_3& g,
                                                const Surface_metric_parameters& p,
                                                Surface_metric_report* report = nullptr) {
  return geometry_surface_metric(mesh, g, p, report);
}

}  // namespace Anisotropic_remeshing_3

#endif
