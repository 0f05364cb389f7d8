// Anisotropic_remeshing_3 — the job of `ar3 metric`: a metric file made from
// a mesh file, either the Lp interpolation-error metric of solution fields
// (eqs. 6-7) or the boundary-layer metric of body patches (eq. 11), the latter
// optionally intersected with the former and with a background metric, graded.
//
//   Metric_job job{.mesh = "m.mesh", .field = "u.sol", .output = "metric.sol"};
//   job.lp.complexity = 8000;
//   std::cout << run_metric_job(job);   // one line: what was written
#ifndef ANISOTROPIC_REMESHING_3_JOBS_METRIC_JOB_H
#define ANISOTROPIC_REMESHING_3_JOBS_METRIC_JOB_H

#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/jobs/metric_source.h>
#include <Anisotropic_remeshing_3/metric_fields/boundary_layer_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/metric_fields/lp_metric.h>

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// What `ar3 metric` is asked (doc/ar3.md).
struct Metric_job {
  std::string mesh{}, field{}, output{};  ///< MESH, FIELD (.sol; optional with a boundary layer), -o METRIC.sol
  Lp_parameters lp{};                     ///< --lp --complexity --error --hmin --hmax --hgrad
  /// --boundary-layer: M_bl of the patches `body` (its law; hmax: lp.hmax, default the diagonal).
  std::optional<Boundary_layer_law> boundary_layer{};
  std::string body{};        ///< --body IDS
  std::string background{};  ///< --background SOL: intersected with M_bl
  bool overwrite = false;
  io::Write_options write{};
};

/// Checks, computes and writes the metric; returns the line that says what was written.
inline std::string run_metric_job(const Metric_job& job) {
  using E = Request_error;
  if (job.output.empty()) throw E("missing -o METRIC.sol");
  const bool has_target = job.lp.complexity != 0.0 || job.lp.error != 0.0;
  const bool one_target = (job.lp.complexity != 0.0) != (job.lp.error != 0.0);
  if (!job.boundary_layer) {
    if (!job.body.empty() || !job.background.empty())
      throw E("--body and --background are options of --boundary-layer");
    if (job.field.empty()) throw E("missing FIELD");
    if (!one_target) throw E("give exactly one of --complexity N or --error E");
  } else if (!job.field.empty() && !one_target) {
    throw E("with FIELD, give exactly one of --complexity N or --error E");
  } else if (job.field.empty() && has_target) {
    throw E("--complexity and --error are the Lp metric's: they need FIELD");
  }
  if (!job.overwrite)
    for (const std::string& in : {job.mesh, job.field, job.background})
      if (!in.empty()) io::check_not_same_file(in, job.output);
  jobs::check_output_folder(job.output);
  if (job.boundary_layer) job.boundary_layer->check();
  const Mesh_data data = io::read_mesh(job.mesh);
  std::vector<Metric_3> metric{};
  std::ostringstream what;
  std::optional<Solution_data> field{};
  if (!job.field.empty()) {
    field = io::read_solution(job.field);
    io::check_solution_size(*field, data.points.size(), job.field);
  }
  if (!job.boundary_layer) {
    metric = lp_metric(data, *field, job.lp);
    what << job.field << " -> " << job.output << ": L" << job.lp.p << " metric at " << metric.size() << " vertices";
  } else {
    const Boundary_layer_law& law = *job.boundary_layer;
    const std::vector<int> body = parse_patch_ids(job.body);
    const Tet_mesh_3 mesh(data);
    const double hmax = job.lp.hmax > 0.0 ? job.lp.hmax : detail::bounding_box_diagonal(data);
    metric = boundary_layer_metric_at_vertices(mesh, body, law, hmax);
    metric.resize(data.points.size());
    std::string with;
    if (field) {
      Lp_parameters q = job.lp;
      q.hgrad = 0.0;
      const std::vector<Metric_3> lp = lp_metric(data, *field, q);
      for (std::size_t v = 0; v < metric.size(); ++v) metric[v] = intersection(metric[v], lp[v]);
      with = ", intersected with the Lp metric of " + job.field;
    }
    if (!job.background.empty()) {
      const Solution_data sol = io::read_solution(job.background);
      io::check_solution_size(sol, data.points.size(), job.background);
      const auto background = Vertex_metric_field::from_solution(sol, job.background);
      for (std::size_t v = 0; v < metric.size(); ++v) metric[v] = intersection(metric[v], background.metrics()[v]);
      with += ", intersected with " + job.background;
    }
    if (job.lp.hgrad > 0.0) {
      std::vector<Vector_3> points;
      for (const auto& p : data.points) points.emplace_back(p[0], p[1], p[2]);
      gradate(metric, points, unique_edges(data.tetrahedra), {.beta = job.lp.hgrad});
    }
    what << job.mesh << " -> " << job.output << ": boundary-layer metric at " << metric.size() << " vertices (h0 "
         << law.h0 << ", growth " << law.growth << ", thickness " << law.thickness() << ", hmax " << hmax << with
         << ")";
  }
  io::write_solution(job.output, to_solution(metric), job.write);
  what << ", complexity " << metric_complexity(data, metric) << "\n";
  return what.str();
}

}  // namespace Anisotropic_remeshing_3

#endif
