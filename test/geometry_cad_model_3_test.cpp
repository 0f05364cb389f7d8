// Tests of geometry/cad_model_3.h beyond those of geometry_cad_geometry_3_test.cpp:
// the projection onto a face gives the same point warm-started (from the last
// projection onto the face, or from a caller's (u, v)) as cold (from the
// face's samples), on every kind of face; the closed-form projection onto
// line and circle edges gives the point OpenCASCADE's search gives.
#include <Anisotropic_remeshing_3/geometry/cad_geometry_3.h>

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRep_Tool.hxx>
#include <Extrema_ExtPC.hxx>
#include <GC_MakeEllipse.hxx>
#include <Geom_Ellipse.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_SurfaceOfLinearExtrusion.hxx>
#include <Geom_SurfaceOfRevolution.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Elips.hxx>
#include <gp_Pln.hxx>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace cad_model_3_test {

namespace ar3 = Anisotropic_remeshing_3;
using ar3::Vector_3;

/// A one-face shape of each kind and the kind its model must report.
struct Face_case {
  std::string kind;
  TopoDS_Shape shape;
};

/// The first face of `shape` alone (so the model has one face).
inline TopoDS_Shape first_face(const TopoDS_Shape& shape, GeomAbs_SurfaceType type) {
  for (TopExp_Explorer x(shape, TopAbs_FACE); x.More(); x.Next())
    if (BRepAdaptor_Surface(TopoDS::Face(x.Current())).GetType() == type) return x.Current();
  return {};
}

inline std::vector<Face_case> face_cases() {
  std::vector<Face_case> cases;
  cases.push_back({"plane", BRepBuilderAPI_MakeFace(gp_Pln(gp_Pnt(0, 0, 0), gp_Dir(1, 2, 3)), -1, 1, -1, 1).Face()});
  cases.push_back({"cylinder", first_face(BRepPrimAPI_MakeCylinder(0.7, 1.5).Shape(), GeomAbs_Cylinder)});
  cases.push_back({"cone", first_face(BRepPrimAPI_MakeCone(1.0, 0.4, 1.2).Shape(), GeomAbs_Cone)});
  cases.push_back({"sphere", first_face(BRepPrimAPI_MakeSphere(0.9).Shape(), GeomAbs_Sphere)});
  cases.push_back({"torus", first_face(BRepPrimAPI_MakeTorus(1.0, 0.3).Shape(), GeomAbs_Torus)});
  // Faces with no closed form: the warm-started local search.
  const TopoDS_Shape sphere_patch =
      BRepBuilderAPI_MakeFace(new Geom_SphericalSurface(gp_Ax3(gp::XOY()), 0.9), 0.2, 2.5, -1.0, 1.1, 1e-7).Face();
  cases.push_back({"bspline", BRepBuilderAPI_NurbsConvert(sphere_patch).Shape()});
  const Handle(Geom_Ellipse) ellipse = GC_MakeEllipse(gp_Elips(gp_Ax2(gp_Pnt(1.5, 0, 0), gp_Dir(0, 1, 0)), 0.5, 0.2)).Value();
  cases.push_back({"revolution",
                   BRepBuilderAPI_MakeFace(new Geom_SurfaceOfRevolution(ellipse, gp::OZ()), 0.0, 2.0, 0.3, 2.8, 1e-7).Face()});
  cases.push_back({"extrusion", BRepBuilderAPI_MakeFace(new Geom_SurfaceOfLinearExtrusion(ellipse, gp_Dir(0.2, 1, 0.1)), 0.3,
                                                        2.8, -1.0, 1.0, 1e-7)
                                    .Face()});
  cases.push_back({"offset", BRepBuilderAPI_MakeFace(new Geom_OffsetSurface(new Geom_SurfaceOfLinearExtrusion(
                                                                                ellipse, gp_Dir(0, 1, 0)),
                                                                            0.05),
                                                     0.4, 2.6, -1.0, 1.0, 1e-7)
                                 .Face()});
  return cases;
}

/// Points a little off face 1 of `m` (along the normal, by 2 % of the face's
/// size) at (u, v) inside the face, in a random order, and their exact
/// closest points (the surface point they were made from).
inline std::vector<std::pair<Vector_3, Vector_3>> points_near(const ar3::Cad_model_3& m, unsigned seed, int count) {
  std::mt19937 rng(seed);
  const auto b = m.face_uv_bounds(1);
  std::uniform_real_distribution<double> su(b[0] + 0.15 * (b[1] - b[0]), b[1] - 0.15 * (b[1] - b[0]));
  std::uniform_real_distribution<double> sv(b[2] + 0.15 * (b[3] - b[2]), b[3] - 0.15 * (b[3] - b[2]));
  std::uniform_real_distribution<double> side(-1.0, 1.0);
  const double lift = 0.02 * m.diagonal();
  std::vector<std::pair<Vector_3, Vector_3>> points;
  while (int(points.size()) < count) {
    const double u = su(rng), v = sv(rng);
    if (!m.in_face(1, u, v)) continue;
    const ar3::Cad_curvature c = m.curvature(1, u, v);
    if (!c.defined) continue;
    const Vector_3 s = m.face_point(1, u, v);
    points.push_back({s + lift * side(rng) * c.normal, s});
  }
  return points;
}

TEST(CadModelProjection, WarmStartGivesTheColdPointOnEveryKindOfFace) {
  for (const Face_case& fc : face_cases()) {
    ASSERT_FALSE(fc.shape.IsNull()) << fc.kind;
    const ar3::Cad_model_3 warm(fc.shape, fc.kind);
    ASSERT_EQ(warm.face_count(), 1) << fc.kind;
    EXPECT_EQ(warm.face_kind(1), fc.kind);
    const auto points = points_near(warm, 7, 12);
    std::array<double, 2> previous_uv{};
    bool have_previous = false;
    for (const auto& [p, exact] : points) {
      // Cold: a fresh model, nothing projected onto the face before.
      const ar3::Cad_model_3 cold_model(fc.shape, fc.kind);
      const ar3::Cad_location cold = cold_model.project_on_face(1, p);
      // Warm: after the previous point (the last projection's start), and
      // from the previous point's (u, v) given by the caller.
      const ar3::Cad_location last = warm.project_on_face(1, p);
      EXPECT_LT((cold.point - exact).norm(), 1e-11) << fc.kind << " at " << p.transpose();
      EXPECT_LT((last.point - cold.point).norm(), 1e-12) << fc.kind << " at " << p.transpose();
      EXPECT_LT(std::abs(last.distance - cold.distance), 1e-12) << fc.kind;
      EXPECT_LT((last.normal - cold.normal).norm(), 1e-9) << fc.kind;
      if (have_previous) {
        const ar3::Cad_location guessed = warm.project_on_face(1, p, previous_uv);
        EXPECT_LT((guessed.point - cold.point).norm(), 1e-12) << fc.kind << " at " << p.transpose();
      }
      previous_uv = {last.u, last.v}, have_previous = true;
    }
  }
}

TEST(CadModelProjection, ClosedFormEdgeProjectionIsOpenCascadesPoint) {
  // Every line and circle edge of the cube-cylinder and cone models and of a
  // cylinder and a cone built here (full circles, a seam line), against
  // OpenCASCADE's Extrema_ExtPC on the same curve with the ends: points off
  // the edge, beyond its ends, and on a circle's axis (the ends decide).
  const std::string data = AR3_DATA_DIR;
  std::vector<std::shared_ptr<const ar3::Cad_model_3>> models = {
      std::make_shared<const ar3::Cad_model_3>(ar3::Cad_model_3::read(data + "/cube-cylinder.step")),
      std::make_shared<const ar3::Cad_model_3>(ar3::Cad_model_3::read(data + "/cone-cone.step")),
      std::make_shared<const ar3::Cad_model_3>(BRepPrimAPI_MakeCylinder(0.7, 1.5).Shape(), "cylinder"),
      std::make_shared<const ar3::Cad_model_3>(BRepPrimAPI_MakeCone(1.0, 0.4, 1.2).Shape(), "cone")};
  std::mt19937 rng(3);
  std::size_t lines = 0, circles = 0;
  for (const auto& m : models)
    for (int e = 1; e <= m->edge_count(); ++e) {
      const std::string& kind = m->edge_kind(e);
      if (kind != "line" && kind != "circle") continue;
      (kind == "line" ? lines : circles) += 1;
      const BRepAdaptor_Curve c(m->edge(e));
      const double t0 = c.FirstParameter(), t1 = c.LastParameter();
      std::uniform_real_distribution<double> s(-0.3, 1.3), off(-0.5, 0.5);
      std::vector<Vector_3> points;
      for (int k = 0; k < 20; ++k) {
        const Vector_3 q = ar3::cad_detail::vec(c.Value(t0 + s(rng) * (t1 - t0)));
        points.push_back(q + m->diagonal() * Vector_3(off(rng), off(rng), off(rng)));
      }
      if (kind == "circle") {
        const gp_Circ circle = c.Circle();
        points.push_back(ar3::cad_detail::vec(circle.Location()) + 0.3 * ar3::cad_detail::vec(circle.Axis().Direction()));
      }
      for (const Vector_3& p : points) {
        double best = std::min((ar3::cad_detail::vec(c.Value(t0)) - p).norm(), (ar3::cad_detail::vec(c.Value(t1)) - p).norm());
        Extrema_ExtPC x(ar3::cad_detail::pnt(p), c, t0, t1, 1e-13);
        if (x.IsDone())
          for (int i = 1; i <= x.NbExt(); ++i)
            if (x.IsMin(i)) best = std::min(best, (ar3::cad_detail::vec(x.Point(i).Value()) - p).norm());
        const ar3::Cad_location r = m->project_on_edge(e, p);
        EXPECT_NEAR(r.distance, best, 1e-12 * m->diagonal()) << m->source() << " edge " << e << " (" << kind << ")";
        EXPECT_LT((m->edge_point(e, r.u) - r.point).norm(), 1e-12 * m->diagonal());
        EXPECT_GE(r.u, std::min(t0, t1) - 1e-12);
        EXPECT_LE(r.u, std::max(t0, t1) + 1e-12);
      }
    }
  EXPECT_GE(lines, 5u);
  EXPECT_GE(circles, 5u);
}

}  // namespace cad_model_3_test
