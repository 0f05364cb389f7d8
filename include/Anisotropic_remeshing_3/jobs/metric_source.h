// Anisotropic_remeshing_3 — where a job's metric comes from (a .sol file, a
// UGAWG analytic case, or none), and the output helpers every job shares.
//
//   Metric_source m{.solution_path = "m.sol"};
//   check_metric_source(m);
//   std::vector<Metric_3> at_vertices = vertex_metrics(m, mesh);
//
// The jobs (jobs/adapt_job.h, jobs/loop_job.h) are what the ar3 program runs:
// a request made of plain values, checked before any work, then run. A bad
// combination of values is a Request_error (ar3: a usage error, exit 2); a
// bad file or metric an Error (exit 1).
#ifndef ANISOTROPIC_REMESHING_3_JOBS_METRIC_SOURCE_H
#define ANISOTROPIC_REMESHING_3_JOBS_METRIC_SOURCE_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/io/vtu.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// A request whose values do not go together (or are out of range): the
/// caller's mistake, found before any work. `ar3` reports it as a usage error.
class Request_error : public Error {
 public:
  explicit Request_error(const std::string& what) : Error(what) {}
};

/// Where the metric comes from: a file, an analytic case, or none (identity).
struct Metric_source {
  std::string solution_path{};  ///< a .sol/.solb at the input's vertices (ar3 --metric)
  std::string ugawg_case{};     ///< linear, polar-1 or polar-2 (ar3 --ugawg)
  double scale = 1.0;           ///< the metric multiplied by this (ar3 --metric-scale)
  bool given() const { return !solution_path.empty() || !ugawg_case.empty(); }
  std::string description() const {
    if (!solution_path.empty()) return solution_path;
    if (!ugawg_case.empty()) return "UGAWG " + ugawg_case;
    return "identity (Euclidean lengths)";
  }
};

/// Throws Request_error unless the source is one metric, with a known case and a positive scale.
inline void check_metric_source(const Metric_source& m) {
  if (!m.solution_path.empty() && !m.ugawg_case.empty()) throw Request_error("give --metric or --ugawg, not both");
  if (!(m.scale > 0.0) || !std::isfinite(m.scale)) throw Request_error("--metric-scale must be a positive number");
  if (!m.ugawg_case.empty()) {
    try {
      ugawg::by_name(m.ugawg_case);
    } catch (const Error& e) {
      throw Request_error(std::string("--ugawg: ") + e.what());
    }
  }
}

/// The metric given by a .sol file for `mesh`, its size and positivity checked, multiplied by `scale`.
inline Vertex_metric_field read_metric_field(const std::string& path, const Mesh_data& mesh, double scale = 1.0) {
  const Solution_data sol = io::read_solution(path);
  io::check_solution_size(sol, mesh.points.size(), path);
  Vertex_metric_field field = Vertex_metric_field::from_solution(sol, path);
  if (scale == 1.0) return field;
  std::vector<Metric_3> scaled = field.metrics();
  for (Metric_3& m : scaled) m = m.scaled(scale);
  return Vertex_metric_field(std::move(scaled));
}

/// The analytic UGAWG metric of the source, multiplied by its scale.
inline auto analytic_metric(const Metric_source& source) {
  const ugawg::Function f = ugawg::by_name(source.ugawg_case);
  const double s = source.scale;
  return Analytic_metric_field([f, s](const Vector_3& p) { return s == 1.0 ? f(p) : f(p).scaled(s); });
}

/// The metric at every vertex of `mesh`: from the file, the analytic case, or the identity.
inline std::vector<Metric_3> vertex_metrics(const Metric_source& source, const Mesh_data& mesh) {
  if (!source.solution_path.empty()) return read_metric_field(source.solution_path, mesh, source.scale).metrics();
  if (!source.ugawg_case.empty()) return metrics_at_vertices(analytic_metric(source), mesh);
  return std::vector<Metric_3>(mesh.points.size());  // default-constructed: identity
}

namespace jobs {

/// Refuses, before any long work, a mesh output the writers could not produce.
inline void check_mesh_output(const std::string& path) {
  const std::string ext = text_format::lower_extension(path);
  if (!io::is_mesh_output(path))
    throw Request_error("cannot write a mesh to " + path + ": unknown extension " + (ext.empty() ? "(none)" : ext) +
                        " (expected " + io::mesh_output_extensions() + ")");
}

/// Whether two spellings name the same (maybe not yet existing) file.
inline bool same_path(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ea, eb;
  const std::filesystem::path pa = std::filesystem::weakly_canonical(a, ea),
                              pb = std::filesystem::weakly_canonical(b, eb);
  return !ea && !eb && pa == pb;
}

/// Throws unless the folder `path` goes into exists.
inline void check_output_folder(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw Error(path + ": cannot write: " + parent.string() +
                (fs::exists(parent, ec) ? " is not a folder" : ": the folder does not exist"));
}

/// Throws Request_error when two of the outputs (empty ones ignored) are one file.
inline void check_distinct_outputs(const std::vector<std::string>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (same_path(outputs[i], outputs[j]))
        throw Request_error(outputs[j] + ": would overwrite another output of this run");
}

/// Writes a mesh by extension; a .vtu also gets the cell data "quality" and
/// "subdomain", and the point data "metric" when a metric was given.
inline void write_mesh_for_users(const std::string& path, const Mesh_data& mesh, const std::vector<Metric_3>& metrics,
                                 bool metric_given, const io::Write_options& w,
                                 std::vector<Field_data> extra_point_fields = {}) {
  if (text_format::lower_extension(path) != ".vtu" || w.prisms)
    return io::write_mesh(path, mesh, w);  // prisms: the plain writer
  io::Vtu_fields fields;
  for (Field_data& f : extra_point_fields) fields.point_fields.push_back(std::move(f));
  fields.cell_fields.push_back({"quality", ugawg_tet_qualities(mesh, metrics)});
  fields.int_cell_fields.push_back({"subdomain", mesh.tetrahedron_refs});
  fields.int_cell_fields.back().second.resize(mesh.tetrahedra.size(), 0);
  if (metric_given) {
    Field_data f = std::move(to_solution(metrics).fields.front());
    f.name = "metric";
    fields.point_fields.push_back(std::move(f));
  }
  io::write_vtu(
      path, mesh, fields,
      {.binary = w.vtu_binary, .boundary_triangles = w.vtu_boundary_triangles, .triangle_values_from_tets = true});
}

}  // namespace jobs
}  // namespace Anisotropic_remeshing_3

#endif
