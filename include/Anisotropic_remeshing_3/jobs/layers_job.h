// Anisotropic_remeshing_3 — the job of `ar3 layers`: boundary layers added
// layer by layer on the body patches of a mesh file (boundary_layers.h),
// measured, marked (the layers' vertex references), validated and written.
//
//   Layers_job job{.input = "sib.mesh", .output = "layers.mesh"};
//   job.options.body = {7};
//   job.options.law.h0 = 1e-3;
//   const Layers_job_result r = run_layers_job(job);
//   std::cout << r.summary;
#ifndef ANISOTROPIC_REMESHING_3_JOBS_LAYERS_JOB_H
#define ANISOTROPIC_REMESHING_3_JOBS_LAYERS_JOB_H

#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/boundary_layers.h>
#include <Anisotropic_remeshing_3/jobs/metric_source.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <string>

namespace Anisotropic_remeshing_3 {

/// What `ar3 layers` is asked (doc/ar3.md, doc/boundary_layers.md).
struct Layers_job {
  std::string input{}, output{};
  Boundary_layer_options options{};
  bool overwrite = false;
  io::Write_options write{};
};

struct Layers_job_result {
  std::string summary{};  ///< the lines `ar3 layers` prints: the layers' figures and the wall columns
  std::string json{};     ///< the same figures as a JSON object
};

/// Checks, adds the layers, validates (an invalid result is not written) and writes.
inline Layers_job_result run_layers_job(const Layers_job& job) {
  if (job.output.empty()) throw Request_error("missing -o OUT");
  if (!job.overwrite) io::check_not_same_file(job.input, job.output);
  jobs::check_output_folder(job.output);
  if (job.options.law.layers < 1) throw Request_error("--layers must be >= 1");
  job.options.law.check();
  const Mesh_data input = io::read_mesh(job.input);
  Tet_mesh_3 mesh(input);
  const Boundary_layer_report r = generate_boundary_layers(mesh, job.options);
  const Boundary_layer_measures m = measure_boundary_layers(mesh, r, job.options.law);
  Mesh_data result = mark_boundary_layers(mesh, r);  // the layers' vertex references
  copy_names(input, result);
  const Validity_report valid = check_validity(result);
  if (!valid.valid()) throw Error("boundary layers: the result is not valid (not written): " + valid.summary());
  io::write_mesh(job.output, result, job.write);
  const Wall_column_measures w = measure_wall_columns(mesh, job.options.body, job.options.law);
  return {job.input + " -> " + job.output + ": " + boundary_layer_summary(r, m, job.options.law) + "  " +
              wall_column_summary(w, job.options.law),
          boundary_layer_json(job.input, r, m, w, job.options.law, valid.valid())};
}

}  // namespace Anisotropic_remeshing_3

#endif
