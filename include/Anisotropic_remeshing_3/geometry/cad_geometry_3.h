// Anisotropic_remeshing_3 — a CAD model (STEP, IGES, BRep, read by
// OpenCASCADE) as the true geometry of the boundary (issue "CAD geometry").
//
// Cad_model_3 reads the model and numbers its faces, edges and vertices as
// OpenCASCADE's TopExp::MapShapes does (1-based, in exploration order: the
// "CAD face numbers" tessellators usually write as triangle refs). It projects
// a point onto a face, an edge or a vertex:
//   - on a face: the closest point of the face's surface — in closed form for
//     planes, cylinders, cones, spheres and tori (the formulas of
//     analytic_surface_3.h, exact to rounding; planes with an axis-aligned
//     normal give that coordinate exactly), otherwise OpenCASCADE's local
//     closest-point search (Extrema_GenLocateExtPS) started from a guess: the
//     caller's (u, v) when it has one (e.g. a neighbour's), else the nearest of
//     a grid of samples of the face, polished by Newton steps (OpenCASCADE's
//     searches stop near 1e-8) — then kept inside the face's trimmed region:
//     when the (u, v) is outside the face (farther than the model's
//     tolerance; a comparison for faces that are their (u, v) box, else the
//     face's trim polygon, built once: its pcurves sampled in (u, v), each
//     segment with a bound of the curve's distance to it; the parity of the
//     crossings decides away from the trim, the distance to the pcurve itself
//     (Newton) near it, and OpenCASCADE's classifier only for a point near
//     the trim but off it), the point goes to the closest point
//     of the face's boundary, searched on the edges' curves *on this face's
//     surface* (pcurves), so the result is on the surface to rounding;
//   - on an edge: the closest point of the edge's 3D curve in its range;
//   - on a vertex: the vertex.
// Principal curvatures and directions of a face (BRepLProp_SLProps) feed the
// CAD variant of the surface metric (metric_fields/cad_surface_metric.h).
//
// Cad_geometry_3 binds a model to a mesh: every boundary patch (triangle ref)
// is associated with the CAD face its vertices lie on, by distance (whatever
// numbering the tessellation used): a face is a candidate when all the patch's
// vertices are within the matching tolerance of it, and among candidates the
// one nearest the triangles' centroids wins; a patch with no candidate, or
// with two candidates the centroids cannot tell apart, is refused (Error
// listing every such patch and the nearest faces). Ridges (boundary edges
// between two patches) are associated with the CAD edges the two faces share,
// corners (vertices on three or more patches, or ending a ridge) with CAD
// vertices, both checked by distance. It models Surface_geometry_3: project(patch, p)
// is the trimmed face projection of the patch's face, and project_ridge(a,
// b, p) the closest point of the CAD edges faces a and b share: the engine
// starts ridge points there and refines them onto both faces, so boundary
// vertices end on their face.
//
// Cad_vertex_record / write_cad_association / read_cad_association: the
// side file giving, per boundary vertex of a mesh, its CAD entity (face with
// (u, v), edge with t, or vertex) — format in doc/cad.md.
//
// Errors are Error with the file's name; OpenCASCADE's exceptions
// (Standard_Failure) are caught and their message passed on. Not thread safe:
// the surface evaluators of OpenCASCADE keep caches (the engine is serial).
//
// Needs OpenCASCADE: include it only when AR3_HAVE_OCCT is defined (link the
// ar3_occt target of CMakeLists.txt).
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_GEOMETRY_3_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_GEOMETRY_3_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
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

#include <Adaptor3d_CurveOnSurface.hxx>
#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <ElSLib.hxx>
#include <Extrema_ExtPC.hxx>
#include <Extrema_GenLocateExtPS.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom2dAdaptor_Curve.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec2d.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Vertex.hxx>
#include <XSControl_Reader.hxx>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// A point located on a CAD entity.
struct Cad_location {
  enum class Entity { face, edge, vertex };
  Entity entity = Entity::face;
  int id = 0;                ///< 1-based CAD number of the face, edge or vertex
  double u = 0.0, v = 0.0;   ///< face: (u, v); edge: t in u; vertex: unused
  Vector_3 point = Vector_3::Zero();
  Vector_3 normal = Vector_3::Zero();  ///< face projections: the unit normal, oriented as the face
  double distance = 0.0;     ///< from the projected point
  bool ambiguous = false;    ///< on an axis, at a centre or behind a cone's apex
};

inline const char* entity_name(Cad_location::Entity e) {
  return e == Cad_location::Entity::face ? "face" : e == Cad_location::Entity::edge ? "edge" : "vertex";
}

/// Principal curvatures of a face at a point (BRepLProp_SLProps), with the
/// face-oriented normal: k_max ≥ k_min (signed, OpenCASCADE's convention).
/// Principal curvatures of a face (geometry/analytic_surface_3.h); not
/// `defined` at singular points (a cone's apex).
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

/// A CAD model: its faces, edges and vertices, and projections onto them.
class Cad_model_3 {
 public:
  /// Reads a .step/.stp, .iges/.igs or .brep file.
  static Cad_model_3 read(const std::string& path) { return Cad_model_3(read_cad_shape(path), path); }

  Cad_model_3(const TopoDS_Shape& shape, std::string source) : shape_(shape), source_(std::move(source)) {
    try {
      OCC_CATCH_SIGNALS
      build();
    } catch (const Standard_Failure& e) {
      throw Error(source_ + ": OpenCASCADE failed on the model: " + cad_detail::failure_text(e));
    }
  }

  const std::string& source() const { return source_; }
  const TopoDS_Shape& shape() const { return shape_; }
  int face_count() const { return int(faces_.size()); }
  int edge_count() const { return int(edges_.size()); }
  int vertex_count() const { return int(vertices_.size()); }
  const TopoDS_Face& face(int f) const { return face_data(f).face; }
  const TopoDS_Edge& edge(int e) const { return edge_data(e).edge; }
  /// "plane", "cylinder", "cone", "sphere", "torus", "bspline", ... of face f.
  const std::string& face_kind(int f) const { return face_data(f).kind; }
  const std::string& edge_kind(int e) const { return edge_data(e).kind; }
  bool edge_degenerate(int e) const { return edge_data(e).degenerate; }
  Vector_3 vertex_point(int v) const { check(v, vertex_count(), "vertex"); return vertices_[v - 1]; }
  /// The non-degenerate edges bounding face f, and the faces an edge bounds.
  const std::vector<int>& face_edges(int f) const { return face_data(f).edges; }
  const std::vector<int>& edge_faces(int e) const { return edge_data(e).faces; }
  const std::array<int, 2>& edge_vertices(int e) const { return edge_data(e).vertices; }
  /// The diagonal of the model's bounding box, and the largest tolerance of its faces, edges, vertices.
  double diagonal() const { return diagonal_; }
  double tolerance() const { return tolerance_; }
  /// A lower bound of the distance from p to face f (its bounding box).
  double face_box_distance(int f, const Vector_3& p) const {
    const Face_data& d = face_data(f);
    return (p - p.cwiseMax(d.box_min).cwiseMin(d.box_max)).norm();
  }

  /// The closest point of face f to p, inside the face's trimmed region.
  /// `uv_guess`: a starting (u, v) for surfaces without a closed form (e.g.
  /// a neighbour's); otherwise the nearest sample of the face is used.
  Cad_location project_on_face(int f, const Vector_3& p, const std::optional<std::array<double, 2>>& uv_guess = {}) const {
    const Face_data& d = face_data(f);
    try {
      OCC_CATCH_SIGNALS
      Cad_location r = project_on_surface(d, p, uv_guess);
      r.id = f;
      if (inside(d, r.u, r.v)) return r;
      return project_on_boundary(d, p, r);
    } catch (const Standard_Failure& e) {
      throw Error(source_ + ": OpenCASCADE failed projecting onto face " + std::to_string(f) + ": " +
                  cad_detail::failure_text(e));
    }
  }

  /// The closest point of edge e's curve (in its range) to p; entity edge, parameter in u.
  Cad_location project_on_edge(int e, const Vector_3& p) const {
    const Edge_data& d = edge_data(e);
    Cad_location r;
    r.entity = Cad_location::Entity::edge;
    r.id = e;
    try {
      OCC_CATCH_SIGNALS
      const auto [t, q] = closest_on_curve(*d.curve, d.first, d.last, p);
      r.u = t, r.point = q;
    } catch (const Standard_Failure& ex) {
      throw Error(source_ + ": OpenCASCADE failed projecting onto edge " + std::to_string(e) + ": " +
                  cad_detail::failure_text(ex));
    }
    r.distance = (r.point - p).norm();
    return r;
  }

  /// Whether (u, v) is inside face f's trimmed region (IN, or ON within the
  /// model's tolerance): a comparison for faces that are their (u, v) box,
  /// else the trim polygon (with OpenCASCADE's classifier near the trim).
  bool in_face(int f, double u, double v) const {
    const Face_data& d = face_data(f);
    try {
      OCC_CATCH_SIGNALS
      return inside(d, u, v);
    } catch (const Standard_Failure& e) {
      throw Error(source_ + ": OpenCASCADE failed classifying a point of face " + std::to_string(f) + ": " +
                  cad_detail::failure_text(e));
    }
  }
  /// OpenCASCADE's own classification of (u, v) on face f (for checks).
  bool in_face_by_occt(int f, double u, double v) const {
    const Face_data& d = face_data(f);
    BRepClass_FaceClassifier c(d.face, gp_Pnt2d(u, v), d.uv_tolerance);
    return c.State() == TopAbs_IN || c.State() == TopAbs_ON;
  }
  /// Classifications the trim polygon left to OpenCASCADE's classifier (near the trim, off it).
  std::size_t classifier_fallbacks() const { return classifier_fallbacks_; }
  /// The face's (u, v) bounds and its model tolerance in (u, v).
  std::array<double, 4> face_uv_bounds(int f) const {
    const Face_data& d = face_data(f);
    return {d.umin, d.umax, d.vmin, d.vmax};
  }
  double face_uv_tolerance(int f) const { return face_data(f).uv_tolerance; }

  /// The point of face f at (u, v).
  Vector_3 face_point(int f, double u, double v) const { return cad_detail::vec(face_data(f).surface->Value(u, v)); }
  Vector_3 edge_point(int e, double t) const { return cad_detail::vec(edge_data(e).curve->Value(t)); }

  /// Principal curvatures and directions of face f at (u, v).
  Cad_curvature curvature(int f, double u, double v) const {
    const Face_data& d = face_data(f);
    Cad_curvature c;
    try {
      OCC_CATCH_SIGNALS
      BRepLProp_SLProps props(*d.surface, u, v, 2, 1e-12 * diagonal_);
      if (!props.IsNormalDefined()) return c;
      c.normal = d.reversed ? Vector_3(-cad_detail::vec(props.Normal())) : cad_detail::vec(props.Normal());
      if (!props.IsCurvatureDefined()) return c;
      c.k_max = props.MaxCurvature();
      c.k_min = props.MinCurvature();
      if (d.reversed) std::swap(c.k_max, c.k_min), c.k_max = -c.k_max, c.k_min = -c.k_min;
      if (props.IsUmbilic()) {  // every direction is principal: any orthonormal pair
        c.d_max = geometry_detail::any_orthogonal(c.normal);
        c.d_min = c.normal.cross(c.d_max);
      } else {
        gp_Dir dmax, dmin;
        props.CurvatureDirections(dmax, dmin);
        c.d_max = cad_detail::vec(dmax), c.d_min = cad_detail::vec(dmin);
        if (d.reversed) std::swap(c.d_max, c.d_min);
      }
      c.defined = true;
    } catch (const Standard_Failure&) {
      c.defined = false;
    }
    return c;
  }

 private:
  struct Boundary_curve {
    int edge = 0;
    Handle(Adaptor3d_CurveOnSurface) curve;  // the pcurve on this face's surface
    double first = 0.0, last = 0.0;
  };
  struct Trim_segment {
    double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
    double slack = 0.0;      // the pcurve between t0 and t1 is within this of the chord
    int curve = 0;           // index into Face_data::boundary
    double t0 = 0, t1 = 0;   // the pcurve's parameters at the ends
  };
  struct Face_data {
    TopoDS_Face face;
    Handle(BRepAdaptor_Surface) surface;
    std::string kind;
    std::optional<Analytic_surface_3> analytic;
    double normal_sign = 1.0;  // analytic normal × this = the face-oriented normal
    bool reversed = false;
    double umin = 0, umax = 0, vmin = 0, vmax = 0;
    double uv_tolerance = 1e-9;  // the model's 3D tolerance in the (u, v) of this surface
    bool rectangle = false;      // the face is its (u, v) bounding box: no classifier needed
    std::vector<int> edges;
    std::vector<Boundary_curve> boundary;
    std::vector<std::pair<std::array<double, 2>, Vector_3>> samples;  // (u, v) and point, inside the face
    Vector_3 box_min = Vector_3::Constant(-1e300), box_max = Vector_3::Constant(1e300);  // bounding box
    std::shared_ptr<BRepTopAdaptor_FClass2d> classifier;  // built once per face (not per projection)
    // The trim polygon: every pcurve of the face sampled in (u, v), each
    // segment with a bound of the curve's distance to its chord (`slack`).
    // A (u, v) farther from every segment than its slack is classified by
    // the parity of the crossings; a nearer one by the distance to the
    // curve itself (ON within uv_tolerance), else by `classifier`.
    std::vector<Trim_segment> trim;
    double trim_extent = 0.0;  // of the (u, v) box, for the near test
    // Warm start of the general search: the last projection onto this face
    // (the engine projects points near each other one after the other).
    mutable std::optional<std::pair<std::array<double, 2>, Vector_3>> last;
  };
  struct Edge_data {
    TopoDS_Edge edge;
    Handle(BRepAdaptor_Curve) curve;
    std::string kind;
    double first = 0.0, last = 0.0;
    bool degenerate = false;
    std::vector<int> faces;
    std::array<int, 2> vertices{0, 0};
  };

  static void check(int i, int n, const char* what) {
    if (i < 1 || i > n) throw Error(std::string("CAD ") + what + " " + std::to_string(i) + " does not exist (1.." + std::to_string(n) + ")");
  }
  const Face_data& face_data(int f) const { check(f, face_count(), "face"); return faces_[f - 1]; }
  const Edge_data& edge_data(int e) const { check(e, edge_count(), "edge"); return edges_[e - 1]; }

  static std::string surface_kind(GeomAbs_SurfaceType t) {
    switch (t) {
      case GeomAbs_Plane: return "plane";
      case GeomAbs_Cylinder: return "cylinder";
      case GeomAbs_Cone: return "cone";
      case GeomAbs_Sphere: return "sphere";
      case GeomAbs_Torus: return "torus";
      case GeomAbs_BezierSurface: return "bezier";
      case GeomAbs_BSplineSurface: return "bspline";
      case GeomAbs_SurfaceOfRevolution: return "revolution";
      case GeomAbs_SurfaceOfExtrusion: return "extrusion";
      case GeomAbs_OffsetSurface: return "offset";
      default: return "other";
    }
  }
  static std::string curve_kind(GeomAbs_CurveType t) {
    switch (t) {
      case GeomAbs_Line: return "line";
      case GeomAbs_Circle: return "circle";
      case GeomAbs_Ellipse: return "ellipse";
      case GeomAbs_Hyperbola: return "hyperbola";
      case GeomAbs_Parabola: return "parabola";
      case GeomAbs_BezierCurve: return "bezier";
      case GeomAbs_BSplineCurve: return "bspline";
      case GeomAbs_OffsetCurve: return "offset";
      default: return "other";
    }
  }

  void build() {
    TopTools_IndexedMapOfShape faces, edges, vertices;
    TopExp::MapShapes(shape_, TopAbs_FACE, faces);
    TopExp::MapShapes(shape_, TopAbs_EDGE, edges);
    TopExp::MapShapes(shape_, TopAbs_VERTEX, vertices);
    Bnd_Box box;
    BRepBndLib::Add(shape_, box);
    if (!box.IsVoid()) {
      double x0, y0, z0, x1, y1, z1;
      box.Get(x0, y0, z0, x1, y1, z1);
      diagonal_ = std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
    }
    if (!(diagonal_ > 0.0) || !std::isfinite(diagonal_)) diagonal_ = 1.0;
    for (int i = 1; i <= vertices.Extent(); ++i) {
      const TopoDS_Vertex& v = TopoDS::Vertex(vertices(i));
      vertices_.push_back(cad_detail::vec(BRep_Tool::Pnt(v)));
      tolerance_ = std::max(tolerance_, BRep_Tool::Tolerance(v));
    }
    for (int i = 1; i <= edges.Extent(); ++i) {
      Edge_data d;
      d.edge = TopoDS::Edge(edges(i));
      d.degenerate = BRep_Tool::Degenerated(d.edge);
      tolerance_ = std::max(tolerance_, BRep_Tool::Tolerance(d.edge));
      TopoDS_Vertex a, b;
      TopExp::Vertices(d.edge, a, b);
      if (!a.IsNull()) d.vertices[0] = vertices.FindIndex(a);
      if (!b.IsNull()) d.vertices[1] = vertices.FindIndex(b);
      if (!d.degenerate && BRep_Tool::IsGeometric(d.edge)) {
        d.curve = new BRepAdaptor_Curve(d.edge);
        d.first = d.curve->FirstParameter(), d.last = d.curve->LastParameter();
        d.kind = curve_kind(d.curve->GetType());
      } else {
        d.kind = d.degenerate ? "degenerate" : "no curve";
      }
      edges_.push_back(std::move(d));
    }
    for (int i = 1; i <= faces.Extent(); ++i) {
      Face_data d;
      d.face = TopoDS::Face(faces(i));
      d.reversed = d.face.Orientation() == TopAbs_REVERSED;
      tolerance_ = std::max(tolerance_, BRep_Tool::Tolerance(d.face));
      d.surface = new BRepAdaptor_Surface(d.face, Standard_True);
      d.kind = surface_kind(d.surface->GetType());
      BRepTools::UVBounds(d.face, d.umin, d.umax, d.vmin, d.vmax);
      Bnd_Box face_box;
      BRepBndLib::Add(d.face, face_box);
      if (!face_box.IsVoid()) {
        double x0, y0, z0, x1, y1, z1;
        face_box.Get(x0, y0, z0, x1, y1, z1);
        d.box_min = Vector_3(x0, y0, z0), d.box_max = Vector_3(x1, y1, z1);
      }
      for (TopExp_Explorer x(d.face, TopAbs_EDGE); x.More(); x.Next()) {
        const TopoDS_Edge& e = TopoDS::Edge(x.Current());
        const int id = edges.FindIndex(e);
        if (id > 0 && !edges_[id - 1].degenerate &&
            std::find(d.edges.begin(), d.edges.end(), id) == d.edges.end()) {
          d.edges.push_back(id);
          edges_[id - 1].faces.push_back(i);
        }
        double t0 = 0, t1 = 0;
        const Handle(Geom2d_Curve) pcurve = BRep_Tool::CurveOnSurface(e, d.face, t0, t1);
        if (pcurve.IsNull()) continue;
        Boundary_curve c;
        c.edge = id;
        c.first = t0, c.last = t1;
        c.curve = new Adaptor3d_CurveOnSurface(new Geom2dAdaptor_Curve(pcurve, t0, t1), d.surface);
        d.boundary.push_back(std::move(c));
      }
      faces_.push_back(std::move(d));
    }
    // Tolerances known: the (u, v) slack of the classification, the closed
    // forms and their normal signs, the samples.
    for (Face_data& d : faces_) {
      const double tol3 = std::max(10.0 * tolerance_, 1e-9 * diagonal_);
      d.uv_tolerance = std::max(d.surface->UResolution(tol3), d.surface->VResolution(tol3));
      set_analytic(d);
      d.rectangle = is_rectangle(d);
      if (!d.rectangle) {
        d.classifier = std::make_shared<BRepTopAdaptor_FClass2d>(d.face, d.uv_tolerance);
        build_trim_polygon(d);
      }
      const int n = 9;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const double u = d.umin + (d.umax - d.umin) * (a + 0.5) / n, v = d.vmin + (d.vmax - d.vmin) * (b + 0.5) / n;
          if (inside(d, u, v)) d.samples.push_back({{u, v}, cad_detail::vec(d.surface->Value(u, v))});
        }
      if (d.samples.empty()) {
        const double u = 0.5 * (d.umin + d.umax), v = 0.5 * (d.vmin + d.vmax);
        d.samples.push_back({{u, v}, cad_detail::vec(d.surface->Value(u, v))});
      }
    }
  }

  void set_analytic(Face_data& d) const {
    const BRepAdaptor_Surface& s = *d.surface;
    const Vector_3 mid = cad_detail::vec(s.Value(0.5 * (d.umin + d.umax), 0.5 * (d.vmin + d.vmax)));
    switch (s.GetType()) {
      case GeomAbs_Plane: {
        const gp_Pln p = s.Plane();
        d.analytic = Analytic_surface_3::plane(cad_detail::vec(p.Location()), cad_detail::vec(p.Axis().Direction()));
        break;
      }
      case GeomAbs_Cylinder: {
        const gp_Cylinder c = s.Cylinder();
        d.analytic = Analytic_surface_3::cylinder(cad_detail::vec(c.Location()), cad_detail::vec(c.Axis().Direction()), c.Radius());
        break;
      }
      case GeomAbs_Cone: {
        const gp_Cone c = s.Cone();
        const Vector_3 apex = cad_detail::vec(c.Apex());
        Vector_3 axis = cad_detail::vec(c.Axis().Direction());
        if ((mid - apex).dot(axis) < 0.0) axis = -axis;  // the nappe the face is on
        const double alpha = std::abs(c.SemiAngle());
        if (alpha > 0.0 && alpha < 0.5 * std::numbers::pi) d.analytic = Analytic_surface_3::cone(apex, axis, alpha);
        break;
      }
      case GeomAbs_Sphere: {
        const gp_Sphere c = s.Sphere();
        d.analytic = Analytic_surface_3::sphere(cad_detail::vec(c.Location()), c.Radius());
        break;
      }
      case GeomAbs_Torus: {
        const gp_Torus c = s.Torus();
        if (c.MinorRadius() < c.MajorRadius())
          d.analytic = Analytic_surface_3::torus(cad_detail::vec(c.Location()), cad_detail::vec(c.Axis().Direction()),
                                                 c.MajorRadius(), c.MinorRadius());
        break;
      }
      default:
        break;
    }
    if (!d.analytic) return;
    // The sign relating the closed form's normal to the face's oriented one,
    // at the first sample where both are defined.
    for (int k = 0; k < 5; ++k) {
      const double t = (k + 0.5) / 5.0;
      const double u = d.umin + (d.umax - d.umin) * t, v = d.vmin + (d.vmax - d.vmin) * (1.0 - t);
      BRepLProp_SLProps props(s, u, v, 1, 1e-12 * diagonal_);
      if (!props.IsNormalDefined()) continue;
      const Vector_3 n = (d.reversed ? -1.0 : 1.0) * cad_detail::vec(props.Normal());
      const Surface_projection q = d.analytic->project(cad_detail::vec(s.Value(u, v)));
      if (q.ambiguous) continue;
      d.normal_sign = n.dot(q.normal) < 0.0 ? -1.0 : 1.0;
      break;
    }
  }

  /// (u, v) of a point of the closed-form surface, in the face's period.
  static std::array<double, 2> parameters(const Face_data& d, const Vector_3& q) {
    const BRepAdaptor_Surface& s = *d.surface;
    const gp_Pnt p = cad_detail::pnt(q);
    double u = 0, v = 0;
    switch (s.GetType()) {
      case GeomAbs_Plane: ElSLib::Parameters(s.Plane(), p, u, v); break;
      case GeomAbs_Cylinder: ElSLib::Parameters(s.Cylinder(), p, u, v); break;
      case GeomAbs_Cone: ElSLib::Parameters(s.Cone(), p, u, v); break;
      case GeomAbs_Sphere: ElSLib::Parameters(s.Sphere(), p, u, v); break;
      case GeomAbs_Torus: ElSLib::Parameters(s.Torus(), p, u, v); break;
      default: break;
    }
    if (s.IsUPeriodic()) u = into_period(u, s.UPeriod(), d.umin, d.umax);
    if (s.IsVPeriodic()) v = into_period(v, s.VPeriod(), d.vmin, d.vmax);
    return {u, v};
  }
  static double into_period(double x, double period, double lo, double hi) {
    const double mid = 0.5 * (lo + hi);
    return x + period * std::round((mid - x) / period);
  }

  /// The closest point of the face's (untrimmed) surface.
  Cad_location project_on_surface(const Face_data& d, const Vector_3& p,
                                  const std::optional<std::array<double, 2>>& uv_guess) const {
    Cad_location r;
    r.entity = Cad_location::Entity::face;
    if (d.analytic) {
      const Surface_projection q = d.analytic->project(p);
      r.point = q.point;
      if (const auto* plane = std::get_if<Plane_surface>(&d.analytic->kind()))
        for (int k = 0; k < 3; ++k)  // axis-aligned planes: that coordinate exactly
          if (std::abs(plane->normal[k]) == 1.0) r.point[k] = plane->point[k];
      r.normal = d.normal_sign * q.normal;
      r.ambiguous = q.ambiguous;
      const auto uv = parameters(d, r.point);
      r.u = uv[0], r.v = uv[1];
    } else {
      std::array<double, 2> guess{};
      if (uv_guess) {
        guess = *uv_guess;
      } else {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& [uv, x] : d.samples)
          if (const double dd = (x - p).squaredNorm(); dd < best) best = dd, guess = uv;
        if (d.last && (d.last->second - p).squaredNorm() < best) guess = d.last->first;
      }
      const gp_Pnt P = cad_detail::pnt(p);
      Extrema_GenLocateExtPS local(*d.surface, 1e-13, 1e-13);
      local.Perform(P, guess[0], guess[1], Standard_True);
      double u = guess[0], v = guess[1];
      bool found = false;
      if (local.IsDone()) local.Point().Parameter(u, v), found = true;
      // A local search may stop at a farther extremum: the global one then.
      const double local_d = found ? cad_detail::vec(d.surface->Value(u, v)).operator-(p).norm()
                                   : std::numeric_limits<double>::infinity();
      const double guess_d = (cad_detail::vec(d.surface->Value(guess[0], guess[1])) - p).norm();
      if (!found || local_d > guess_d) {
        // BRep_Tool::Surface is in the face's local frame: the point moved there.
        TopLoc_Location location;
        const Handle(Geom_Surface) surface = BRep_Tool::Surface(d.face, location);
        const gp_Pnt local_p = location.IsIdentity() ? P : P.Transformed(location.Transformation().Inverted());
        GeomAPI_ProjectPointOnSurf global(local_p, surface, d.umin, d.umax, d.vmin, d.vmax);
        if (global.NbPoints() > 0) {
          global.LowerDistanceParameters(u, v);
        } else if (!found) {
          u = guess[0], v = guess[1];
        }
      }
      polish(d, p, u, v);
      r.u = u, r.v = v;
      r.point = cad_detail::vec(d.surface->Value(u, v));
      d.last.emplace(std::array<double, 2>{u, v}, r.point);
      BRepLProp_SLProps props(*d.surface, u, v, 1, 1e-12 * diagonal_);
      if (props.IsNormalDefined()) r.normal = (d.reversed ? -1.0 : 1.0) * cad_detail::vec(props.Normal());
      else r.ambiguous = true;
    }
    r.distance = (r.point - p).norm();
    return r;
  }

  /// Newton's method on ((S − p)·S_u, (S − p)·S_v) = 0 from (u, v): OpenCASCADE's
  /// searches stop at their own tolerance (1e-8 seen); this ends at rounding.
  /// A step that takes S farther from p (beyond the rounding of the squared
  /// distance: the distance is flat at its minimum) is not taken.
  static void polish(const Face_data& d, const Vector_3& p, double& u, double& v) {
    gp_Pnt s;
    gp_Vec su, sv, suu, svv, suv;
    double best = (cad_detail::vec(d.surface->Value(u, v)) - p).squaredNorm();
    for (int it = 0; it < 8; ++it) {
      d.surface->D2(u, v, s, su, sv, suu, svv, suv);
      const Vector_3 r = cad_detail::vec(s) - p, a = cad_detail::vec(su), b = cad_detail::vec(sv);
      const double f1 = r.dot(a), f2 = r.dot(b);
      const double j11 = a.dot(a) + r.dot(cad_detail::vec(suu)), j12 = a.dot(b) + r.dot(cad_detail::vec(suv)),
                   j22 = b.dot(b) + r.dot(cad_detail::vec(svv));
      const double det = j11 * j22 - j12 * j12;
      if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return;
      const double du = -(j22 * f1 - j12 * f2) / det, dv = -(j11 * f2 - j12 * f1) / det;
      const double nu = u + du, nv = v + dv;
      const double e = (cad_detail::vec(d.surface->Value(nu, nv)) - p).squaredNorm();
      if (!(e <= best * (1.0 + 1e-10) + 1e-300)) return;
      const bool small = std::abs(du) <= 1e-15 * (1.0 + std::abs(u)) && std::abs(dv) <= 1e-15 * (1.0 + std::abs(v));
      u = nu, v = nv, best = e;
      if (small) return;
    }
  }

  /// One wire of iso-lines on the (u, v) bounding box: the face is that box
  /// (quarter cylinders, the sides of boxes), classified by comparisons.
  static bool is_rectangle(const Face_data& d) {
    int wires = 0;
    for (TopExp_Explorer x(d.face, TopAbs_WIRE); x.More(); x.Next()) ++wires;
    if (wires != 1 || d.boundary.size() < 3) return false;
    const double t = d.uv_tolerance;
    for (const Boundary_curve& b : d.boundary) {
      const Adaptor2d_Curve2d& c = *b.curve->GetCurve();
      if (c.GetType() != GeomAbs_Line) return false;
      const gp_Pnt2d p0 = c.Value(b.first), p1 = c.Value(b.last);
      const bool u_iso = std::abs(p0.X() - p1.X()) <= t, v_iso = std::abs(p0.Y() - p1.Y()) <= t;
      if (u_iso == v_iso) return false;  // oblique (or a point)
      const bool on_box = u_iso ? (std::abs(p0.X() - d.umin) <= t || std::abs(p0.X() - d.umax) <= t)
                                : (std::abs(p0.Y() - d.vmin) <= t || std::abs(p0.Y() - d.vmax) <= t);
      if (!on_box) return false;
    }
    return true;
  }

  /// Samples every pcurve of the face: segments halved until the curve is
  /// within 1e-3 of the (u, v) box's extent of each chord (at a quarter, half
  /// and three quarters of it), at most 4096 per curve; lines: one segment.
  static void build_trim_polygon(Face_data& d) {
    d.trim.clear();
    d.trim_extent = std::max({d.umax - d.umin, d.vmax - d.vmin, 1e-300});
    const double target = 1e-3 * d.trim_extent;
    for (std::size_t k = 0; k < d.boundary.size(); ++k) {
      const Boundary_curve& b = d.boundary[k];
      const Adaptor2d_Curve2d& c = *b.curve->GetCurve();
      auto at = [&](double t) { const gp_Pnt2d q = c.Value(t); return std::array<double, 2>{q.X(), q.Y()}; };
      // The largest distance of the curve to the chord over [t0, t1], at three inner points.
      auto deviation = [&](double t0, double t1) {
        const auto a = at(t0), e = at(t1);
        const double du = e[0] - a[0], dv = e[1] - a[1], l2 = du * du + dv * dv;
        double worst = 0.0;
        for (double s : {0.25, 0.5, 0.75}) {
          const auto q = at(t0 + s * (t1 - t0));
          double x = q[0] - a[0], y = q[1] - a[1];
          if (l2 > 0.0) {
            const double w = std::clamp((x * du + y * dv) / l2, 0.0, 1.0);
            x -= w * du, y -= w * dv;
          }
          worst = std::max(worst, std::hypot(x, y));
        }
        return worst;
      };
      const int n_max = c.GetType() == GeomAbs_Line ? 1 : 4096;
      int n = c.GetType() == GeomAbs_Line ? 1 : 8;
      for (; n < n_max; n *= 2) {
        double worst = 0.0;
        for (int i = 0; i < n && worst <= target; ++i)
          worst = std::max(worst, deviation(b.first + (b.last - b.first) * i / n, b.first + (b.last - b.first) * (i + 1) / n));
        if (worst <= target) break;
      }
      for (int i = 0; i < n; ++i) {
        Trim_segment sg;
        sg.t0 = b.first + (b.last - b.first) * i / n, sg.t1 = i + 1 == n ? b.last : b.first + (b.last - b.first) * (i + 1) / n;
        const auto a = at(sg.t0), e = at(sg.t1);
        sg.u0 = a[0], sg.v0 = a[1], sg.u1 = e[0], sg.v1 = e[1];
        sg.curve = int(k);
        // Twice the deviation seen at three inner points, and the rounding.
        sg.slack = c.GetType() == GeomAbs_Line ? 1e-12 * d.trim_extent : 2.0 * deviation(sg.t0, sg.t1) + 1e-12 * d.trim_extent;
        d.trim.push_back(sg);
      }
    }
  }

  /// The distance in (u, v) from (u, v) to the pcurve of segment sg (Newton
  /// steps on (c(t) − p)·c'(t) = 0 from the segment's closest point, in the
  /// segment's range widened by one segment length, within the curve's).
  static double trim_curve_distance(const Face_data& d, const Trim_segment& sg, double u, double v) {
    const Boundary_curve& b = d.boundary[std::size_t(sg.curve)];
    const Adaptor2d_Curve2d& c = *b.curve->GetCurve();
    const double du = sg.u1 - sg.u0, dv = sg.v1 - sg.v0, l2 = du * du + dv * dv;
    const double w = l2 > 0.0 ? std::clamp(((u - sg.u0) * du + (v - sg.v0) * dv) / l2, 0.0, 1.0) : 0.5;
    const double lo_range = std::min(b.first, b.last), hi_range = std::max(b.first, b.last);
    const double span = std::abs(sg.t1 - sg.t0);
    const double lo = std::max(lo_range, std::min(sg.t0, sg.t1) - span), hi = std::min(hi_range, std::max(sg.t0, sg.t1) + span);
    double t = sg.t0 + w * (sg.t1 - sg.t0);
    gp_Pnt2d q;
    gp_Vec2d d1, d2;
    c.D0(t, q);
    double best = std::hypot(q.X() - u, q.Y() - v);
    for (int it = 0; it < 8; ++it) {
      c.D2(t, q, d1, d2);
      const double rx = q.X() - u, ry = q.Y() - v;
      const double f = rx * d1.X() + ry * d1.Y(), fp = d1.X() * d1.X() + d1.Y() * d1.Y() + rx * d2.X() + ry * d2.Y();
      if (!(fp > 0.0)) break;
      const double nt = std::clamp(t - f / fp, lo, hi);
      c.D0(nt, q);
      const double e = std::hypot(q.X() - u, q.Y() - v);
      if (!(e < best)) break;
      best = e, t = nt;
    }
    return best;
  }

  /// (u, v) inside the face (IN or ON within uv_tolerance), by the trim polygon.
  bool inside_by_polygon(const Face_data& d, double u, double v) const {
    const BRepAdaptor_Surface& s = *d.surface;
    const double tol = d.uv_tolerance;
    // Into the face's period (the pcurves are there).
    if (s.IsUPeriodic() && (u < d.umin - tol || u > d.umax + tol)) {
      const double period = s.UPeriod();
      u -= period * std::floor((u - d.umin + tol) / period);
    }
    if (s.IsVPeriodic() && (v < d.vmin - tol || v > d.vmax + tol)) {
      const double period = s.VPeriod();
      v -= period * std::floor((v - d.vmin + tol) / period);
    }
    if (u < d.umin - tol || u > d.umax + tol || v < d.vmin - tol || v > d.vmax + tol) return false;
    bool parity = false;
    double clearance = std::numeric_limits<double>::infinity();
    for (const Trim_segment& sg : d.trim) {
      if ((sg.v0 > v) != (sg.v1 > v)) {
        const double x = sg.u0 + (v - sg.v0) * (sg.u1 - sg.u0) / (sg.v1 - sg.v0);
        if (x > u) parity = !parity;
      }
      const double du = sg.u1 - sg.u0, dv = sg.v1 - sg.v0, l2 = du * du + dv * dv;
      const double w = l2 > 0.0 ? std::clamp(((u - sg.u0) * du + (v - sg.v0) * dv) / l2, 0.0, 1.0) : 0.0;
      clearance = std::min(clearance, std::hypot(u - sg.u0 - w * du, v - sg.v0 - w * dv) - sg.slack);
    }
    if (clearance > tol) return parity;
    // Near the trim: ON when within tol of a pcurve; else the exact classifier.
    for (const Trim_segment& sg : d.trim) {
      const double du = sg.u1 - sg.u0, dv = sg.v1 - sg.v0, l2 = du * du + dv * dv;
      const double w = l2 > 0.0 ? std::clamp(((u - sg.u0) * du + (v - sg.v0) * dv) / l2, 0.0, 1.0) : 0.0;
      if (std::hypot(u - sg.u0 - w * du, v - sg.v0 - w * dv) - sg.slack > tol) continue;
      if (trim_curve_distance(d, sg, u, v) <= tol) return true;
    }
    ++classifier_fallbacks_;
    const TopAbs_State st = d.classifier->Perform(gp_Pnt2d(u, v));
    return st == TopAbs_IN || st == TopAbs_ON;
  }

  bool inside(const Face_data& d, double u, double v) const {
    if (d.rectangle) {
      const double t = d.uv_tolerance;
      return u >= d.umin - t && u <= d.umax + t && v >= d.vmin - t && v <= d.vmax + t;
    }
    if (!d.trim.empty() && d.classifier) return inside_by_polygon(d, u, v);
    if (d.classifier) {
      const TopAbs_State s = d.classifier->Perform(gp_Pnt2d(u, v));
      return s == TopAbs_IN || s == TopAbs_ON;
    }
    BRepClass_FaceClassifier c(d.face, gp_Pnt2d(u, v), d.uv_tolerance);
    const TopAbs_State s = c.State();
    return s == TopAbs_IN || s == TopAbs_ON;
  }

  /// The closest point to p of a curve in [t0, t1]: interior minima and end points.
  template <class Curve>
  static std::pair<double, Vector_3> closest_on_curve(const Curve& c, double t0, double t1, const Vector_3& p) {
    double best_t = t0;
    Vector_3 best = cad_detail::vec(c.Value(t0));
    double best_d = (best - p).squaredNorm();
    const Vector_3 end = cad_detail::vec(c.Value(t1));
    if (const double dd = (end - p).squaredNorm(); dd < best_d) best_d = dd, best = end, best_t = t1;
    Extrema_ExtPC x(cad_detail::pnt(p), c, t0, t1, 1e-13);
    if (x.IsDone())
      for (int i = 1; i <= x.NbExt(); ++i) {
        if (!x.IsMin(i)) continue;
        const Extrema_POnCurv& q = x.Point(i);
        const Vector_3 y = cad_detail::vec(q.Value());
        if (const double dd = (y - p).squaredNorm(); dd < best_d) best_d = dd, best = y, best_t = q.Parameter();
      }
    return {best_t, best};
  }

  /// p's surface projection fell outside the face: the closest point of the
  /// face's boundary, on this face's surface (through the pcurves).
  Cad_location project_on_boundary(const Face_data& d, const Vector_3& p, const Cad_location& surface) const {
    Cad_location best = surface;
    double best_d = std::numeric_limits<double>::infinity();
    for (const Boundary_curve& b : d.boundary) {
      const auto [t, q] = closest_on_curve(*b.curve, b.first, b.last, p);
      const double dd = (q - p).squaredNorm();
      if (dd >= best_d) continue;
      best_d = dd;
      const gp_Pnt2d uv = b.curve->GetCurve()->Value(t);
      best.u = uv.X(), best.v = uv.Y();
      best.point = q;
    }
    if (!std::isfinite(best_d)) return surface;  // no boundary curve: the untrimmed point
    BRepLProp_SLProps props(*d.surface, best.u, best.v, 1, 1e-12 * diagonal_);
    if (props.IsNormalDefined()) best.normal = (d.reversed ? -1.0 : 1.0) * cad_detail::vec(props.Normal()), best.ambiguous = false;
    else best.ambiguous = true;
    best.distance = (best.point - p).norm();
    return best;
  }

  TopoDS_Shape shape_;
  std::string source_;
  std::vector<Face_data> faces_;
  std::vector<Edge_data> edges_;
  std::vector<Vector_3> vertices_;
  double diagonal_ = 1.0, tolerance_ = 0.0;
  mutable std::size_t classifier_fallbacks_ = 0;
};

/// How a mesh's boundary was matched to the CAD model.
struct Cad_association {
  struct Patch {
    int patch = 0, face = 0;    ///< face: the first (or only) face of `faces`
    std::vector<int> faces;     ///< the CAD faces the patch lies on (several: a patch over several faces)
    std::size_t vertices = 0;
    double max_distance = 0.0;  ///< of the patch's vertices within the tolerance, to the nearest of its faces
    std::size_t off = 0;        ///< vertices farther than the tolerance (within the off tolerance)
    double off_distance = 0.0;  ///< the largest of their distances
    Index worst_vertex = 0;     ///< 0-based mesh vertex at off_distance (when off > 0)
  };
  struct Ridge {
    int patch_a = 0, patch_b = 0;
    std::vector<int> edges;     ///< the CAD edges the two faces share
    std::size_t vertices = 0;
    double max_distance = 0.0;  ///< of the ridge's vertices within the tolerance, to the nearest of those edges
    std::size_t off = 0;        ///< vertices farther than the tolerance (within the off tolerance)
    double off_distance = 0.0;
  };
  struct Corner {
    Index vertex = 0;  ///< 0-based mesh vertex
    int cad_vertex = 0;
    double distance = 0.0;
  };
  double tolerance = 0.0;
  double off_tolerance = 0.0;
  std::size_t free_corners = 0;  ///< corners of the mesh file on no CAD vertex (inside a face or an edge)
  std::vector<Patch> patches;
  std::vector<Ridge> ridges;
  std::vector<Corner> corners;
};

struct Cad_match_parameters {
  /// Largest distance of a patch's vertices to its face; ≤ 0: 1e-6 × the
  /// model's diagonal, at least 10 × the model's tolerance.
  double tolerance = 0.0;
  /// A few vertices of a patch (at most `off_share` of them, at least one)
  /// may be farther than `tolerance` from the patch's faces, up to this: a
  /// mesh written by a run whose projection was refused at a vertex (the
  /// projection puts them back). ≤ 0: 1e-2 × the model's diagonal.
  double off_tolerance = 0.0;
  double off_share = 0.05;
};

namespace cad_detail {

/// Per boundary vertex, its sorted distinct patches; and the ridge edges by patch pair.
struct Boundary_topology {
  std::vector<std::vector<int>> patches;  // per mesh vertex
  std::map<std::pair<int, int>, std::set<Index>> ridge_vertices;
  std::vector<Index> corners;  // sorted
  std::set<Index> given_only;  // corners of the mesh file that the patches and ridges do not make corners
};

inline Boundary_topology boundary_topology(const Mesh_data& mesh) {
  Boundary_topology t;
  t.patches.resize(mesh.points.size());
  std::map<std::pair<Index, Index>, std::set<int>> edge_patches;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const int ref = i < mesh.triangle_refs.size() ? mesh.triangle_refs[i] : 0;
    const auto& tr = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      if (tr[k] >= mesh.points.size()) throw Error("boundary triangle " + std::to_string(i + 1) + ": vertex out of range");
      t.patches[tr[k]].push_back(ref);
      const Index a = std::min(tr[k], tr[(k + 1) % 3]), b = std::max(tr[k], tr[(k + 1) % 3]);
      edge_patches[{a, b}].insert(ref);
    }
  }
  for (auto& p : t.patches) {
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
  }
  std::vector<int> ridge_degree(mesh.points.size(), 0);
  for (const auto& [e, ps] : edge_patches) {
    if (ps.size() < 2) continue;
    ++ridge_degree[e.first], ++ridge_degree[e.second];
    if (ps.size() != 2) continue;
    const std::pair<int, int> key(*ps.begin(), *ps.rbegin());
    t.ridge_vertices[key].insert(e.first);
    t.ridge_vertices[key].insert(e.second);
  }
  std::set<Index> corners;
  for (Index v = 0; v < mesh.points.size(); ++v)
    if (t.patches[v].size() >= 3 || (ridge_degree[v] > 0 && ridge_degree[v] != 2)) corners.insert(v);
  for (Index v : mesh.corners)
    if (v < mesh.points.size() && corners.insert(v).second) t.given_only.insert(v);
  t.corners.assign(corners.begin(), corners.end());
  return t;
}

inline Vector_3 point(const Mesh_data& m, Index v) { return {m.points[v][0], m.points[v][1], m.points[v][2]}; }

}  // namespace cad_detail

/// A CAD model bound to a mesh's boundary patches: a model of Surface_geometry_3.
class Cad_geometry_3 {
 public:
  /// Associates every boundary patch of `mesh` with a face of `model`
  /// (throws Error naming the unmatched or ambiguous patches).
  Cad_geometry_3(std::shared_ptr<const Cad_model_3> model, const Mesh_data& mesh, const Cad_match_parameters& p = {})
      : model_(std::move(model)) {
    if (!model_) throw Error("Cad_geometry_3: no model");
    associate(mesh, p);
  }
  Cad_geometry_3(const std::string& path, const Mesh_data& mesh, const Cad_match_parameters& p = {})
      : Cad_geometry_3(std::make_shared<const Cad_model_3>(Cad_model_3::read(path)), mesh, p) {}

  bool has_patch(int patch) const { return faces_of_.count(patch) != 0; }
  /// The closest point of the patch's CAD faces to p (trimmed), and its normal.
  Surface_projection project(int patch, const Vector_3& p) const {
    const Cad_location r = project_on_patch(patch, p);
    return {r.point, r.normal, r.ambiguous};
  }
  /// The closest point of the patch's faces to p: its face's projection, or
  /// for a patch over several faces the nearest of theirs (face by face).
  Cad_location project_on_patch(int patch, const Vector_3& p) const {
    const std::vector<int>& faces = faces_of(patch);
    if (faces.size() == 1) return model_->project_on_face(faces[0], p);
    Cad_location best;
    best.distance = std::numeric_limits<double>::infinity();
    for (int f : faces) {
      if (std::isfinite(best.distance) && model_->face_box_distance(f, p) >= best.distance) continue;
      const Cad_location r = model_->project_on_face(f, p);
      if (r.distance < best.distance) best = r;
    }
    return best;
  }
  /// The principal curvatures of the patch's face at its closest point to p;
  /// for a patch over several faces, at a point on two of them (within the
  /// matching tolerance: an edge between them, e.g. a wing's tip edge), the
  /// most curved of those faces.
  Surface_curvature curvature(int patch, const Vector_3& p) const {
    const std::vector<int>& faces = faces_of(patch);
    const Cad_location l = project_on_patch(patch, p);
    Surface_curvature best = model_->curvature(l.id, l.u, l.v);
    if (faces.size() == 1) return best;
    auto size = [](const Surface_curvature& c) { return c.defined ? std::max(std::abs(c.k_max), std::abs(c.k_min)) : -1.0; };
    for (int f : faces) {
      if (f == l.id || model_->face_box_distance(f, p) > l.distance + association_.tolerance) continue;
      const Cad_location o = model_->project_on_face(f, p);
      if (!(o.distance <= l.distance + association_.tolerance)) continue;
      const Surface_curvature c = model_->curvature(f, o.u, o.v);
      if (size(c) > size(best)) best = c;
    }
    return best;
  }
  /// The closest point to p on the CAD edges the faces of patches a and b
  /// share (the ridge between them); nullopt when they share none.
  std::optional<Vector_3> project_ridge(int patch_a, int patch_b, const Vector_3& p) const {
    const std::pair<int, int> key = std::minmax(patch_a, patch_b);
    for (const auto& r : association_.ridges) {
      if (std::pair<int, int>(std::minmax(r.patch_a, r.patch_b)) != key || r.edges.empty()) continue;
      Cad_location best;
      best.distance = std::numeric_limits<double>::infinity();
      for (int e : r.edges) {
        const Cad_location l = model_->project_on_edge(e, p);
        if (l.distance < best.distance) best = l;
      }
      return best.point;
    }
    return std::nullopt;
  }
  /// The (first) CAD face of the patch.
  int face_of(int patch) const { return faces_of(patch).front(); }
  /// Every CAD face of the patch.
  const std::vector<int>& faces_of(int patch) const {
    auto it = faces_of_.find(patch);
    if (it == faces_of_.end()) throw Error(model_->source() + ": patch " + std::to_string(patch) + " has no CAD face");
    return it->second;
  }
  const Cad_model_3& model() const { return *model_; }
  const Cad_association& association() const { return association_; }

  /// Where boundary vertex v of `mesh` (with its patches `patches`) is on the
  /// CAD: a CAD vertex when it is one (within the matching tolerance), else
  /// an edge when it is on two or more patches, else its face with (u, v).
  Cad_location locate(const Vector_3& x, const std::vector<int>& patches) const {
    const double tol = association_.tolerance;
    std::set<int> faces;
    Cad_location on_face;
    for (int patch : patches)
      if (has_patch(patch)) {
        on_face = project_on_patch(patch, x);
        faces.insert(on_face.id);
      }
    if (faces.empty()) throw Error("locate: no CAD face for the vertex's patches");
    if (faces.size() >= 2) {
      // The edges all its faces share, or bounding any two of them.
      Cad_location best;
      best.distance = std::numeric_limits<double>::infinity();
      for (int f : faces)
        for (int e : model_->face_edges(f)) {
          int shared = 0;
          for (int g : model_->edge_faces(e)) shared += faces.count(g) ? 1 : 0;
          if (shared < 2) continue;
          const Cad_location r = model_->project_on_edge(e, x);
          if (r.distance < best.distance) best = r;
        }
      if (std::isfinite(best.distance)) {
        const Cad_location vtx = nearest_vertex_of_edge(best.id, x);
        if (vtx.distance <= tol) return vtx;
        return best;
      }
    }
    return on_face;
  }

  /// The association, one line per patch, ridge group and corner.
  std::string association_text() const {
    std::ostringstream o;
    const Cad_model_3& m = *model_;
    o << "CAD model " << m.source() << ": " << m.face_count() << " faces, " << m.edge_count() << " edges, "
      << m.vertex_count() << " vertices; matched within " << cad_detail::format_number(association_.tolerance) << "\n";
    auto off_text = [&](std::size_t off, double distance) {
      if (off == 0) return std::string();
      return "; " + std::to_string(off) + (off == 1 ? " vertex" : " vertices") + " off by up to " +
             cad_detail::format_number(distance) + " (within " + cad_detail::format_number(association_.off_tolerance) +
             ": put back on the CAD by the projection)";
    };
    for (const auto& p : association_.patches) {
      o << "  patch " << p.patch << " -> face" << (p.faces.size() > 1 ? "s " : " ");
      for (std::size_t k = 0; k < p.faces.size(); ++k) o << (k ? "+" : "") << p.faces[k];
      o << " (";
      for (std::size_t k = 0; k < p.faces.size(); ++k) o << (k ? ", " : "") << m.face_kind(p.faces[k]);
      o << "), " << p.vertices << " vertices within " << cad_detail::format_number(p.max_distance)
        << off_text(p.off, p.off_distance) << "\n";
    }
    for (const auto& r : association_.ridges) {
      o << "  ridge " << r.patch_a << "|" << r.patch_b << " -> edge";
      for (int e : r.edges) o << " " << e << " (" << m.edge_kind(e) << ")";
      o << ", " << r.vertices << " vertices within " << cad_detail::format_number(r.max_distance)
        << off_text(r.off, r.off_distance) << "\n";
    }
    double worst = 0.0;
    for (const auto& c : association_.corners) worst = std::max(worst, c.distance);
    o << "  " << association_.corners.size() << " corners -> CAD vertices";
    for (const auto& c : association_.corners) o << " " << c.cad_vertex;
    o << ", within " << cad_detail::format_number(worst) << "\n";
    if (association_.free_corners)
      o << "  " << association_.free_corners
        << " corners of the mesh file on no CAD vertex (inside a face or on an edge; kept where they are)\n";
    return o.str();
  }

 private:
  Cad_location nearest_vertex_of_edge(int e, const Vector_3& x) const {
    Cad_location r;
    r.entity = Cad_location::Entity::vertex;
    r.distance = std::numeric_limits<double>::infinity();
    for (int v : model_->edge_vertices(e)) {
      if (v <= 0) continue;
      const double d = (model_->vertex_point(v) - x).norm();
      if (d < r.distance) r.distance = d, r.id = v, r.point = model_->vertex_point(v);
    }
    return r;
  }

  void associate(const Mesh_data& mesh, const Cad_match_parameters& params) {
    using cad_detail::format_number;
    const Cad_model_3& m = *model_;
    const double tol = params.tolerance > 0.0 ? params.tolerance : std::max(1e-6 * m.diagonal(), 10.0 * m.tolerance());
    association_.tolerance = tol;
    const cad_detail::Boundary_topology topo = cad_detail::boundary_topology(mesh);
    std::map<int, std::vector<Index>> patch_vertices;
    std::map<int, std::vector<std::size_t>> patch_triangles;
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) patch_triangles[mesh.triangle_refs[i]].push_back(i);
    for (Index v = 0; v < topo.patches.size(); ++v)
      for (int patch : topo.patches[v]) patch_vertices[patch].push_back(v);
    if (patch_triangles.empty()) throw Error(m.source() + ": the mesh has no boundary triangles to match with the CAD faces");

    std::vector<std::string> problems;
    const double off_tol = params.off_tolerance > 0.0 ? params.off_tolerance : 1e-2 * m.diagonal();
    association_.off_tolerance = std::max(off_tol, tol);
    for (const auto& [patch, vertices] : patch_vertices) {
      const std::size_t n = vertices.size();
      const std::size_t allowed_off = std::max<std::size_t>(1, std::size_t(params.off_share * double(n)));
      // Distances of every vertex to every face (faces whose box is farther
      // than the off tolerance: infinite, not projected).
      std::vector<std::vector<double>> distance(m.face_count() + 1);
      std::vector<std::pair<double, int>> max_distance;  // (max vertex distance, face), for the message
      for (int f = 1; f <= m.face_count(); ++f) {
        distance[f].assign(n, std::numeric_limits<double>::infinity());
        double worst = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const Vector_3 x = cad_detail::point(mesh, vertices[i]);
          const double box = m.face_box_distance(f, x);
          if (box > association_.off_tolerance) {
            worst = std::max(worst, box);
            continue;
          }
          distance[f][i] = m.project_on_face(f, x).distance;
          worst = std::max(worst, distance[f][i]);
        }
        max_distance.push_back({worst, f});
      }
      std::sort(max_distance.begin(), max_distance.end());
      // A set of faces holds the patch when every vertex is within tol of one
      // of them, but for at most `allowed_off` within the off tolerance.
      struct Fit {
        std::size_t off = 0;
        double within = 0.0, off_distance = 0.0;
        Index worst_vertex = 0;
        bool holds = false;
      };
      auto fit = [&, &vertices = vertices](const std::vector<int>& faces) {  // a structured binding: clang 14 captures it by name only
        Fit r;
        for (std::size_t i = 0; i < n; ++i) {
          double d = std::numeric_limits<double>::infinity();
          for (int f : faces) d = std::min(d, distance[f][i]);
          if (d <= tol) {
            r.within = std::max(r.within, d);
          } else {
            ++r.off;
            if (!(d <= r.off_distance)) r.off_distance = d, r.worst_vertex = vertices[i];
          }
        }
        r.holds = r.off == 0 || (r.off <= allowed_off && r.off_distance <= association_.off_tolerance);
        return r;
      };
      // One face: those that hold it, fewest off vertices first, then the
      // nearest to the triangles' centroids.
      std::vector<std::tuple<std::size_t, double, int>> candidates;  // (off, mean centroid distance, face)
      for (int f = 1; f <= m.face_count(); ++f) {
        const Fit r = fit({f});
        if (!r.holds) continue;
        double sum = 0.0;
        for (std::size_t t : patch_triangles[patch]) {
          const auto& tr = mesh.triangles[t];
          const Vector_3 c = (cad_detail::point(mesh, tr[0]) + cad_detail::point(mesh, tr[1]) + cad_detail::point(mesh, tr[2])) / 3.0;
          sum += m.project_on_face(f, c).distance;
        }
        candidates.push_back({r.off, sum / double(patch_triangles[patch].size()), f});
      }
      std::sort(candidates.begin(), candidates.end());
      const std::string name = "patch " + std::to_string(patch) + " (" + std::to_string(n) + " vertices)";
      // Several faces (a patch over several CAD faces): greedily the face
      // holding most of the vertices no chosen face holds yet.
      std::vector<int> several;
      {
        std::vector<bool> held(n, false);
        while (true) {
          int best = 0;
          std::size_t best_count = 0;
          for (int f = 1; f <= m.face_count(); ++f) {
            if (std::find(several.begin(), several.end(), f) != several.end()) continue;
            std::size_t count = 0;
            for (std::size_t i = 0; i < n; ++i) count += !held[i] && distance[f][i] <= tol;
            if (count > best_count) best_count = count, best = f;
          }
          if (best_count == 0) break;
          several.push_back(best);
          for (std::size_t i = 0; i < n; ++i) held[i] = held[i] || distance[best][i] <= tol;
        }
        std::sort(several.begin(), several.end());
      }
      const Fit several_fit = fit(several);
      // In this order: one face holding every vertex; several faces holding
      // every vertex; one face with a few vertices off; several with a few off.
      std::vector<int> faces;
      const bool one_exact = !candidates.empty() && std::get<0>(candidates[0]) == 0;
      if (one_exact || (!candidates.empty() && !(several.size() >= 2 && several_fit.off == 0))) {
        if (candidates.size() >= 2 && std::get<0>(candidates[1]) == std::get<0>(candidates[0]) &&
            std::get<1>(candidates[1]) <= std::get<1>(candidates[0]) + tol) {
          problems.push_back(name + " is ambiguous: it lies on CAD faces " + std::to_string(std::get<2>(candidates[0])) +
                             " and " + std::to_string(std::get<2>(candidates[1])) + " alike");
          continue;
        }
        faces = {std::get<2>(candidates[0])};
      } else if (several.size() >= 2 && several_fit.holds) {
        faces = several;
      } else {
        std::string nearest;
        for (std::size_t k = 0; k < std::min<std::size_t>(2, max_distance.size()); ++k)
          nearest += (k ? ", face " : "face ") + std::to_string(max_distance[k].second) + " at " + format_number(max_distance[k].first);
        std::string together;
        if (several.size() >= 2) {
          together = "; faces ";
          for (std::size_t k = 0; k < several.size(); ++k) together += (k ? "+" : "") + std::to_string(several[k]);
          together += " together leave " + std::to_string(several_fit.off) + " vertices farther (vertex " +
                      std::to_string(several_fit.worst_vertex + 1) + " at " + format_number(several_fit.off_distance) + ")";
        }
        problems.push_back(name + " found no CAD face within " + format_number(tol) + " (nearest: " + nearest + together + ")");
        continue;
      }
      const Fit r = fit(faces);
      faces_of_[patch] = faces;
      association_.patches.push_back({patch, faces.front(), faces, n, r.within, r.off, r.off_distance, r.worst_vertex});
    }
    if (!problems.empty()) {
      std::string text = m.source() + ": the CAD model does not match the mesh's boundary:";
      for (const std::string& s : problems) text += "\n  " + s;
      throw Error(text);
    }

    // Ridges: the CAD edges the two faces share, every ridge vertex near one.
    for (const auto& [key, vertices] : topo.ridge_vertices) {
      Cad_association::Ridge r;
      r.patch_a = key.first, r.patch_b = key.second;
      r.vertices = vertices.size();
      const std::vector<int>& fa = faces_of(key.first);
      const std::vector<int>& fb = faces_of(key.second);
      for (int a : fa)
        for (int e : m.face_edges(a)) {
          const auto& ef = m.edge_faces(e);
          bool shared = false;
          for (int b : fb) shared = shared || (b != a && std::find(ef.begin(), ef.end(), b) != ef.end());
          if (shared && std::find(r.edges.begin(), r.edges.end(), e) == r.edges.end()) r.edges.push_back(e);
        }
      std::sort(r.edges.begin(), r.edges.end());
      const std::string name = "ridge between patches " + std::to_string(key.first) + " and " + std::to_string(key.second);
      if (r.edges.empty()) {
        problems.push_back(name + ": CAD faces " + std::to_string(fa.front()) + " and " + std::to_string(fb.front()) +
                           " share no edge");
        continue;
      }
      Index worst = 0;
      for (Index v : vertices) {
        double d = std::numeric_limits<double>::infinity();
        for (int e : r.edges) d = std::min(d, m.project_on_edge(e, cad_detail::point(mesh, v)).distance);
        if (d <= tol) {
          r.max_distance = std::max(r.max_distance, d);
        } else {
          ++r.off;
          if (!(d <= r.off_distance)) r.off_distance = d, worst = v;
        }
      }
      const std::size_t allowed_off = std::max<std::size_t>(1, std::size_t(params.off_share * double(vertices.size())));
      if (r.off > 0 && (r.off > allowed_off || r.off_distance > association_.off_tolerance))
        problems.push_back(name + ": " + std::to_string(r.off) + " vertices farther than " + format_number(tol) +
                           " from the CAD edges the faces share (vertex " + std::to_string(worst + 1) + " at " +
                           format_number(r.off_distance) + ")");
      association_.ridges.push_back(std::move(r));
    }
    // Corners: the nearest CAD vertex of the corner's faces.
    for (Index v : topo.corners) {
      const Vector_3 x = cad_detail::point(mesh, v);
      Cad_association::Corner c;
      c.vertex = v;
      c.distance = std::numeric_limits<double>::infinity();
      for (int k = 1; k <= m.vertex_count(); ++k)
        if (const double d = (m.vertex_point(k) - x).norm(); d < c.distance) c.distance = d, c.cad_vertex = k;
      if (!(c.distance <= tol) && topo.given_only.count(v)) {
        // A corner the file gives (e.g. where a run found a sharp angle
        // inside a face) but the patches do not make: not a CAD vertex; kept.
        ++association_.free_corners;
        continue;
      }
      if (!(c.distance <= tol))
        problems.push_back("corner at mesh vertex " + std::to_string(v + 1) + " is " + format_number(c.distance) +
                           " from the nearest CAD vertex (" + std::to_string(c.cad_vertex) + ")");
      association_.corners.push_back(c);
    }
    if (!problems.empty()) {
      std::string text = m.source() + ": the CAD model does not match the mesh's ridges and corners:";
      for (const std::string& s : problems) text += "\n  " + s;
      throw Error(text);
    }
  }

  std::shared_ptr<const Cad_model_3> model_;
  std::map<int, std::vector<int>> faces_of_;
  Cad_association association_;
};
static_assert(Surface_geometry_3<Cad_geometry_3>);

/// One line of the association side file: mesh vertex (1-based) and its CAD entity.
struct Cad_vertex_record {
  Index vertex = 0;  ///< 1-based, as in the mesh file
  Cad_location::Entity entity = Cad_location::Entity::face;
  int id = 0;
  double u = 0.0, v = 0.0;  ///< face: (u, v); edge: t in u
};

/// The CAD entity of every boundary vertex of `mesh` (in vertex order).
inline std::vector<Cad_vertex_record> cad_association_records(const Mesh_data& mesh, const Cad_geometry_3& g) {
  const cad_detail::Boundary_topology topo = cad_detail::boundary_topology(mesh);
  const std::set<Index> corners(topo.corners.begin(), topo.corners.end());
  std::vector<Cad_vertex_record> out;
  for (Index v = 0; v < mesh.points.size(); ++v) {
    if (topo.patches[v].empty()) continue;
    const Cad_location r = g.locate(cad_detail::point(mesh, v), topo.patches[v]);
    out.push_back({v + 1, r.entity, r.id, r.u, r.v});
  }
  return out;
}

/// The side file text (doc/cad.md): a header naming the model, then one line
/// per boundary vertex: `VERTEX face ID U V`, `VERTEX edge ID T` or `VERTEX vertex ID`.
inline std::string cad_association_text(const std::vector<Cad_vertex_record>& records, const std::string& model,
                                        std::size_t mesh_vertices) {
  std::string s = "# ar3 CAD association: per boundary vertex (1-based), its CAD entity and parameters\n";
  s += "ar3-cad-association 1\nmodel " + model + "\nvertices " + std::to_string(mesh_vertices) + "\nrecords " +
       std::to_string(records.size()) + "\n";
  char b[128];
  for (const Cad_vertex_record& r : records) {
    if (r.entity == Cad_location::Entity::face)
      std::snprintf(b, sizeof b, "%u face %d %.17g %.17g\n", unsigned(r.vertex), r.id, r.u, r.v);
    else if (r.entity == Cad_location::Entity::edge)
      std::snprintf(b, sizeof b, "%u edge %d %.17g\n", unsigned(r.vertex), r.id, r.u);
    else
      std::snprintf(b, sizeof b, "%u vertex %d\n", unsigned(r.vertex), r.id);
    s += b;
  }
  return s;
}

/// What an association side file holds.
struct Cad_association_file {
  std::string model;
  std::size_t vertices = 0;
  std::vector<Cad_vertex_record> records;
};

/// Parses an association side file; errors name the file and the line.
inline Cad_association_file parse_cad_association(const std::string& text, const std::string& source) {
  Cad_association_file f;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool magic = false;
  std::size_t expected = 0;
  bool have_records = false;
  auto fail = [&](const std::string& what) { throw Error(source + ":" + std::to_string(number) + ": " + what); };
  auto to_int = [&](const std::string& w, const char* what) {
    long long x = 0;
    auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || end != w.data() + w.size() || x < 0) fail(std::string("expected ") + what + ", got '" + w + "'");
    return x;
  };
  auto to_real = [&](const std::string& w) {
    double x = 0;
    auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(x)) fail("expected a finite number, got '" + w + "'");
    return x;
  };
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    if (!magic) {
      if (w.size() != 2 || w[0] != "ar3-cad-association" || w[1] != "1") fail("expected 'ar3-cad-association 1'");
      magic = true;
    } else if (w[0] == "model") {
      f.model = line.substr(line.find("model") + 5);
      f.model.erase(0, f.model.find_first_not_of(" \t"));
      f.model.erase(f.model.find_last_not_of(" \t\r") + 1);
    } else if (w[0] == "vertices" && w.size() == 2) {
      f.vertices = std::size_t(to_int(w[1], "a vertex count"));
    } else if (w[0] == "records" && w.size() == 2) {
      expected = std::size_t(to_int(w[1], "a record count"));
      have_records = true;
    } else {
      if (w.size() < 3) fail("expected 'VERTEX face|edge|vertex ID ...'");
      Cad_vertex_record r;
      r.vertex = Index(to_int(w[0], "a vertex number"));
      if (r.vertex == 0 || (f.vertices && r.vertex > f.vertices)) fail("vertex " + w[0] + " out of range");
      r.id = int(to_int(w[2], "a CAD entity number"));
      std::size_t n = 0;
      if (w[1] == "face") r.entity = Cad_location::Entity::face, n = 2;
      else if (w[1] == "edge") r.entity = Cad_location::Entity::edge, n = 1;
      else if (w[1] == "vertex") r.entity = Cad_location::Entity::vertex, n = 0;
      else fail("unknown entity '" + w[1] + "' (expected face, edge or vertex)");
      if (w.size() != 3 + n) fail(w[1] + " needs " + std::to_string(n) + " parameters, got " + std::to_string(w.size() - 3));
      if (n >= 1) r.u = to_real(w[3]);
      if (n == 2) r.v = to_real(w[4]);
      f.records.push_back(r);
    }
  }
  if (!magic) throw Error(source + ": empty CAD association file (expected 'ar3-cad-association 1')");
  if (have_records && expected != f.records.size())
    throw Error(source + ": header says " + std::to_string(expected) + " records, the file has " + std::to_string(f.records.size()));
  return f;
}

inline Cad_association_file read_cad_association(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the CAD association file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_cad_association(text.str(), path);
}

}  // namespace Anisotropic_remeshing_3

#endif
