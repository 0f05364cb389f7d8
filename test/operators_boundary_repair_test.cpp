// Tests of operators/boundary_repair.h through the driver's boundary
// projection (adapt.h, project_boundary_vertices): a projection refused as
// the mesh stands (an interior vertex sits between a boundary vertex and its
// surface) is then carried out by the local fix, the mesh staying valid.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/operators/boundary_repair.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <gtest/gtest.h>

#include "test_meshes.h"

using namespace Anisotropic_remeshing_3;

namespace {

Metric_3 uniform(const Vector_3&) { return Metric_3::isotropic(0.5); }

// The 2 × 2 × 2 Kuhn cube with its centre vertex raised to height z, the
// index of the centre of the top face (z = 1) and of the raised vertex.
struct Raised_cube {
  Mesh_data data;
  Index top = invalid_index, inner = invalid_index;
  explicit Raised_cube(double z) : data(ar3_test::make_grid({.n = 2})) {
    for (Index v = 0; v < data.points.size(); ++v) {
      const auto& p = data.points[v];
      if (p[0] == 0.5 && p[1] == 0.5 && p[2] == 1.0) top = v;
      if (p[0] == 0.5 && p[1] == 0.5 && p[2] == 0.5) inner = v;
    }
    data.points[inner][2] = z;
  }
};

}  // namespace

TEST(BoundaryRepair, ProjectionRefusedOnceThenFixed) {
  // The top patch's true surface is the plane z = 0.9; the interior vertex
  // right under the top face's centre is at z = 0.95, between it and its target.
  Raised_cube cube(0.95);
  ASSERT_TRUE(check_validity(cube.data).valid());
  Tet_mesh_3 mesh(cube.data);
  ASSERT_EQ(mesh.vertex_class(cube.top), Vertex_class::surface);
  Analytic_geometry_3 g;
  g.assign(ar3_test::z_max, Analytic_surface_3::plane(Vector_3(0, 0, 0.9), Vector_3(0, 0, 1)));
  const Boundary_projector projector(g);
  const Analytic_metric_field field(uniform);
  Remeshing_context ctx(mesh, field);
  ctx.set_geometry(&projector);

  // Refused as it stands: a tet of the ball would be inverted at the target.
  const Vector_3 target(0.5, 0.5, 0.9);
  std::vector<Index> ball;
  mesh.ball(cube.top, ball);
  bool refused = false;
  for (Index t : ball) refused = refused || !ctx.is_positive_with(mesh.tet_vertices(t), cube.top, target);
  ASSERT_TRUE(refused);

  // The driver's projection: the top-face centre ends on the plane exactly,
  // the blocking interior vertex carried along, every tet positive.
  internal::project_boundary_vertices(ctx);
  ASSERT_TRUE(mesh.is_vertex_alive(cube.top));
  EXPECT_EQ(mesh.point(cube.top), target);
  EXPECT_LT(mesh.point(cube.inner)[2], 0.9);  // carried along, below the plane
  EXPECT_EQ(ctx.counts().projections_refused, 0u);
  EXPECT_TRUE(check_validity(mesh.to_mesh_data()).valid()) << check_validity(mesh.to_mesh_data()).summary();
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      EXPECT_TRUE(ctx.is_positive(mesh.tet_vertices(t))) << t;
    }
}

TEST(BoundaryRepair, NothingChangesWhenNoFixApplies) {
  // A target the interior vertex cannot follow (it would leave the cube
  // through the bottom): carrying is refused and undone. Then either the
  // collapse of the vertex onto a neighbour on its patch is accepted, or the
  // mesh is exactly as it was; valid either way.
  Raised_cube cube(0.95);
  Tet_mesh_3 mesh(cube.data);
  const Mesh_data before = mesh.to_mesh_data();
  const Analytic_metric_field field(uniform);
  Remeshing_context ctx(mesh, field);
  const Boundary_repair r = repair_off_surface_vertex(ctx, cube.top, Vector_3(0.5, 0.5, -0.5));
  if (r == Boundary_repair::none) {
    EXPECT_TRUE(ar3_test::same_mesh(mesh.to_mesh_data(), before));
  }
  EXPECT_NE(r, Boundary_repair::carried);
  EXPECT_TRUE(check_validity(mesh.to_mesh_data()).valid());
}
