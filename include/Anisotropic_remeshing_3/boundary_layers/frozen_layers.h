// Anisotropic_remeshing_3 — boundary layers kept frozen: the layers marked in
// the files ar3 writes (vertex references, io/prism_layers.h), recognized
// when read back, and adapt_above_boundary_layers(): the mesh above adapted
// with its interface to the layers frozen, the partitioned driver's mechanism.
#ifndef ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_FROZEN_LAYERS_H
#define ANISOTROPIC_REMESHING_3_BOUNDARY_LAYERS_FROZEN_LAYERS_H

#include <Anisotropic_remeshing_3/boundary_layers/layer_report.h>
#include <Anisotropic_remeshing_3/io/prism_layers.h>
#include <Anisotropic_remeshing_3/parallel/partition.h>
#include <Anisotropic_remeshing_3/parallel/partitioned_adapt.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

// ---- frozen layers: marked in the files, kept by later adaptations -------

// boundary_layer_vertex_ref and max_boundary_layers: io/prism_layers.h.

/// The mesh's data with its layers marked (the vertex references above).
inline Mesh_data mark_boundary_layers(const Tet_mesh_3& mesh, const Boundary_layer_report& r) {
  std::vector<Index> old_to_new;
  Mesh_data d = mesh.to_mesh_data(&old_to_new);
  for (const auto& [root, col] : r.column_vertices)
    for (std::size_t k = 0; k < col.size() && k <= std::size_t(max_boundary_layers); ++k)
      if (col[k] < old_to_new.size() && old_to_new[col[k]] != invalid_index)
        d.point_refs[old_to_new[col[k]]] = boundary_layer_vertex_ref + int(k);
  return d;
}

/// Per vertex, its level in the layers (from its reference), or -1.
inline int boundary_layer_level(const Tet_mesh_3& mesh, Index v) {
  const int ref = mesh.vertex_ref(v);
  return ref >= boundary_layer_vertex_ref && ref <= boundary_layer_vertex_ref + max_boundary_layers
             ? ref - boundary_layer_vertex_ref
             : -1;
}

/// Whether tet t is a layer tet: its vertices are all marked, at two
/// consecutive levels.
inline bool is_boundary_layer_tet(const Tet_mesh_3& mesh, Index t) {
  int lo = max_boundary_layers + 1, hi = -1;
  for (Index v : mesh.tet_vertices(t)) {
    const int k = boundary_layer_level(mesh, v);
    if (k < 0) return false;
    lo = std::min(lo, k), hi = std::max(hi, k);
  }
  return hi == lo + 1;
}

inline std::size_t count_boundary_layer_tets(const Tet_mesh_3& mesh) {
  std::size_t n = 0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t) && is_boundary_layer_tet(mesh, t)) ++n;
  return n;
}

/// What adapt_above_boundary_layers() did besides the engine's report.
struct Frozen_layers_report {
  std::size_t layer_tets = 0;  ///< kept as they are
  std::size_t interface_faces = 0;  ///< faces between the layers and the mesh above (frozen)
};

/// adapt() above the layers: the layer tets (is_boundary_layer_tet) are one
/// part, kept as it is; the tets above another, adapted by the serial engine
/// with its interface to the layers frozen (parallel/partition.h:
/// extract_part, merge_parts; Adapt_parameters::frozen_patches), the one
/// mechanism of the partitioned driver's part interfaces. The layers' points,
/// tets and references come out unchanged. Without layer tets it is adapt().
/// The metric is evaluated (bounded, graded over the whole mesh when
/// p.hgrad > 1) at the vertices first, as by the partitioned driver. Takes
/// and returns what adapt() does (p.vertex_fields ride along, the layers'
/// values unchanged; Adapt_result::metrics with p.keep_metrics).
template <Metric_field_3 Field>
Adapt_result adapt_above_boundary_layers(Tet_mesh_3& mesh, const Field& field, const Adapt_parameters& p = {},
                                         Frozen_layers_report* frozen = nullptr) {
  std::vector<int> part_of_tet(mesh.tet_capacity(), 1);
  std::size_t layer_tets = 0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t) && is_boundary_layer_tet(mesh, t)) part_of_tet[t] = 0, ++layer_tets;
  if (frozen) frozen->layer_tets = layer_tets;
  if (!layer_tets) return adapt(mesh, field, p);
  if (p.visitor) throw Error("adapt: a visitor (Adapt_parameters::visitor) is not called above boundary layers");
  if (p.hmin < 0.0 || !(p.hmax > 0.0) || p.hmin > p.hmax)
    throw Error("adapt: sizes must satisfy 0 <= hmin <= hmax, got hmin = " + std::to_string(p.hmin) +
                ", hmax = " + std::to_string(p.hmax));
  const Bounded_metric_field bounded{Metric_field_ref(field), p.hmin, p.hmax, p.max_anisotropy};
  const bool graded = p.hgrad > 1.0;
  Adapt_result report;
  std::vector<Metric_3> metrics = whole_mesh_vertex_metrics(mesh, field, p, &report.gradation_sweeps);
  const std::vector<std::vector<Index>> tets = tets_of_parts(mesh, part_of_tet, 2);
  const std::vector<Vertex_field> input_fields(p.vertex_fields.begin(), p.vertex_fields.end());
  const std::vector<Vertex_field>* fields = input_fields.empty() ? nullptr : &input_fields;
  std::vector<Mesh_part> part(2);
  for (int k = 0; k < 2; ++k) part[std::size_t(k)] = extract_part(mesh, part_of_tet, k, tets[std::size_t(k)], metrics, fields);
  part[0].adapt = false;
  if (frozen) frozen->interface_faces = part[1].cut_faces;
  Adapt_parameters pp = p;
  pp.hgrad = 0.0, pp.hmin = 0.0, pp.hmax = std::numeric_limits<double>::infinity(), pp.max_anisotropy = 0.0;
  pp.parts = 1;
  pp.frozen_patches.push_back(part_interface_patch);
  std::sort(pp.frozen_patches.begin(), pp.frozen_patches.end());
  pp.frozen_patches.erase(std::unique(pp.frozen_patches.begin(), pp.frozen_patches.end()), pp.frozen_patches.end());
  pp.keep_metrics = true, pp.vertex_fields = part[1].fields;
  pp.on_pass = p.on_pass, pp.validator = p.validator;
  auto run_with = [&](const auto& interpolator) {
    const parallel_detail::Part_metric_field<std::decay_t<decltype(interpolator)>> pf(interpolator, part[1].metrics);
    const std::size_t sweeps = report.gradation_sweeps;
    report = adapt(part[1].mesh, pf, pp);
    report.gradation_sweeps += sweeps;
  };
  if (graded) run_with(Vertex_metric_field());
  else run_with(bounded);
  part[1].metrics = std::move(report.metrics);
  if (fields) part[1].fields = std::move(report.vertex_fields);
  Merged_parts merged;
  mesh = merge_parts(part, mesh, merged);
  report.metrics.clear(), report.vertex_fields.clear();
  if (p.keep_metrics) report.metrics = std::move(merged.metrics);
  if (fields) report.vertex_fields = std::move(merged.fields);
  return report;
}

}  // namespace Anisotropic_remeshing_3

#endif
