// Anisotropic_remeshing_3 — the UGAWG adapt cycle that tools and benchmarks
// repeat: adapt_cycles() runs adapt() several times in a row on the mesh the
// previous cycle produced.
//
// The UGAWG protocol (adapt-benchmarks) alternates "evaluate the analytic
// metric at the current vertices" and "adapt to it"; adapt() evaluates an
// analytic field at the vertices itself, so a cycle is one call of adapt() on
// the mesh the previous cycle produced. A Tet_mesh_3 runs each cycle through
// the partitioned driver (parts on threads when the mesh is large).
#ifndef ANISOTROPIC_REMESHING_3_ADAPT_CYCLES_H
#define ANISOTROPIC_REMESHING_3_ADAPT_CYCLES_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/parallel/partitioned_adapt.h>

#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// Callbacks of adapt_cycles(): those of adapt() (Adapt_parameters::on_pass,
/// validator, which they replace when set), told which cycle runs.
struct Cycle_callbacks {
  std::function<void(int cycle, const Pass_report&)> on_pass;
  std::function<void(int cycle, int pass)> validator;  ///< throws on an invalid mesh
  std::function<void(int cycle, const Adapt_report&)> on_cycle_end;
};

/// Runs `cycles` adapt() calls in a row on `mesh` (the UGAWG protocol): each
/// cycle evaluates `field` at the vertices the previous one produced. Only
/// fields that can be evaluated anywhere (analytic ones) gain from more than
/// one cycle; a discrete field is defined on the input mesh only, so callers
/// should run one cycle with it. `final_metrics`, when given, receives the
/// vertex metrics of the last cycle; `vertex_fields` ride along every cycle
/// (in: at the input's vertices, out: at the result's; without them, those
/// of p.vertex_fields ride along).
template <Remeshable_mesh_3 Mesh, Metric_field_3 Field>
std::vector<Adapt_report> adapt_cycles(Mesh& mesh, const Field& field, const Adapt_parameters& p, int cycles,
                                       const Cycle_callbacks& cb = {}, std::vector<Metric_3>* final_metrics = nullptr,
                                       std::vector<Vertex_field>* vertex_fields = nullptr) {
  if (cycles < 1) throw Error("adapt_cycles: the number of cycles must be >= 1, got " + std::to_string(cycles));
  std::vector<Adapt_report> reports;
  std::vector<Vertex_field> carried =
      vertex_fields ? *vertex_fields : std::vector<Vertex_field>(p.vertex_fields.begin(), p.vertex_fields.end());
  for (int c = 1; c <= cycles; ++c) {
    Adapt_parameters q = p;
    if (cb.on_pass) q.on_pass = [&](const Pass_report& r) { cb.on_pass(c, r); };
    if (cb.validator) q.validator = [&](int pass) { cb.validator(c, pass); };
    q.keep_metrics = final_metrics && c == cycles;
    q.vertex_fields = carried;
    Adapt_result r;
    if constexpr (std::is_same_v<Mesh, Tet_mesh_3>)  // parts on threads when the mesh is large (parts = 1: serial)
      r = adapt_partitioned(mesh, field, q);
    else
      r = adapt(mesh, field, q);
    if (q.keep_metrics) *final_metrics = std::move(r.metrics);
    if (!carried.empty()) carried = std::move(r.vertex_fields);
    reports.push_back(std::move(r));
    if (cb.on_cycle_end) cb.on_cycle_end(c, reports.back());
  }
  if (vertex_fields) *vertex_fields = std::move(carried);
  return reports;
}

}  // namespace Anisotropic_remeshing_3

#endif
