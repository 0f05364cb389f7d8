// Anisotropic_remeshing_3 — a CAD model and the projections onto its faces,
// edges and vertices, part of geometry/cad_geometry_3.h (issue "CAD geometry").
//
// Cad_model_3 reads the model (geometry/cad_reader.h) and numbers its faces,
// edges and vertices as OpenCASCADE's TopExp::MapShapes does (1-based, in
// exploration order: the "CAD face numbers" tessellators usually write as
// triangle refs). It projects a point onto a face, an edge or a vertex:
//   - on a face: the closest point of the face's surface — in closed form for
//     planes, cylinders, cones, spheres and tori (the formulas of
//     analytic_surface_3.h, exact to rounding; planes with an axis-aligned
//     normal give that coordinate exactly), otherwise OpenCASCADE's local
//     closest-point search (Extrema_GenLocateExtPS) started from a guess: the
//     caller's (u, v) when it has one (e.g. a neighbour's), else the nearest of
//     a grid of samples of the face or the last projection onto the face,
//     polished by Newton steps (OpenCASCADE's searches stop near 1e-8) — then
//     kept inside the face's trimmed region: when the (u, v) is outside the
//     face (farther than the model's tolerance; a comparison for faces that
//     are their (u, v) box, else the face's trim polygon, built once: its
//     pcurves sampled in (u, v), each segment with a bound of the curve's
//     distance to it; the parity of the crossings decides away from the trim,
//     the distance to the pcurve itself (Newton) near it, and OpenCASCADE's
//     classifier only for a point near the trim but off it), the point goes to
//     the closest point of the face's boundary, searched on the edges' curves
//     *on this face's surface* (pcurves), so the result is on the surface to
//     rounding;
//   - on an edge: the closest point of the edge's 3D curve in its range;
//   - on a vertex: the vertex.
// Principal curvatures and directions of a face (BRepLProp_SLProps) feed the
// CAD variant of the surface metric (metric_fields/cad_surface_metric.h).
//
// Not thread safe: the surface evaluators of OpenCASCADE keep caches, and the
// warm start keeps the last projection per face (the engine is serial).
//
// Needs OpenCASCADE: include it only when AR3_HAVE_OCCT is defined.
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_MODEL_3_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_MODEL_3_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/geometry/cad_curve_projection.h>
#include <Anisotropic_remeshing_3/geometry/cad_reader.h>

#include <Adaptor3d_CurveOnSurface.hxx>
#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <ElSLib.hxx>
#include <Extrema_GenLocateExtPS.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom2dAdaptor_Curve.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec2d.hxx>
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

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// A CAD model: its faces, edges and vertices, and projections onto them.
class Cad_model_3 {
 public:
  /// Reads a .step/.stp, .iges/.igs or .brep file.
  static Cad_model_3 read(const std::string& path) { return Cad_model_3(read_cad_shape(path), path); }

  /// The model of `shape`; `source` names it in messages (the file).
  Cad_model_3(const TopoDS_Shape& shape, std::string source) : shape_(shape), source_(std::move(source)) {
    try {
      OCC_CATCH_SIGNALS
      build();
    } catch (const Standard_Failure& e) {
      throw Error(source_ + ": OpenCASCADE failed on the model: " + cad_detail::failure_text(e));
    }
  }

  /// The name given at construction (the file).
  const std::string& source() const { return source_; }
  /// The OpenCASCADE shape.
  const TopoDS_Shape& shape() const { return shape_; }
  /// The number of faces, edges and vertices (CAD numbers are 1-based).
  int face_count() const { return int(faces_.size()); }
  /// \copydoc face_count
  int edge_count() const { return int(edges_.size()); }
  /// \copydoc face_count
  int vertex_count() const { return int(vertices_.size()); }
  /// Face f, edge e (1-based).
  const TopoDS_Face& face(int f) const { return face_data(f).face; }
  /// \copydoc face
  const TopoDS_Edge& edge(int e) const { return edge_data(e).edge; }
  /// "plane", "cylinder", "cone", "sphere", "torus", "bspline", ... of face f.
  const std::string& face_kind(int f) const { return face_data(f).kind; }
  /// "line", "circle", "bspline", ... of edge e.
  const std::string& edge_kind(int e) const { return edge_data(e).kind; }
  /// Whether edge e is degenerate (a pole of a sphere, a cone's apex).
  bool edge_degenerate(int e) const { return edge_data(e).degenerate; }
  /// The point of CAD vertex v.
  Vector_3 vertex_point(int v) const { check(v, vertex_count(), "vertex"); return vertices_[v - 1]; }
  /// The non-degenerate edges bounding face f, and the faces an edge bounds.
  const std::vector<int>& face_edges(int f) const { return face_data(f).edges; }
  /// \copydoc face_edges
  const std::vector<int>& edge_faces(int e) const { return edge_data(e).faces; }
  /// The CAD vertices ending edge e (0: none).
  const std::array<int, 2>& edge_vertices(int e) const { return edge_data(e).vertices; }
  /// The diagonal of the model's bounding box, and the largest tolerance of its faces, edges, vertices.
  double diagonal() const { return diagonal_; }
  /// \copydoc diagonal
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
      const auto [t, q] = d.elementary ? cad_detail::closest_on_elementary_curve(*d.curve, d.first, d.last, p)
                                       : cad_detail::closest_on_curve(*d.curve, d.first, d.last, p);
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
  /// \copydoc face_uv_bounds
  double face_uv_tolerance(int f) const { return face_data(f).uv_tolerance; }

  /// The point of face f at (u, v).
  Vector_3 face_point(int f, double u, double v) const { return cad_detail::vec(face_data(f).surface->Value(u, v)); }
  /// The point of edge e at t.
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
    // The trim segments by horizontal strip of the (u, v) box: strip k lists
    // every segment whose v range, widened by its slack and uv_tolerance,
    // meets [strip_v0 + k h, strip_v0 + (k + 1) h]: the only ones a point of
    // the strip can cross (parity) or be near (clearance).
    std::vector<std::vector<int>> strips;
    double strip_v0 = 0.0, strip_h = 1.0;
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
    bool elementary = false;  // a line or a circle with a 3D curve: closed-form projection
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
        d.elementary = d.curve->Is3DCurve() && (d.curve->GetType() == GeomAbs_Line || d.curve->GetType() == GeomAbs_Circle);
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
    build_strips(d);
  }

  /// The strip index of the trim segments (Face_data::strips): about as many
  /// strips as the square root of the segment count (at least 1, at most 256).
  static void build_strips(Face_data& d) {
    d.strips.clear();
    const int count = std::clamp(int(std::sqrt(double(d.trim.size()))), 1, 256);
    const double tol = d.uv_tolerance;
    d.strip_v0 = d.vmin - tol;
    d.strip_h = std::max((d.vmax - d.vmin + 2.0 * tol) / count, 1e-300);
    d.strips.assign(std::size_t(count), {});
    for (std::size_t i = 0; i < d.trim.size(); ++i) {
      const Trim_segment& sg = d.trim[i];
      const double reach = sg.slack + tol;
      const double lo = std::min(sg.v0, sg.v1) - reach, hi = std::max(sg.v0, sg.v1) + reach;
      const int k0 = std::clamp(int(std::floor((lo - d.strip_v0) / d.strip_h)), 0, count - 1);
      const int k1 = std::clamp(int(std::floor((hi - d.strip_v0) / d.strip_h)), 0, count - 1);
      for (int k = k0; k <= k1; ++k) d.strips[std::size_t(k)].push_back(int(i));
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
    double best = std::sqrt((q.X() - u) * (q.X() - u) + (q.Y() - v) * (q.Y() - v));
    for (int it = 0; it < 8; ++it) {
      c.D2(t, q, d1, d2);
      const double rx = q.X() - u, ry = q.Y() - v;
      const double f = rx * d1.X() + ry * d1.Y(), fp = d1.X() * d1.X() + d1.Y() * d1.Y() + rx * d2.X() + ry * d2.Y();
      if (!(fp > 0.0)) break;
      const double nt = std::clamp(t - f / fp, lo, hi);
      c.D0(nt, q);
      const double e = std::sqrt((q.X() - u) * (q.X() - u) + (q.Y() - v) * (q.Y() - v));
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
    // Only the segments of v's strip can cross the ray or come within their
    // slack plus tol of (u, v) (build_strips).
    const int strip = std::clamp(int(std::floor((v - d.strip_v0) / d.strip_h)), 0, int(d.strips.size()) - 1);
    const std::vector<int>& near = d.strips[std::size_t(strip)];
    // The distance from (u, v) to segment sg's chord.
    auto chord_distance = [u, v](const Trim_segment& sg) {
      const double du = sg.u1 - sg.u0, dv = sg.v1 - sg.v0, l2 = du * du + dv * dv;
      const double w = l2 > 0.0 ? std::clamp(((u - sg.u0) * du + (v - sg.v0) * dv) / l2, 0.0, 1.0) : 0.0;
      const double x = u - sg.u0 - w * du, y = v - sg.v0 - w * dv;
      return std::sqrt(x * x + y * y);
    };
    bool parity = false;
    double clearance = std::numeric_limits<double>::infinity();
    for (int i : near) {
      const Trim_segment& sg = d.trim[std::size_t(i)];
      if ((sg.v0 > v) != (sg.v1 > v)) {
        const double x = sg.u0 + (v - sg.v0) * (sg.u1 - sg.u0) / (sg.v1 - sg.v0);
        if (x > u) parity = !parity;
      }
      clearance = std::min(clearance, chord_distance(sg) - sg.slack);
    }
    if (clearance > tol) return parity;
    // Near the trim: ON when within tol of a pcurve; else the exact classifier.
    for (int i : near) {
      const Trim_segment& sg = d.trim[std::size_t(i)];
      if (chord_distance(sg) - sg.slack > tol) continue;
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

  /// p's surface projection fell outside the face: the closest point of the
  /// face's boundary, on this face's surface (through the pcurves).
  Cad_location project_on_boundary(const Face_data& d, const Vector_3& p, const Cad_location& surface) const {
    Cad_location best = surface;
    double best_d = std::numeric_limits<double>::infinity();
    for (const Boundary_curve& b : d.boundary) {
      const auto [t, q] = cad_detail::closest_on_curve(*b.curve, b.first, b.last, p);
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

}  // namespace Anisotropic_remeshing_3

#endif
