// Anisotropic_remeshing_3 — reading a CAD model (STEP, IGES, BRep) with
// OpenCASCADE, part of geometry/cad_geometry_3.h (issue "CAD geometry").
//
// read_cad_shape() reads a .step/.stp, .iges/.igs or .brep file into an
// OpenCASCADE shape. OpenCASCADE's messages while reading are collected
// (cad_detail::Message_capture) instead of printed, and given in the Error
// when the file cannot be read; Standard_Failure exceptions are caught and
// turned into Error with their message. Also here: Cad_location (a point on a
// CAD face, edge or vertex, what the projections of geometry/cad_model_3.h
// return) and the small conversions between OpenCASCADE's and Eigen's points.
//
// Needs OpenCASCADE: include it only when AR3_HAVE_OCCT is defined (link the
// ar3_occt target of CMakeLists.txt).
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_READER_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_READER_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/text_format.h>

// OpenCASCADE defines a function-like macro Handle(T), which breaks CGAL
// headers included after it: the CGAL headers the library uses come first
// (include any other CGAL header before this one).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Triangulation_3.h>

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS_Shape.hxx>
#include <XSControl_Reader.hxx>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>
#include <gp_XYZ.hxx>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// A point located on a CAD entity.
struct Cad_location {
  /// The kind of CAD entity.
  enum class Entity { face, edge, vertex };
  Entity entity = Entity::face;
  int id = 0;                ///< 1-based CAD number of the face, edge or vertex
  double u = 0.0, v = 0.0;   ///< face: (u, v); edge: t in u; vertex: unused
  Vector_3 point = Vector_3::Zero();
  Vector_3 normal = Vector_3::Zero();  ///< face projections: the unit normal, oriented as the face
  double distance = 0.0;     ///< from the projected point
  bool ambiguous = false;    ///< on an axis, at a centre or behind a cone's apex
};

/// "face", "edge" or "vertex".
inline const char* entity_name(Cad_location::Entity e) {
  return e == Cad_location::Entity::face ? "face" : e == Cad_location::Entity::edge ? "edge" : "vertex";
}

/// Principal curvatures of a face at a point (BRepLProp_SLProps), with the
/// face-oriented normal: k_max ≥ k_min (signed, OpenCASCADE's convention);
/// the type of geometry/analytic_surface_3.h, not `defined` at singular
/// points (a cone's apex).
using Cad_curvature = Surface_curvature;

namespace cad_detail {

inline Vector_3 vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
inline Vector_3 vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }
inline Vector_3 vec(const gp_Dir& d) { return {d.X(), d.Y(), d.Z()}; }
inline Vector_3 vec(const gp_Vec& d) { return {d.X(), d.Y(), d.Z()}; }
inline gp_Pnt pnt(const Vector_3& p) { return gp_Pnt(p[0], p[1], p[2]); }

using Anisotropic_remeshing_3::text_format::lower_extension;

/// Collects what OpenCASCADE says while reading (instead of its printing to stdout).
class Collecting_printer : public Message_Printer {
 public:
  std::string text() const { return text_; }

 protected:
  void send(const TCollection_AsciiString& s, const Message_Gravity g) const override {
    if (g < Message_Warning) return;
    std::string line = s.ToCString();
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.front()))) line.erase(line.begin());
    if (line.empty()) return;
    if (!text_.empty()) text_ += "; ";
    text_ += line;
  }

 private:
  mutable std::string text_;
};

/// While alive, OpenCASCADE's messages go to a Collecting_printer.
class Message_capture {
 public:
  Message_capture() : printer_(new Collecting_printer) {
    const Handle(Message_Messenger)& m = Message::DefaultMessenger();
    for (Message_SequenceOfPrinters::Iterator it(m->Printers()); it.More(); it.Next()) saved_.push_back(it.Value());
    m->ChangePrinters().Clear();
    m->AddPrinter(printer_);
  }
  ~Message_capture() {
    const Handle(Message_Messenger)& m = Message::DefaultMessenger();
    m->ChangePrinters().Clear();
    for (const auto& p : saved_) m->AddPrinter(p);
  }
  Message_capture(const Message_capture&) = delete;
  Message_capture& operator=(const Message_capture&) = delete;
  std::string text() const { return printer_->text(); }

 private:
  Handle(Collecting_printer) printer_;
  std::vector<Handle(Message_Printer)> saved_;
};

inline std::string status_text(IFSelect_ReturnStatus s) {
  switch (s) {
    case IFSelect_RetVoid: return "nothing was read (empty or not a model file)";
    case IFSelect_RetDone: return "done";
    case IFSelect_RetError: return "error in the data";
    case IFSelect_RetFail: return "reading failed";
    case IFSelect_RetStop: return "reading stopped";
  }
  return "unknown status";
}

inline std::string failure_text(const Standard_Failure& e) {
  const char* m = e.GetMessageString();
  return std::string(e.DynamicType()->Name()) + (m && *m ? std::string(": ") + m : std::string());
}

/// x with 3 significant digits (messages).
inline std::string format_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

}  // namespace cad_detail

/// Reads a STEP (.step, .stp), IGES (.iges, .igs) or BRep (.brep) file.
inline TopoDS_Shape read_cad_shape(const std::string& path) {
  const std::string ext = cad_detail::lower_extension(path);
  const bool step = ext == ".step" || ext == ".stp", iges = ext == ".iges" || ext == ".igs", brep = ext == ".brep";
  if (!step && !iges && !brep)
    throw Error(path + ": not a CAD model file (expected .step, .stp, .iges, .igs or .brep)");
  {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(path + ": cannot open the CAD model");
  }
  TopoDS_Shape shape;
  cad_detail::Message_capture capture;
  const std::string kind = step ? "STEP" : iges ? "IGES" : "BRep";
  try {
    OCC_CATCH_SIGNALS
    if (step || iges) {
      std::unique_ptr<XSControl_Reader> reader;
      if (step) reader = std::make_unique<STEPControl_Reader>();
      else reader = std::make_unique<IGESControl_Reader>();
      const IFSelect_ReturnStatus s = reader->ReadFile(path.c_str());
      if (s != IFSelect_RetDone) {
        const std::string said = capture.text();
        throw Error(path + ": OpenCASCADE could not read it as " + kind + " (" + cad_detail::status_text(s) + ")" +
                    (said.empty() ? std::string() : ": " + said));
      }
      if (reader->TransferRoots() == 0) {
        const std::string said = capture.text();
        throw Error(path + ": OpenCASCADE read the " + kind + " file but found no shape to transfer" +
                    (said.empty() ? std::string() : ": " + said));
      }
      shape = reader->OneShape();
    } else {
      BRep_Builder builder;
      if (!BRepTools::Read(shape, path.c_str(), builder)) {
        const std::string said = capture.text();
        throw Error(path + ": OpenCASCADE could not read it as BRep" + (said.empty() ? std::string() : ": " + said));
      }
    }
  } catch (const Standard_Failure& e) {
    throw Error(path + ": OpenCASCADE failed reading the " + kind + " file: " + cad_detail::failure_text(e));
  }
  if (shape.IsNull()) throw Error(path + ": the " + kind + " file holds no shape");
  if (!TopExp_Explorer(shape, TopAbs_FACE).More()) throw Error(path + ": the " + kind + " model has no faces");
  return shape;
}

}  // namespace Anisotropic_remeshing_3

#endif
