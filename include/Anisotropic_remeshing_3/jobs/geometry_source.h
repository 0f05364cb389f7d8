// Anisotropic_remeshing_3 — the geometry named by --geometry FILE, whatever
// its kind, behind the one Boundary_projector the engine uses. In jobs/, not
// geometry/: it reads files of every kind (a surface mesh through io/).
#ifndef ANISOTROPIC_REMESHING_3_JOBS_GEOMETRY_SOURCE_H
#define ANISOTROPIC_REMESHING_3_JOBS_GEOMETRY_SOURCE_H

#include <Anisotropic_remeshing_3/geometry/boundary_projector.h>
#include <Anisotropic_remeshing_3/geometry/geometry_file.h>
#include <Anisotropic_remeshing_3/geometry/reference_surface_3.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#ifdef AR3_HAVE_OCCT
#include <Anisotropic_remeshing_3/geometry/cad_geometry_3.h>
#endif

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <string>

namespace Anisotropic_remeshing_3 {

class Cad_geometry_3;  // geometry/cad_geometry_3.h, with OpenCASCADE (AR3_HAVE_OCCT)

/// A CAD model file, by its extension: .step .stp .iges .igs .brep.
inline bool is_cad_model_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep";
}

/// The true geometry given on the command line (--geometry FILE): the text
/// format above (analytic surfaces per patch, checked against the mesh's
/// patches), or a surface mesh — .stl (one patch, id 1), or .mesh/.meshb
/// triangles whose refs are the patch ids — as a reference triangulation, or
/// a CAD model (.step/.stp, .iges/.igs, .brep; needs OpenCASCADE) whose faces
/// are matched to the mesh's patches by distance (geometry/cad_geometry_3.h).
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
    } else if (is_cad_model_path(path)) {
#ifdef AR3_HAVE_OCCT
      auto cad = std::make_shared<Cad_geometry_3>(path, mesh);
      projector_ = Boundary_projector(*cad);
      cad_ = std::move(cad);
#else
      throw Error(path + ": a CAD model (" + ext +
                  "), but this program was built without OpenCASCADE: install libocct-modeling-algorithms-dev and "
                  "libocct-data-exchange-dev and configure with -DAR3_WITH_OCCT=ON, or give the geometry as a "
                  ".geometry file or a surface mesh");
#endif
    } else {
      auto analytic = std::make_shared<Analytic_geometry_3>(read_geometry(path));
      bind_to_mesh(*analytic, mesh, path);
      analytic_ = std::move(analytic);
      projector_ = Boundary_projector(*analytic_);
    }
  }
  Geometry_file(const Geometry_file&) = delete;
  Geometry_file& operator=(const Geometry_file&) = delete;

  const Boundary_projector& projector() const { return projector_; }
  const Analytic_geometry_3* analytic() const { return analytic_.get(); }
  /// The analytic surfaces, shared (null unless the file is a .geometry file).
  std::shared_ptr<const Analytic_geometry_3> shared_analytic() const { return analytic_; }
  const Reference_surface_3* reference() const { return reference_.get(); }
  /// The CAD geometry (null unless the file is a CAD model).
  const Cad_geometry_3* cad() const { return cad_.get(); }
  /// The CAD geometry, shared (null unless the file is a CAD model): for fields that outlive the job's scope.
  std::shared_ptr<const Cad_geometry_3> shared_cad() const { return cad_; }
  /// "PATH (patch 5 cylinder, ...)" for progress lines.
  std::string description() const {
    std::string d = path_ + " (";
    if (analytic_) {
      bool first = true;
      for (const auto& [patch, surface] : analytic_->surfaces())
        d += (first ? "" : ", ") + std::string("patch ") + std::to_string(patch) + " " + surface.name(), first = false;
    } else if (cad_) {
#ifdef AR3_HAVE_OCCT
      d += "CAD model";
      for (const auto& p : cad_->association().patches) {
        // Appended piece by piece (GCC 12 warns, -Wrestrict, on "literal" + string temporaries).
        std::string ids, kinds;
        for (std::size_t k = 0; k < p.faces.size(); ++k) {
          if (k) ids += '+', kinds += '+';
          ids += std::to_string(p.faces[k]);
          kinds += cad_->model().face_kind(p.faces[k]);
        }
        d += ", patch ";
        d += std::to_string(p.patch);
        d += p.faces.size() > 1 ? " faces " : " face ";
        d += ids;
        d += ' ';
        d += kinds;
      }
#endif
    } else {
      d += "reference triangulation";
    }
    return d + ")";
  }

 private:
  std::string path_;
  std::shared_ptr<const Analytic_geometry_3> analytic_;
  std::unique_ptr<Reference_surface_3> reference_;
  std::shared_ptr<const Cad_geometry_3> cad_;  // shared_ptr: complete or not, the class has one layout
  Boundary_projector projector_;
};

}  // namespace Anisotropic_remeshing_3

#endif
