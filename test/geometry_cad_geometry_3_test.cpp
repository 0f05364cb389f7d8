// Tests of geometry/cad_geometry_3.h: reading STEP, IGES and BRep models,
// projections onto faces (closed forms, the general search, trimming), edges,
// the patch/ridge/corner association by distance and its refusals, the
// association side file.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/geometry/surface_distance.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/geometry/cad_geometry_3.h>
#include <Anisotropic_remeshing_3/jobs/geometry_source.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/operators/boundary_projection.h>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRep_Builder.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Cylinder.hxx>
#include <gp_Pln.hxx>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <set>

namespace ar3 = Anisotropic_remeshing_3;

// Under AddressSanitizer (CI): OpenCASCADE's STEP/IGES controllers keep static
// tables it never frees, allocated through its own allocator (its libraries
// have no frame pointers, so the stacks stop there). Read by LeakSanitizer at start.
// For the whole test program ar3_cad_tests (the CAD surface metric's tests too).
extern "C" const char* __lsan_default_suppressions() { return "leak:Standard_MMgrRaw\nleak:IFSelect_Editor\n"; }
using ar3::Vector_3;

namespace {

const std::string data = AR3_DATA_DIR;

std::shared_ptr<const ar3::Cad_model_3> cube_cylinder_model() {
  static const auto m = std::make_shared<const ar3::Cad_model_3>(ar3::Cad_model_3::read(data + "/cube-cylinder.step"));
  return m;
}
const ar3::Mesh_data& cube_cylinder_mesh() {
  static const ar3::Mesh_data m = ar3::io::read_mesh(data + "/cube-cylinder.mesh");
  return m;
}
std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ar3_cad_test_" + name)).string();
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ar3::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

static_assert(ar3::Surface_geometry_3<ar3::Cad_geometry_3>);

TEST(CadModel, ReadsStepWithOpenCascadeNumbering) {
  const auto& m = *cube_cylinder_model();
  EXPECT_EQ(m.face_count(), 7);
  EXPECT_EQ(m.edge_count(), 15);
  EXPECT_EQ(m.vertex_count(), 10);
  for (int f = 1; f <= 7; ++f) EXPECT_EQ(m.face_kind(f), f == 5 ? "cylinder" : "plane") << "face " << f;
  EXPECT_NEAR(m.diagonal(), std::sqrt(3.0), 1e-6);
  // Every vertex of the unit cube minus the quarter cylinder: coordinates in {0, 0.5, 1}.
  for (int v = 1; v <= 10; ++v)
    for (int k = 0; k < 3; ++k) {
      const double x = m.vertex_point(v)[k];
      EXPECT_TRUE(std::abs(x) < 1e-15 || std::abs(x - 0.5) < 1e-15 || std::abs(x - 1) < 1e-15) << v << " " << x;
    }
}

TEST(CadModel, ClosedFormProjectionOnTheCylinder) {
  const auto& m = *cube_cylinder_model();
  // Face 5: the quarter cylinder x² + y² = 0.25, x, y ≥ 0, 0 ≤ z ≤ 1.
  const ar3::Cad_location r = m.project_on_face(5, Vector_3(0.6, 0.8, 0.5));
  EXPECT_EQ(r.entity, ar3::Cad_location::Entity::face);
  EXPECT_LT((r.point - Vector_3(0.3, 0.4, 0.5)).norm(), 1e-15);
  EXPECT_NEAR(r.distance, 0.5, 1e-15);
  EXPECT_NEAR(std::abs(r.normal.dot(Vector_3(0.6, 0.8, 0.0))), 1.0, 1e-15);
  // (u, v) give the point back.
  EXPECT_LT((m.face_point(5, r.u, r.v) - r.point).norm(), 1e-15);
}

TEST(CadModel, ProjectionStaysInTheTrimmedFace) {
  const auto& m = *cube_cylinder_model();
  // The untrimmed cylinder's closest point (−0.3, 0.4, 0.5) has x < 0: the
  // face's closest point is on its boundary line x = 0, y = 0.5.
  const ar3::Cad_location a = m.project_on_face(5, Vector_3(-0.3, 0.4, 0.5));
  EXPECT_LT((a.point - Vector_3(0, 0.5, 0.5)).norm(), 1e-12);
  // Above the top (z > 1): on the top circle.
  const ar3::Cad_location t = m.project_on_face(5, Vector_3(0.6, 0.8, 1.4));
  EXPECT_LT((t.point - Vector_3(0.3, 0.4, 1.0)).norm(), 1e-12);
  // Face 4 is z = 0 minus the quarter disc: (0.1, 0.1) is in the hole, the
  // closest point of the face is on the circle.
  const ar3::Cad_location b = m.project_on_face(4, Vector_3(0.1, 0.1, -0.2));
  const double s = 0.5 / std::sqrt(2.0);
  EXPECT_LT((b.point - Vector_3(s, s, 0)).norm(), 1e-12);
  EXPECT_EQ(b.point[2], 0.0);  // on the plane's surface exactly
  // Inside the face: the plane's coordinate exactly, the others kept.
  const ar3::Cad_location c = m.project_on_face(2, Vector_3(0.7, 0.8, 1.3));
  EXPECT_EQ(c.point[2], 1.0);
  EXPECT_EQ(c.point[0], 0.7);
  EXPECT_EQ(c.point[1], 0.8);
}

TEST(CadModel, EdgeProjection) {
  const auto& m = *cube_cylinder_model();
  // The circle edges are z = 0 and z = 1; the point (1, 1, z) goes to the middle of its arc.
  int circles = 0;
  for (int e = 1; e <= m.edge_count(); ++e) {
    if (m.edge_kind(e) != "circle") continue;
    ++circles;
    const double z = m.edge_point(e, 0.3)[2];
    const ar3::Cad_location r = m.project_on_edge(e, Vector_3(1, 1, z));
    const double s = 0.5 / std::sqrt(2.0);
    EXPECT_LT((r.point - Vector_3(s, s, z)).norm(), 1e-12);
    EXPECT_LT((m.edge_point(e, r.u) - r.point).norm(), 1e-15);
    // Beyond the arc's end (y < 0): its end point (0.5, 0, z).
    EXPECT_LT((m.project_on_edge(e, Vector_3(0.5, -0.3, z)).point - Vector_3(0.5, 0, z)).norm(), 1e-12);
  }
  EXPECT_EQ(circles, 2);
}

TEST(CadModel, GeneralSurfaceSearchMatchesTheClosedForm) {
  // A NURBS copy of a cylinder face: no closed form, the local search from
  // the nearest sample (or the caller's (u, v)) must find the same points.
  const gp_Cylinder cylinder(gp_Ax3(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), 0.5);
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(cylinder, 0.0, 0.5 * std::numbers::pi, 0.0, 1.0).Face();
  BRepBuilderAPI_NurbsConvert convert(face);
  const ar3::Cad_model_3 m(convert.Shape(), "nurbs cylinder");
  ASSERT_EQ(m.face_count(), 1);
  EXPECT_EQ(m.face_kind(1), "bspline");
  for (const Vector_3& p : {Vector_3(0.6, 0.8, 0.5), Vector_3(0.2, 0.1, 0.9), Vector_3(1.0, 0.05, 0.2)}) {
    const Vector_3 radial(p[0], p[1], 0);
    const Vector_3 expected = 0.5 * radial / radial.norm() + Vector_3(0, 0, p[2]);
    const ar3::Cad_location r = m.project_on_face(1, p);
    EXPECT_LT((r.point - expected).norm(), 1e-12) << p.transpose();
    const ar3::Cad_location g = m.project_on_face(1, p, std::array<double, 2>{r.u, r.v});
    EXPECT_LT((g.point - expected).norm(), 1e-12);
  }
}

TEST(CadModel, TrimPolygonClassifiesAsOpenCascadeDoes) {
  // Every face of the repository's models and of a sphere cut by a plane (a
  // seam, a pole, a trimming circle): (u, v) on a grid over the face's box and
  // a margin, and on its trimming curves (ON), classified by the trim polygon
  // as by OpenCASCADE's BRepClass_FaceClassifier.
  std::vector<std::shared_ptr<const ar3::Cad_model_3>> models = {
      cube_cylinder_model(), std::make_shared<const ar3::Cad_model_3>(ar3::Cad_model_3::read(data + "/wing-in-box.step")),
      std::make_shared<const ar3::Cad_model_3>(ar3::Cad_model_3::read(data + "/cone-cone.step"))};
  {
    const TopoDS_Shape sphere = BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, 0), 1.0).Shape();
    const TopoDS_Shape half = BRepAlgoAPI_Cut(sphere, BRepPrimAPI_MakeBox(gp_Pnt(-2, -2, 0.3), 4, 4, 4).Shape()).Shape();
    models.push_back(std::make_shared<const ar3::Cad_model_3>(half, "cut sphere"));
  }
  std::size_t checked = 0, in = 0, out = 0;
  for (const auto& m : models)
    for (int f = 1; f <= m->face_count(); ++f) {
      const auto b = m->face_uv_bounds(f);
      const double mu = 0.05 * (b[1] - b[0]), mv = 0.05 * (b[3] - b[2]);
      const int n = 23;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          const double u = b[0] - mu + (b[1] - b[0] + 2 * mu) * (i + 0.37) / (n + 1);
          const double v = b[2] - mv + (b[3] - b[2] + 2 * mv) * (j + 0.61) / (n + 1);
          const bool occt = m->in_face_by_occt(f, u, v);
          EXPECT_EQ(m->in_face(f, u, v), occt) << m->source() << " face " << f << " (" << m->face_kind(f) << ") at " << u
                                               << ", " << v;
          ++checked, occt ? ++in : ++out;
        }
      // Points of the face's boundary edges (their pcurves): ON, inside.
      for (int e : m->face_edges(f)) {
        TopoDS_Face face = m->face(f);
        double t0 = 0, t1 = 0;
        const Handle(Geom2d_Curve) c = BRep_Tool::CurveOnSurface(m->edge(e), face, t0, t1);
        if (c.IsNull()) continue;
        for (double s : {0.1, 0.5, 0.9}) {
          const gp_Pnt2d q = c->Value(t0 + s * (t1 - t0));
          EXPECT_TRUE(m->in_face(f, q.X(), q.Y())) << m->source() << " face " << f << " edge " << e;
          ++checked;
        }
      }
    }
  EXPECT_GT(in, 1000u);
  EXPECT_GT(out, 1000u);
  EXPECT_GT(checked, 5000u);
  // The polygon decides almost everything: OpenCASCADE's classifier is left
  // only points near a trim but off it.
  std::size_t fallbacks = 0;
  for (const auto& m : models) fallbacks += m->classifier_fallbacks();
  EXPECT_LT(fallbacks, checked / 50);
}

TEST(CadModel, BrepAndIgesFiles) {
  const auto& m = *cube_cylinder_model();
  const std::string brep = temp_path("cube-cylinder.brep"), iges = temp_path("cube-cylinder.igs");
  ASSERT_TRUE(BRepTools::Write(m.shape(), brep.c_str()));
  const ar3::Cad_model_3 b = ar3::Cad_model_3::read(brep);
  EXPECT_EQ(b.face_count(), 7);
  EXPECT_EQ(b.face_kind(5), "cylinder");
  IGESControl_Controller::Init();
  IGESControl_Writer writer("MM", 1);  // BRep mode: faces, edges, vertices
  writer.AddShape(m.shape());
  writer.ComputeModel();
  ASSERT_TRUE(writer.Write(iges.c_str()));
  const ar3::Cad_model_3 i = ar3::Cad_model_3::read(iges);
  EXPECT_EQ(i.face_count(), 7);
  // Whatever surface type IGES gave the cylinder, the points are the same.
  const ar3::Cad_geometry_3 g(std::make_shared<const ar3::Cad_model_3>(ar3::Cad_model_3::read(iges)), cube_cylinder_mesh());
  const ar3::Surface_projection q = g.project(5, Vector_3(0.6, 0.8, 0.5));
  EXPECT_LT((q.point - Vector_3(0.3, 0.4, 0.5)).norm(), 1e-9);
  std::filesystem::remove(brep);
  std::filesystem::remove(iges);
}

TEST(CadModel, ReadErrorsNameTheFileAndOpenCascadesReason) {
  const std::string bad = temp_path("garbage.step");
  std::ofstream(bad) << "this is not ISO-10303-21\n";
  const std::string e = error_of([&] { ar3::Cad_model_3::read(bad); });
  EXPECT_NE(e.find(bad), std::string::npos) << e;
  EXPECT_NE(e.find("could not read it as STEP"), std::string::npos) << e;
  EXPECT_NE(e.find("StepFile"), std::string::npos) << e;  // OpenCASCADE's own words
  std::filesystem::remove(bad);
  EXPECT_NE(error_of([] { ar3::Cad_model_3::read("/nonexistent/x.step"); }).find("cannot open"), std::string::npos);
  EXPECT_NE(error_of([] { ar3::Cad_model_3::read(data + "/cube-cylinder.mesh"); }).find("not a CAD model file"),
            std::string::npos);
  const std::string empty_brep = temp_path("empty.brep");
  std::ofstream(empty_brep) << "nothing\n";
  EXPECT_NE(error_of([&] { ar3::Cad_model_3::read(empty_brep); }).find("could not read it as BRep"), std::string::npos);
  std::filesystem::remove(empty_brep);
}

TEST(CadGeometry, AssociatesPatchesRidgesCorners) {
  const ar3::Cad_geometry_3 g(cube_cylinder_model(), cube_cylinder_mesh());
  const ar3::Cad_association& a = g.association();
  ASSERT_EQ(a.patches.size(), 7u);
  for (const auto& p : a.patches) {
    EXPECT_EQ(p.face, p.patch);  // this tessellation numbered its patches as the CAD faces
    EXPECT_LT(p.max_distance, 1e-12);
  }
  // The 15 CAD edges are the 15 ridges, each between two patches: one edge per pair.
  ASSERT_EQ(a.ridges.size(), 15u);
  std::set<int> edges;
  for (const auto& r : a.ridges) {
    ASSERT_EQ(r.edges.size(), 1u);
    edges.insert(r.edges[0]);
    EXPECT_LT(r.max_distance, 1e-12);
  }
  EXPECT_EQ(edges.size(), 15u);
  ASSERT_EQ(a.corners.size(), 10u);
  std::set<int> vertices;
  for (const auto& c : a.corners) {
    vertices.insert(c.cad_vertex);
    EXPECT_LT(c.distance, 1e-12);
  }
  EXPECT_EQ(vertices.size(), 10u);
  EXPECT_NE(g.association_text().find("patch 5 -> face 5 (cylinder)"), std::string::npos);
  // The engine's view: a Boundary_projector over it.
  const ar3::Boundary_projector projector(g);
  EXPECT_TRUE(projector.has_patch(5));
  EXPECT_FALSE(projector.has_patch(8));
  EXPECT_LT((projector.project(5, Vector_3(0.6, 0.8, 0.5)).point - Vector_3(0.3, 0.4, 0.5)).norm(), 1e-15);
  // Its ridges: every ridge's edge is found from either patch order, and a
  // point near it lands on both faces; patches that share no edge have none.
  EXPECT_TRUE(projector.knows_ridges());
  for (const auto& r : a.ridges) {
    const Vector_3 near = g.model().project_on_edge(r.edges[0], Vector_3(0.31, 0.42, 0.53)).point + Vector_3(1e-3, -2e-3, 1e-3);
    for (const auto& [pa, pb] : {std::pair(r.patch_a, r.patch_b), std::pair(r.patch_b, r.patch_a)}) {
      const auto q = projector.project_ridge(pa, pb, near);
      ASSERT_TRUE(q) << r.patch_a << "|" << r.patch_b;
      EXPECT_LT((projector.project(pa, *q).point - *q).norm(), 1e-12);
      EXPECT_LT((projector.project(pb, *q).point - *q).norm(), 1e-12);
    }
  }
  std::set<std::pair<int, int>> pairs;
  for (const auto& r : a.ridges) pairs.insert(std::minmax(r.patch_a, r.patch_b));
  for (int pa = 1; pa <= 7; ++pa)
    for (int pb = pa + 1; pb <= 7; ++pb)
      if (!pairs.count({pa, pb})) {
        EXPECT_FALSE(projector.project_ridge(pa, pb, Vector_3(0.5, 0.5, 0.5)));
      }
}

TEST(CadGeometry, AssociationIsByDistanceNotNumbering) {
  ar3::Mesh_data mesh = cube_cylinder_mesh();
  for (int& ref : mesh.triangle_refs) ref = 100 - 7 * ref;  // 93, 86, ..., 51
  const ar3::Cad_geometry_3 g(cube_cylinder_model(), mesh);
  for (int face = 1; face <= 7; ++face) EXPECT_EQ(g.face_of(100 - 7 * face), face);
  EXPECT_FALSE(g.has_patch(5));
}

TEST(CadGeometry, RefusesAModelThatDoesNotMatch) {
  const std::string e = error_of([] { ar3::Cad_geometry_3 g(data + "/cone-cone.step", cube_cylinder_mesh()); });
  EXPECT_NE(e.find("cone-cone.step: the CAD model does not match"), std::string::npos) << e;
  // Every patch of the cube-cylinder finds no face of the cones' model.
  for (int patch = 1; patch <= 7; ++patch)
    EXPECT_NE(e.find("patch " + std::to_string(patch) + " ("), std::string::npos) << patch << "\n" << e;
  EXPECT_NE(e.find("found no CAD face"), std::string::npos);
}

TEST(CadGeometry, RefusesAmbiguousPatches) {
  // Two faces on the same unit square: a patch on it lies on both alike.
  const gp_Pln plane(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1));
  TopoDS_Compound both;
  BRep_Builder builder;
  builder.MakeCompound(both);
  builder.Add(both, BRepBuilderAPI_MakeFace(plane, 0, 1, 0, 1).Face());
  builder.Add(both, BRepBuilderAPI_MakeFace(plane, 0, 1, 0, 1).Face());
  ar3::Mesh_data square;
  square.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  square.triangle_refs = {3, 3};
  const std::string e = error_of([&] {
    ar3::Cad_geometry_3 g(std::make_shared<const ar3::Cad_model_3>(both, "two-squares"), square);
  });
  EXPECT_NE(e.find("patch 3 (4 vertices) is ambiguous: it lies on CAD faces 1 and 2 alike"), std::string::npos) << e;
  // One square alone: matched.
  const ar3::Cad_geometry_3 one(
      std::make_shared<const ar3::Cad_model_3>(BRepBuilderAPI_MakeFace(plane, 0, 1, 0, 1).Face(), "square"), square);
  EXPECT_EQ(one.face_of(3), 1);
}

TEST(CadGeometry, PatchOverSeveralFaces) {
  // The six planar sides of the cube-cylinder as one patch (a gmsh physical
  // group over several faces): matched to the six faces, projected face by face.
  ar3::Mesh_data mesh = cube_cylinder_mesh();
  for (int& ref : mesh.triangle_refs)
    if (ref != 5) ref = 9;
  const ar3::Cad_geometry_3 g(cube_cylinder_model(), mesh);
  EXPECT_EQ(g.faces_of(9), (std::vector<int>{1, 2, 3, 4, 6, 7}));
  EXPECT_EQ(g.faces_of(5), (std::vector<int>{5}));
  EXPECT_NE(g.association_text().find("patch 9 -> faces 1+2+3+4+6+7 (plane, plane, plane, plane, plane, plane)"),
            std::string::npos)
      << g.association_text();
  // Every vertex of the patch is on one of its faces; a point off a side
  // lands on that side, the nearest.
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.triangle_refs[t] != 9) continue;
    for (ar3::Index v : mesh.triangles[t]) {
      const Vector_3 x(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]);
      EXPECT_LT((g.project(9, x).point - x).norm(), 1e-12) << v;
    }
  }
  EXPECT_LT((g.project(9, Vector_3(-0.01, 0.7, 0.3)).point - Vector_3(0, 0.7, 0.3)).norm(), 1e-15);
  EXPECT_LT((g.project(9, Vector_3(0.7, 0.3, 1.02)).point - Vector_3(0.7, 0.3, 1)).norm(), 1e-15);
  // The ridge between the patch and the cylinder: the cylinder's four edges.
  ASSERT_EQ(g.association().ridges.size(), 1u);
  EXPECT_EQ(g.association().ridges[0].edges.size(), 4u);
  EXPECT_EQ(g.association().ridges[0].off, 0u);
  // The side file still gives every boundary vertex back.
  for (const auto& r : ar3::cad_association_records(mesh, g)) {
    const auto& x = mesh.points[r.vertex - 1];
    Vector_3 q;
    if (r.entity == ar3::Cad_location::Entity::face) q = g.model().face_point(r.id, r.u, r.v);
    else if (r.entity == ar3::Cad_location::Entity::edge) q = g.model().edge_point(r.id, r.u);
    else q = g.model().vertex_point(r.id);
    EXPECT_LT((q - Vector_3(x[0], x[1], x[2])).norm(), 1e-12) << r.vertex;
  }
}

TEST(CadGeometry, ToleratesAVertexLeftOffItsFaceAndNamesIt) {
  // One cylinder vertex 3.67e-3 inside the cylinder (as a refused projection
  // leaves it): matched, reported; 0.1 off (beyond 1e-2 x the diagonal): refused, named.
  ar3::Mesh_data mesh = cube_cylinder_mesh();
  const ar3::Cad_geometry_3 exact(cube_cylinder_model(), mesh);
  ar3::Index moved = 0;
  for (std::size_t t = 0; t < mesh.triangles.size() && !moved; ++t)
    if (mesh.triangle_refs[t] == 5)
      for (ar3::Index v : mesh.triangles[t]) {
        const auto& x = mesh.points[v];
        if (x[2] > 0.2 && x[2] < 0.8 && std::hypot(x[0], x[1]) > 0.49) moved = v;
      }
  ASSERT_NE(moved, 0u);
  auto shifted = [&](double d) {
    ar3::Mesh_data m = mesh;
    const double r = std::hypot(m.points[moved][0], m.points[moved][1]);
    m.points[moved][0] *= (r - d) / r, m.points[moved][1] *= (r - d) / r;
    return m;
  };
  const ar3::Mesh_data off = shifted(3.67e-3);
  const ar3::Cad_geometry_3 g(cube_cylinder_model(), off);
  const ar3::Cad_association::Patch* p5 = nullptr;
  for (const auto& p : g.association().patches)
    if (p.patch == 5) p5 = &p;
  ASSERT_TRUE(p5);
  EXPECT_EQ(p5->face, 5);
  EXPECT_EQ(p5->off, 1u);
  EXPECT_NEAR(p5->off_distance, 3.67e-3, 1e-12);
  EXPECT_EQ(p5->worst_vertex, moved);
  EXPECT_LT(p5->max_distance, 1e-12);
  EXPECT_NE(g.association_text().find("1 vertex off by up to 0.00367"), std::string::npos) << g.association_text();
  const std::string e = error_of([&] { ar3::Cad_geometry_3 far(cube_cylinder_model(), shifted(0.1)); });
  EXPECT_NE(e.find("patch 5 ("), std::string::npos) << e;
  EXPECT_NE(e.find("found no CAD face within 1.73e-06"), std::string::npos) << e;
}

TEST(CadGeometry, ReadsBackItsOwnOutputWithTheModel) {
  // Adapt the cube-cylinder on its STEP model (a short run: sizes 0.12, two
  // size passes), write it, read it back and match it to the same model: every
  // boundary vertex on its face, nothing left off (issue 17).
  const ar3::Cad_geometry_3 g(cube_cylinder_model(), cube_cylinder_mesh());
  const ar3::Boundary_projector projector(g);
  ar3::Tet_mesh_3 mesh(cube_cylinder_mesh());
  ar3::Adapt_parameters p;
  p.max_passes = 2, p.optimization_passes = 1, p.geometry = &projector;
  const ar3::Adapt_report r =
      ar3::adapt(mesh, ar3::Analytic_metric_field([](const Vector_3&) { return ar3::Metric_3::isotropic(0.12); }), p);
  EXPECT_GT(r.total.splits, 0u);
  const std::string path = temp_path("own-output.mesh");
  ar3::io::write_mesh(path, mesh.to_mesh_data());
  const ar3::Mesh_data back = ar3::io::read_mesh(path);
  std::filesystem::remove(path);
  const ar3::Cad_geometry_3 again(cube_cylinder_model(), back);
  for (const auto& q : again.association().patches) {
    EXPECT_EQ(q.face, q.patch);
    EXPECT_EQ(q.off, 0u) << "patch " << q.patch;
    EXPECT_LT(q.max_distance, 1e-12) << "patch " << q.patch;
  }
  EXPECT_TRUE(ar3::vertices_off_geometry(back, ar3::Boundary_projector(again), 1e-12).empty());
}

TEST(CadGeometry, AssociationSideFileLocatesEveryBoundaryVertex) {
  const ar3::Mesh_data& mesh = cube_cylinder_mesh();
  const ar3::Cad_geometry_3 g(cube_cylinder_model(), mesh);
  const std::vector<ar3::Cad_vertex_record> records = ar3::cad_association_records(mesh, g);
  const ar3::Cad_model_3& m = g.model();
  std::size_t counts[3] = {0, 0, 0};
  std::set<ar3::Index> boundary;
  for (const auto& t : mesh.triangles) boundary.insert(t.begin(), t.end());
  EXPECT_EQ(records.size(), boundary.size());
  for (const auto& r : records) {
    const auto& x = mesh.points[r.vertex - 1];
    const Vector_3 p(x[0], x[1], x[2]);
    // The recorded entity and parameters give the vertex back.
    Vector_3 q;
    if (r.entity == ar3::Cad_location::Entity::face) q = m.face_point(r.id, r.u, r.v), ++counts[0];
    else if (r.entity == ar3::Cad_location::Entity::edge) q = m.edge_point(r.id, r.u), ++counts[1];
    else q = m.vertex_point(r.id), ++counts[2];
    EXPECT_LT((q - p).norm(), 1e-12) << "vertex " << r.vertex;
  }
  EXPECT_EQ(counts[2], 10u);  // the corners
  // Ridge vertices: on two patches, not corners; each of the 15 ridges runs
  // between two corners.
  std::size_t on_ridges = 0;
  for (const auto& r : g.association().ridges) on_ridges += r.vertices;
  EXPECT_EQ(counts[1], on_ridges - 2 * 15);
  EXPECT_EQ(counts[0], boundary.size() - counts[1] - counts[2]);
  // Written and parsed back: the same records.
  const std::string text = ar3::cad_association_text(records, "cube-cylinder.step", mesh.points.size());
  const ar3::Cad_association_file f = ar3::parse_cad_association(text, "x.cad");
  EXPECT_EQ(f.model, "cube-cylinder.step");
  EXPECT_EQ(f.vertices, mesh.points.size());
  ASSERT_EQ(f.records.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(f.records[i].vertex, records[i].vertex);
    EXPECT_EQ(f.records[i].entity, records[i].entity);
    EXPECT_EQ(f.records[i].id, records[i].id);
    EXPECT_EQ(f.records[i].u, records[i].u);
    EXPECT_EQ(f.records[i].v, records[i].v);
  }
  // Bad files: the line and what was expected.
  EXPECT_NE(error_of([] { ar3::parse_cad_association("ar3-cad-association 1\n5 face 2 0.5\n", "y.cad"); })
                .find("y.cad:2: face needs 2 parameters, got 1"),
            std::string::npos);
  EXPECT_NE(error_of([] { ar3::parse_cad_association("ar3-cad-association 1\n5 surface 2 0.5 1\n", "y.cad"); })
                .find("y.cad:2: unknown entity 'surface'"),
            std::string::npos);
  EXPECT_NE(error_of([] { ar3::parse_cad_association("hello\n", "y.cad"); }).find("y.cad:1: expected 'ar3-cad-association 1'"),
            std::string::npos);
}

TEST(CadGeometry, GeometryFileDispatchesCadModels) {
  const ar3::Geometry_file g(data + "/cube-cylinder.step", cube_cylinder_mesh());
  ASSERT_NE(g.cad(), nullptr);
  EXPECT_EQ(g.analytic(), nullptr);
  EXPECT_NE(g.description().find("patch 5 face 5 cylinder"), std::string::npos) << g.description();
  EXPECT_LT((g.projector().project(5, Vector_3(0.6, 0.8, 0.5)).point - Vector_3(0.3, 0.4, 0.5)).norm(), 1e-15);
}
