// Anisotropic_remeshing_3 — the jobs of `ar3 interpolate` (solution fields
// carried from an old mesh to a new one) and `ar3 error` (the interpolation
// error of a mesh, or of a solution, for an analytic field), on files.
//
//   std::cout << run_interpolate_job({.old_mesh = "a.mesh", .old_solution = "a.sol",
//                                     .new_mesh = "b.mesh", .output = "b.sol"});
//   const Error_job_result e = run_error_job({.mesh = "b.mesh", .field = "tanh-plane"});
#ifndef ANISOTROPIC_REMESHING_3_JOBS_FIELD_JOBS_H
#define ANISOTROPIC_REMESHING_3_JOBS_FIELD_JOBS_H

#include <Anisotropic_remeshing_3/interpolation_error.h>
#include <Anisotropic_remeshing_3/jobs/loop_job.h>
#include <Anisotropic_remeshing_3/jobs/metric_source.h>
#include <Anisotropic_remeshing_3/solution_interpolation.h>

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

namespace Anisotropic_remeshing_3 {

/// What `ar3 interpolate` is asked.
struct Interpolate_job {
  std::string old_mesh{}, old_solution{}, new_mesh{}, output{};  ///< output: .sol/.solb, or .cgns (NEW with the fields)
  bool overwrite = false;
  io::Write_options write{};
};

/// Checks, interpolates every field and writes; returns the line that says what was done.
inline std::string run_interpolate_job(const Interpolate_job& job) {
  if (job.output.empty()) throw Request_error("missing -o NEW.sol");
  if (!job.overwrite)
    for (const std::string& in : {job.old_mesh, job.old_solution, job.new_mesh})
      io::check_not_same_file(in, job.output);
  jobs::check_output_folder(job.output);
  const Mesh_data old_mesh = io::read_mesh(job.old_mesh), new_mesh = io::read_mesh(job.new_mesh);
  const Solution_data old_sol = io::read_solution(job.old_solution);
  io::check_solution_size(old_sol, old_mesh.points.size(), job.old_solution);
  Interpolation_stats stats;
  const Solution_data new_sol = interpolate_solution(old_mesh, old_sol, new_mesh, stats);
  if (text_format::lower_extension(job.output) == ".cgns")
    io::write_mesh_with_solution(job.output, new_mesh, new_sol);
  else
    io::write_solution(job.output, new_sol, job.write);
  std::ostringstream s;
  s << job.old_solution << " -> " << job.output << ": " << new_sol.fields.size() << " field(s) at " << stats.points
    << " points (" << stats.fallback_calls << " located by the AABB fallback, " << stats.outside
    << " outside the old mesh)\n";
  return s.str();
}

/// What `ar3 error` is asked.
struct Error_job {
  std::string mesh{}, field{};  ///< the mesh file, the analytic field's name
  std::string solution{};       ///< a .sol whose first (scalar) field is compared with the exact one, or empty
};

struct Error_job_result {
  Scalar_field_3 field{};
  std::size_t vertices = 0, tets = 0;
  Interpolation_error mesh_error{};  ///< of the exact field's interpolant on the mesh
  /// With a solution: the largest difference at a vertex (and which, from 0) and its interpolant's error.
  std::optional<Interpolation_error> solution_error{};
  double solution_vertex_difference = 0.0;
  std::size_t worst_vertex = 0;
  std::string text{};  ///< what `ar3 error` prints
};

inline Error_job_result run_error_job(const Error_job& job) {
  Error_job_result r;
  r.field = analytic_field_by_name(job.field);
  const Mesh_data mesh = io::read_mesh(job.mesh);
  r.vertices = mesh.points.size(), r.tets = mesh.tetrahedra.size();
  const std::vector<double> exact = evaluate_at_vertices(mesh, r.field);
  r.mesh_error = interpolation_error(mesh, exact, r.field);
  std::ostringstream s;
  s << job.mesh << ": field " << r.field.name << " = " << r.field.formula << "\n  " << r.vertices << " vertices, "
    << r.tets << " tetrahedra, volume " << r.mesh_error.volume << "\n  interpolation error of the mesh: L2 "
    << r.mesh_error.l2 << ", max " << r.mesh_error.linf << "\n";
  if (!job.solution.empty()) {
    const Solution_data sol = io::read_solution(job.solution);
    io::check_solution_size(sol, mesh.points.size(), job.solution);
    if (sol.fields.empty() || sol.fields[0].kind != Field_kind::scalar)
      throw Error(job.solution + ": the first field must be a scalar field");
    const std::vector<double>& values = sol.fields[0].values;
    for (std::size_t v = 0; v < values.size(); ++v)
      if (const double d = std::abs(values[v] - exact[v]); !(d <= r.solution_vertex_difference))
        r.solution_vertex_difference = d, r.worst_vertex = v;
    r.solution_error = interpolation_error(mesh, values, r.field);
    s << "  " << job.solution << " against the field: largest vertex difference " << r.solution_vertex_difference
      << " (vertex " << r.worst_vertex + 1 << "), L2 error " << r.solution_error->l2 << "\n";
  }
  r.text = s.str();
  return r;
}

}  // namespace Anisotropic_remeshing_3

#endif
