// Anisotropic_remeshing_3 — the job of `ar3 loop`: the adaptive loop of the
// paper's Section 2.2 (field, Lp metric, adapt, interpolate) on a mesh file
// with an analytic field in place of a solver, checked, run and written.
//
//   Loop_job job{.input = "cube.mesh", .output = "out.vtu", .field = "tanh-plane"};
//   job.loop.lp.complexity = 4000;
//   const Loop_job_result r = run_loop_job(job, std::cout);
//   std::cout << loop_job_summary(job, r);
#ifndef ANISOTROPIC_REMESHING_3_JOBS_LOOP_JOB_H
#define ANISOTROPIC_REMESHING_3_JOBS_LOOP_JOB_H

#include <Anisotropic_remeshing_3/adaptive_loop.h>
#include <Anisotropic_remeshing_3/interpolation_error.h>
#include <Anisotropic_remeshing_3/jobs/metric_source.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <filesystem>
#include <ostream>
#include <sstream>
#include <string>

namespace Anisotropic_remeshing_3 {

/// What `ar3 loop` is asked (doc/ar3.md).
struct Loop_job {
  std::string input{}, output{};  ///< the mesh files; the field is written beside the output (OUT.sol)
  std::string field{};            ///< an analytic field by name (analytic_fields::names())
  Adaptive_loop_parameters loop{};
  std::string metric_output{};  ///< the last metric (.sol/.solb), or empty
  std::string report{};         ///< --json REPORT: checked against the other files; written by the caller
  bool quiet = false, overwrite = false;
  io::Write_options write{};
};

struct Loop_job_result {
  Loop_result loop{};
  Scalar_field_3 field{};
  std::string field_output{};  ///< OUT.sol
  double seconds = 0.0;        ///< metric + adapt + interpolation + error, over the cycles
};

/// The analytic field of that name, or a Request_error listing the names.
inline Scalar_field_3 analytic_field_by_name(const std::string& name) {
  if (name.empty()) throw Request_error("missing --field NAME");
  try {
    return analytic_fields::by_name(name);
  } catch (const Error& e) {
    throw Request_error(std::string("--field: ") + e.what());
  }
}

/// Checks, reads, runs the loop (a line per pass and per cycle on `log`
/// unless quiet), validates and writes the mesh, the field beside it and the
/// last metric when asked.
inline Loop_job_result run_loop_job(const Loop_job& job, std::ostream& log) {
  Loop_job_result r;
  r.field = analytic_field_by_name(job.field);
  const Adaptive_loop_parameters& q = job.loop;
  if (job.output.empty()) throw Request_error("missing -o OUT");
  if ((q.lp.complexity != 0.0) == (q.lp.error != 0.0))
    throw Request_error("give exactly one of --complexity N or --error E");
  if (q.cycles < 1) throw Request_error("option --cycles: must be >= 1, got " + std::to_string(q.cycles));
  jobs::check_mesh_output(job.output);
  jobs::check_output_folder(job.output);
  r.field_output = std::filesystem::path(job.output).replace_extension(".sol").string();
  if (!job.metric_output.empty()) jobs::check_output_folder(job.metric_output);
  if (!job.report.empty()) jobs::check_output_folder(job.report);
  jobs::check_distinct_outputs({job.output, r.field_output, job.metric_output, job.report});
  if (!job.overwrite)
    for (const std::string& o : {job.output, r.field_output, job.metric_output, job.report})
      if (!o.empty()) io::check_not_same_file(job.input, o);

  const Mesh_data input = io::read_mesh(job.input);
  throw_if_invalid(input, job.input);
  detail::check_lp_parameters(q.lp);  // before the first cycle: bad parameters fail at once
  if (!job.quiet) {
    std::ostringstream p;
    p << q.lp.p;
    log << "adaptive loop on " << job.input << " (" << input.points.size() << " vertices, " << input.tetrahedra.size()
        << " tetrahedra): field " << r.field.name << " = " << r.field.formula << ", "
        << (q.uniform ? std::string("uniform isotropic metric") : "L" + p.str() + " metric") << ", "
        << (q.lp.complexity > 0 ? "complexity " + std::to_string(long(q.lp.complexity))
                                : "error " + text_format::json_number(q.lp.error))
        << ", " << q.cycles << " cycles\n"
        << pass_line_header(true) << "\n";
  }
  Loop_callbacks cb;
  if (!job.quiet) {
    cb.on_pass = [&log](int cycle, const Pass_report& pr) { log << pass_line(pr, cycle) << std::endl; };
    cb.on_cycle_end = [&log](const Loop_cycle_report& cr) {
      log << loop_cycle_header() << "\n" << loop_cycle_line(cr) << std::endl;
    };
  }
  if (q.adapt.validate_each_pass)
    cb.validator = [](int cycle, int pass, const Tet_mesh_3& mesh) {
      throw_if_invalid(mesh.to_mesh_data(), "mesh after cycle " + std::to_string(cycle) + ", pass " +
                                                std::to_string(pass) + " (an internal error: please report it)");
    };
  r.loop = adaptive_loop(input, r.field, q, cb);
  copy_names(input, r.loop.mesh);
  throw_if_invalid(r.loop.mesh, "adapted mesh (an internal error: please report it; nothing was written)");

  Solution_data field;
  field.vertex_count = r.loop.mesh.points.size();
  field.fields.push_back({r.field.name, Field_kind::scalar, r.loop.field});
  io::write_solution(r.field_output, field);
  if (!job.metric_output.empty()) io::write_solution(job.metric_output, to_solution(r.loop.metric), job.write);
  jobs::write_mesh_for_users(job.output, r.loop.mesh, r.loop.metric, true, job.write, field.fields);
  for (const auto& c : r.loop.cycles)
    r.seconds += c.seconds_metric + c.seconds_adapt + c.seconds_interpolate + c.seconds_error;
  return r;
}

/// The closing lines of `ar3 loop`: the cycle table, the files, the last statistics.
inline std::string loop_job_summary(const Loop_job& job, const Loop_job_result& r) {
  std::ostringstream s;
  s << loop_cycle_header() << "\n";
  for (const auto& c : r.loop.cycles) s << loop_cycle_line(c) << "\n";
  s << "wrote " << job.output << " and " << r.field_output << " (field " << r.field.name << ")"
    << (job.metric_output.empty() ? "" : " and " + job.metric_output)
    << (job.report.empty() ? "" : " and " + job.report) << " (" << r.seconds << " s)\n"
    << job.output << " (metric of the last cycle)\n"
    << format_statistics(r.loop.cycles.back().statistics);
  return s.str();
}

}  // namespace Anisotropic_remeshing_3

#endif
