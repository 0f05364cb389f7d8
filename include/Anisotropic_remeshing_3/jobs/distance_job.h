// Anisotropic_remeshing_3 — the job of `ar3 distance`: how far a mesh file's
// boundary lies from its true geometry (a text geometry, a surface mesh or a
// CAD model), per patch (geometry/surface_distance.h).
//
//   const Distance_job_result r = run_distance_job({.mesh = "out.mesh", .geometry = "model.step"});
//   std::cout << r.text;
#ifndef ANISOTROPIC_REMESHING_3_JOBS_DISTANCE_JOB_H
#define ANISOTROPIC_REMESHING_3_JOBS_DISTANCE_JOB_H

#include <Anisotropic_remeshing_3/jobs/geometry_source.h>
#include <Anisotropic_remeshing_3/geometry/surface_distance.h>
#include <Anisotropic_remeshing_3/jobs/metric_source.h>

#include <string>

namespace Anisotropic_remeshing_3 {

struct Distance_job {
  std::string mesh{}, geometry{};
  std::string report{};  ///< the JSON report's file (checked here, written by the caller), or empty
};

struct Distance_job_result {
  Surface_distance_report report{};
  std::string text{};  ///< what `ar3 distance` prints: the CAD association (a model) and the distances per patch
};

inline Distance_job_result run_distance_job(const Distance_job& job) {
  if (job.geometry.empty()) throw Request_error("missing --geometry FILE");
  if (!job.report.empty()) jobs::check_output_folder(job.report);
  const Mesh_data mesh = io::read_mesh(job.mesh);
  const Geometry_file geometry(job.geometry, mesh);
  Distance_job_result r;
#ifdef AR3_HAVE_OCCT
  if (geometry.cad()) r.text = geometry.cad()->association_text();
#endif
  r.report = surface_distance(mesh, geometry.projector());
  r.text += job.mesh + ": distance to " + geometry.description() + "\n" + surface_distance_text(r.report);
  return r;
}

}  // namespace Anisotropic_remeshing_3

#endif
