// Anisotropic_remeshing_3 — the geometry named by --geometry FILE, whatever
// its kind, behind the one Boundary_projector the engine uses.
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_GEOMETRY_SOURCE_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_GEOMETRY_SOURCE_H

#include <Anisotropic_remeshing_3/geometry/geometry_file.h>
#include <Anisotropic_remeshing_3/geometry/reference_surface_3.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <string>

namespace Anisotropic_remeshing_3 {

/// The true geometry given on the command line (--geometry FILE): the text
/// format above (analytic surfaces per patch, checked against the mesh's
/// patches), or a surface mesh — .stl (one patch, id 1), or .mesh/.meshb
/// triangles whose refs are the patch ids — as a reference triangulation.
class Geometry_file {
 public:
  Geometry_file(const std::string& path, const Mesh_data& mesh) : path_(path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".stl") {
      reference_ = std::make_unique<Reference_surface_3>(Reference_surface_3::from_stl(path));
      projector_ = Boundary_projector(*reference_);
    } else if (ext == ".mesh" || ext == ".meshb") {
      reference_ = std::make_unique<Reference_surface_3>(io::read_mesh(path), path);
      projector_ = Boundary_projector(*reference_);
    } else {
      analytic_ = std::make_unique<Analytic_geometry_3>(read_geometry(path));
      bind_to_mesh(*analytic_, mesh, path);
      projector_ = Boundary_projector(*analytic_);
    }
  }
  Geometry_file(const Geometry_file&) = delete;
  Geometry_file& operator=(const Geometry_file&) = delete;

  const Boundary_projector& projector() const { return projector_; }
  const Analytic_geometry_3* analytic() const { return analytic_.get(); }
  const Reference_surface_3* reference() const { return reference_.get(); }
  /// "PATH (patch 5 cylinder, ...)" for progress lines.
  std::string description() const {
    std::string d = path_ + " (";
    if (analytic_) {
      bool first = true;
      for (const auto& [patch, surface] : analytic_->surfaces())
        d += (first ? "" : ", ") + std::string("patch ") + std::to_string(patch) + " " + surface.name(), first = false;
    } else {
      d += "reference triangulation";
    }
    return d + ")";
  }

 private:
  std::string path_;
  std::unique_ptr<Analytic_geometry_3> analytic_;
  std::unique_ptr<Reference_surface_3> reference_;
  Boundary_projector projector_;
};

}  // namespace Anisotropic_remeshing_3

#endif
