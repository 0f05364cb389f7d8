// Tests of boundary_layers.h: 10 layers on the sphere in a box (valid, the
// input kept away from the layers, heights h0 q^k, columns along ∇Φ), the
// stops (collision with the mesh above, medial axis) and bad input.
#include <Anisotropic_remeshing_3/boundary_layers.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <iterator>
#include <map>
#include <numbers>
#include <limits>
#include <set>
#include <string>

#include "test_files.h"
#include "test_meshes.h"

using namespace Anisotropic_remeshing_3;

namespace {
Tet_mesh_3 sphere_in_box() { return Tet_mesh_3(io::read_mesh(std::string(AR3_DATA_DIR) + "/sphere-in-box.mesh")); }

std::set<std::array<Index, 4>> sorted_tets(const Tet_mesh_3& mesh, const std::vector<std::uint8_t>* skip_with = nullptr) {
  std::set<std::array<Index, 4>> s;
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    auto v = mesh.tet_vertices(t);
    if (skip_with && ((*skip_with)[v[0]] || (*skip_with)[v[1]] || (*skip_with)[v[2]] || (*skip_with)[v[3]])) continue;
    std::sort(v.begin(), v.end());
    s.insert(v);
  }
  return s;
}
}  // namespace

class BoundaryLayersBothMethods : public ::testing::TestWithParam<Boundary_layer_method> {};
INSTANTIATE_TEST_SUITE_P(Methods, BoundaryLayersBothMethods,
                         ::testing::Values(Boundary_layer_method::prisms, Boundary_layer_method::paper),
                         [](const auto& info) { return info.param == Boundary_layer_method::prisms ? "prisms" : "paper"; });

TEST_P(BoundaryLayersBothMethods, TenLayersOnTheSphere) {
  Tet_mesh_3 mesh = sphere_in_box();
  Boundary_layer_options opt;
  opt.method = GetParam();
  opt.body = {7};
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-5, 1.2, 10};
  // The input tets without a body vertex.
  std::vector<std::uint8_t> on_body(mesh.vertex_capacity(), 0);
  {
    const int id[] = {7};
    const Body_surface body(mesh, id);
    for (Index v : body.vertices()) on_body[v] = 1;
  }
  const auto away = sorted_tets(mesh, &on_body);
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_EQ(r.columns, 159u);
  EXPECT_EQ(r.layers_complete, 10);
  EXPECT_TRUE(r.stops.empty());
  EXPECT_EQ(r.vertices_after, r.vertices_before + 10 * 159);
  EXPECT_GT(r.tets_after, r.tets_before);
  // Valid: every tet positive (exact), conforming, the boundary kept.
  const Validity_report v = check_validity(mesh.to_mesh_data());
  EXPECT_TRUE(v.valid()) << v.summary();
  // Every input tet away from the body is still there.
  const auto after = sorted_tets(mesh);
  for (const auto& t : away) EXPECT_TRUE(after.count(t));
  // Heights along ∇Φ: h0 q^k within 20 % at ≥ 95 % of the columns; column edges within 15°.
  const Boundary_layer_measures m = measure_boundary_layers(mesh, r, opt.law);
  EXPECT_EQ(m.columns_measured, 159u);
  EXPECT_GE(m.heights_within, std::size_t(0.95 * 159));
  EXPECT_EQ(m.column_edges, 1590u);
  // Every column vertex is inserted on ∇Φ: every column edge is along it.
  EXPECT_EQ(m.column_edges_aligned, 1590u);
  EXPECT_LT(m.worst_column_angle_degrees, 1e-3);
  const int id7[] = {7};
  const std::size_t body_triangles = Body_surface(sphere_in_box(), id7).size();
  EXPECT_EQ(body_triangles, 314u);
  std::size_t on_edge = 0, in_star = 0;
  for (int k = 0; k < 10; ++k) {
    if (GetParam() == Boundary_layer_method::prisms) {
      // Every column moved: each body triangle's prism is 3 tets.
      EXPECT_EQ(r.prism_tets[k], 3 * body_triangles);
      EXPECT_EQ(r.split_on_edge[k] + r.inserted_in_star[k], 0u);
    } else {
      EXPECT_EQ(r.split_on_edge[k] + r.inserted_in_star[k], r.inserted[k]);
      EXPECT_EQ(r.prism_tets[k], 0u);
    }
    on_edge += r.split_on_edge[k], in_star += r.inserted_in_star[k];
  }
  if (GetParam() == Boundary_layer_method::paper) {
    EXPECT_GT(on_edge, 0u);
  }
  // The layer tets: with prisms at least the 3 per body triangle and layer.
  if (GetParam() == Boundary_layer_method::prisms) {
    EXPECT_GE(r.layer_tets, 30 * body_triangles);
  }
  // The report-free measure finds the same columns.
  const int id[] = {7};
  const Wall_column_measures w = measure_wall_columns(mesh, id, opt.law);
  EXPECT_EQ(w.body_vertices, 159u);
  EXPECT_EQ(w.full_columns, 159u);
  EXPECT_NEAR(w.median_first_height, 1e-5, 1e-6);
  EXPECT_GE(w.layer_vertices, 1590u);
  EXPECT_EQ(w.no_first_cell, 0u);
}

// The input has no layers: no aligned cell below 1.2 y_K at any body vertex.
TEST(BoundaryLayers, WallColumnsOfAMeshWithoutLayers) {
  const Tet_mesh_3 mesh = sphere_in_box();
  const int id[] = {7};
  const Wall_column_measures w = measure_wall_columns(mesh, id, {Boundary_layer_law::Kind::geometric, 1e-5, 1.2, 10});
  EXPECT_EQ(w.body_vertices, 159u);
  EXPECT_EQ(w.full_columns, 0u);
  EXPECT_EQ(w.no_first_cell, 159u);
  EXPECT_EQ(w.layer_vertices, 0u);
}

// A box face as the body: at its rim grad phi lies in the side walls. With
// the paper's insertion the point on it would make a flat tet on a wall;
// with prisms not sliding on the walls, moving the top would move the wall's
// faces. Either way those columns stop at layer 1, say where, and the others
// grow.
TEST_P(BoundaryLayersBothMethods, ColumnsAtTheRimOfTheBodyStopAndSayWhere) {
  Tet_mesh_3 mesh = sphere_in_box();
  Boundary_layer_options opt;
  opt.method = GetParam();
  opt.slide_on_planar_walls = false;
  opt.body = {1};
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-3, 1.2, 3};
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_EQ(r.columns, 97u);
  EXPECT_EQ(r.layers_complete, 0);
  ASSERT_EQ(r.stops.size(), 32u);  // the rim of the 9 x 9 face
  for (const auto& s : r.stops) {
    EXPECT_EQ(s.layer, 1);
    if (GetParam() == Boundary_layer_method::paper) {
      EXPECT_NE(s.reason.find("cannot be inserted without an invalid tet"), std::string::npos) << s.reason;
      EXPECT_NE(s.reason.find("(-0.999, "), std::string::npos) << s.reason;  // the point, on x = -1 + h0
    } else {
      // Moving the top would move a wall's face: the column stays.
      EXPECT_NE(s.reason.find("is on boundary patch"), std::string::npos) << s.reason;
      EXPECT_NE(s.reason.find("which is not the body"), std::string::npos) << s.reason;
    }
    EXPECT_DOUBLE_EQ(s.point[0], -1.0);
    EXPECT_TRUE(std::abs(std::abs(s.point[1]) - 1.0) < 1e-12 || std::abs(std::abs(s.point[2]) - 1.0) < 1e-12);
  }
  ASSERT_EQ(r.inserted.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(r.inserted[k], 65u);
  EXPECT_TRUE(check_validity(mesh.to_mesh_data()).valid());
  const Boundary_layer_measures m = measure_boundary_layers(mesh, r, opt.law);
  EXPECT_EQ(m.columns_measured, 65u);
  EXPECT_EQ(m.column_edges_aligned, 195u);
}

// Layers thicker than the room above the body: the columns stop where the
// layer would reach the next vertex up (or where the point on ∇Φ is beyond
// the star of the column's top), and the report says where.
TEST_P(BoundaryLayersBothMethods, StopsWhereLayersWouldCollide) {
  Tet_mesh_3 mesh = sphere_in_box();
  Boundary_layer_options opt;
  opt.method = GetParam();
  opt.body = {7};
  opt.law = {Boundary_layer_law::Kind::geometric, 0.05, 1.5, 6};  // y_6 = 0.83: beyond the box
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_LT(r.layers_complete, 6);
  ASSERT_FALSE(r.stops.empty());
  for (const auto& s : r.stops) {
    EXPECT_GE(s.layer, 1);
    EXPECT_TRUE(s.reason.find("collide") != std::string::npos || s.reason.find("no edge") != std::string::npos ||
                s.reason.find("invalid tet") != std::string::npos)
        << s.reason;
  }
  EXPECT_TRUE(check_validity(mesh.to_mesh_data()).valid());
}

// Two opposite box faces as the body: the medial plane x = 0 is where the
// layers from both sides would meet; 10 layers of 0.1 cannot fit.
TEST_P(BoundaryLayersBothMethods, OppositeWallsStopBeforeTheMedialPlane) {
  Tet_mesh_3 mesh = sphere_in_box();
  Boundary_layer_options opt;
  opt.method = GetParam();
  opt.body = {1, 2};
  opt.law = {Boundary_layer_law::Kind::geometric, 0.1, 1.0, 12};
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_LT(r.layers_complete, 12);
  EXPECT_FALSE(r.stops.empty());
  EXPECT_TRUE(check_validity(mesh.to_mesh_data()).valid());
}

TEST(BoundaryLayers, BadInputIsRefused) {
  Tet_mesh_3 mesh = sphere_in_box();
  Boundary_layer_options opt;
  opt.body = {9};
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-5, 1.2, 10};
  EXPECT_THROW(generate_boundary_layers(mesh, opt), Error);
  opt.body = {7};
  opt.law.h0 = 0.0;
  EXPECT_THROW(generate_boundary_layers(mesh, opt), Error);
  opt.law.h0 = 1e-5, opt.law.growth = 0.9;
  EXPECT_THROW(generate_boundary_layers(mesh, opt), Error);
  opt.law.growth = 1.2, opt.law.layers = 0;
  EXPECT_THROW(generate_boundary_layers(mesh, opt), Error);
  EXPECT_EQ(mesh.number_of_tets(), 3872u);  // untouched
}

// insert_in_star: a point inside a tet of the ball (1 → 4), on an edge of it
// (the shell of the edge, 6 → 12), outside the ball, and on the boundary.
namespace {
Index vertex_at(const Tet_mesh_3& mesh, const Vector_3& p) {
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_vertex_alive(v) && (Vector_3(mesh.point(v)) - p).norm() < 1e-12) return v;
  return invalid_index;
}
}  // namespace

TEST(BoundaryLayers, InsertInStar) {
  using namespace ar3_test;
  Grid_options o;
  o.n = 2;
  const Tet_mesh_3 base(make_grid(o));
  const Invariants before = Invariants::of(base.to_mesh_data());
  const Analytic_metric_field field([](const Vector_3&) { return Metric_3::isotropic(1.0); });
  const Vector_3 centre(0.5, 0.5, 0.5);
  struct Case {
    Vector_3 p;
    Vector_3 from;
    bool inserted;
    long long tets_added;
  };
  const Case cases[] = {
      {centre + Vector_3(0.1, 0.13, 0.17), centre, true, 3},   // inside one tet
      {centre + Vector_3(0.1, 0.1, 0.1), centre, true, 6},     // on the cube diagonal: its 6 tets
      {centre + Vector_3(0.6, 0.0, 0.0), centre, false, 0},    // outside the ball
      {Vector_3(0.0, 0.6, 0.55), Vector_3(0.0, 0.5, 0.5), false, 0},  // on the wall x = 0: a flat tet
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(boundary_layer_detail::format_point(c.p));
    Tet_mesh_3 mesh = base;
    Remeshing_context ctx(mesh, field);
    Cavity cavity;
    const Index from = vertex_at(mesh, c.from);
    ASSERT_NE(from, invalid_index);
    const Index v = boundary_layer_detail::insert_in_star(ctx, cavity, from, c.p);
    EXPECT_EQ(v != invalid_index, c.inserted);
    EXPECT_EQ((long long)mesh.number_of_tets() - (long long)base.number_of_tets(), c.tets_added);
    EXPECT_EQ(mesh.number_of_vertices(), base.number_of_vertices() + (c.inserted ? 1 : 0));
    if (v != invalid_index) {
      EXPECT_EQ(Vector_3(mesh.point(v)), c.p);  // exactly at the point asked
      std::vector<Index> shell;
      mesh.shell(from, v, shell);
      EXPECT_FALSE(shell.empty());  // the column edge (from, v)
    }
    const Mesh_data after = mesh.to_mesh_data();
    EXPECT_TRUE(valid_by_oracle(after));  // every tet positive by exact predicates, conforming
    EXPECT_TRUE(kept(before, after));     // volume, boundary patches and areas
  }
}

// The same box face, prisms: the rim columns slide on the side walls (their
// direction is in the walls' planes, their points on them exactly, the
// walls' faces between them keep the walls' patches), so every column is
// full; the corner columns slide along the box's vertical edges.
TEST(BoundaryLayers, RimColumnsSlideOnTheSideWalls) {
  Tet_mesh_3 mesh = sphere_in_box();
  const auto before = mesh.to_mesh_data();
  Boundary_layer_options opt;
  opt.body = {1};
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-3, 1.2, 3};
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_EQ(r.columns, 97u);
  EXPECT_EQ(r.layers_complete, 3);
  EXPECT_TRUE(r.stops.empty()) << r.stops.front().reason;
  std::size_t on_walls = 0;
  for (const auto& [root, col] : r.column_vertices) {
    ASSERT_EQ(col.size(), 4u);
    const Vector_3 P = mesh.point(root);
    const bool rim = std::abs(std::abs(P[1]) - 1.0) == 0.0 || std::abs(std::abs(P[2]) - 1.0) == 0.0;
    if (!rim) continue;
    ++on_walls;
    for (int k = 1; k <= 3; ++k) {
      const Vector_3 x = mesh.point(col[k]);
      EXPECT_NEAR(x[0], -1.0 + opt.law.layer_height(k), 1e-15);
      // On the wall(s) of the root, exactly.
      for (int axis : {1, 2})
        if (std::abs(P[axis]) == 1.0) {
          EXPECT_EQ(x[axis], P[axis]);
        }
      EXPECT_NE(mesh.vertex_class(col[k]), Vertex_class::interior);
    }
  }
  EXPECT_EQ(on_walls, 32u);
  const Mesh_data after = mesh.to_mesh_data();
  EXPECT_TRUE(ar3_test::valid_by_oracle(after));
  EXPECT_TRUE(ar3_test::consistent(mesh));
  // Every patch keeps its area (the walls are planes: the layers' faces on them
  // replace the faces they cover), the volume is kept.
  const auto a0 = ar3_test::patch_areas(before), a1 = ar3_test::patch_areas(after);
  for (const auto& [id, area] : a0) EXPECT_NEAR(a1.at(id), area, 1e-12 * area) << "patch " << id;
  EXPECT_NEAR(check_validity(after).total_volume, check_validity(before).total_volume, 1e-12);
}

// Prisms on the floor of a grid cube: the 4 columns off the rim move, the 12
// on the rim slide on the side walls (the 4 at the corners along the cube's
// vertical edges); the result is valid (exact orientation), consistent, the
// volume and every patch's area are kept, and each layer's prisms fill the
// 18 floor triangles.
TEST(BoundaryLayers, PrismsOnTheFloorOfAGridCube) {
  using namespace ar3_test;
  Grid_options o;
  o.n = 3;
  o.ridge_refs = true;  // the cube's vertical edges are feature lines: the corner columns' points go on them
  Tet_mesh_3 mesh(make_grid(o));
  const Invariants before = Invariants::of(mesh.to_mesh_data());
  const auto lengths_before = feature_lengths(mesh);
  Boundary_layer_options opt;
  opt.body = {z_min};
  opt.law = {Boundary_layer_law::Kind::geometric, 0.01, 1.5, 3};
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_EQ(r.columns, 16u);
  EXPECT_TRUE(r.stops.empty());
  ASSERT_EQ(r.inserted.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r.inserted[k], 16u);
    EXPECT_EQ(r.prism_tets[k], 18u * 3u);
  }
  const Mesh_data after = mesh.to_mesh_data();
  EXPECT_TRUE(valid_by_oracle(after));
  EXPECT_TRUE(consistent(mesh));
  EXPECT_TRUE(kept(before, after));
  const auto lengths_after = feature_lengths(mesh);
  ASSERT_EQ(lengths_after.size(), lengths_before.size());
  for (const auto& [ref, length] : lengths_before) EXPECT_NEAR(lengths_after.at(ref), length, 1e-12) << "feature line " << ref;
  const Boundary_layer_measures m = measure_boundary_layers(mesh, r, opt.law);
  EXPECT_EQ(m.columns_measured, 16u);
  EXPECT_EQ(m.heights_within, 16u);
  EXPECT_EQ(m.column_edges_aligned, 48u);
  EXPECT_LT(m.worst_height_error, 1e-9);
}

// A vertex of the mesh above close to the wall, which may not be pushed
// (pushes_per_layer = 0): without re-meshing above, the columns under it
// stop at the layer that would reach it; with it (the default), the mesh
// above is re-meshed there (remesh_above) and every column is full, the
// result valid by exact predicates and the heights h0 q^k.
TEST(BoundaryLayers, MeshAboveReMeshedInsteadOfStopping) {
  using namespace ar3_test;
  auto run = [](bool remesh, Tet_mesh_3& mesh) {
    Grid_options o;
    o.n = 3;
    mesh = Tet_mesh_3(make_grid(o));
    const Index x = 1 + 4 * (1 + 4 * 1);  // the interior vertex (1/3, 1/3, 1/3)
    EXPECT_EQ(mesh.point(x)[2], 1.0 / 3.0);
    mesh.set_point(x, Vector_3(1.0 / 3.0, 1.0 / 3.0, 0.03));  // down its edge to the floor: its star stays positive
    EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
    Boundary_layer_options opt;
    opt.body = {z_min};
    opt.law = {Boundary_layer_law::Kind::geometric, 0.01, 1.5, 3};  // tops 0.01, 0.025, 0.0475
    opt.pushes_per_layer = 0;
    opt.remesh_above = remesh;
    return generate_boundary_layers(mesh, opt);
  };
  Tet_mesh_3 stopped, full;
  const Boundary_layer_report r0 = run(false, stopped);
  EXPECT_FALSE(r0.stops.empty());
  for (const auto& s : r0.stops) EXPECT_EQ(s.layer, 3);
  EXPECT_EQ(r0.tets_absorbed_above + r0.moved_off_plane_above + r0.edges_removed_above + r0.collapses_above, 0u);
  const Boundary_layer_report r = run(true, full);
  EXPECT_EQ(r.columns, 16u);
  EXPECT_TRUE(r.stops.empty()) << r.stops.front().reason;
  EXPECT_EQ(r.layers_complete, 3);
  EXPECT_GE(r.tets_absorbed_above + r.moved_off_plane_above + r.edges_removed_above + r.collapses_above, 1u);
  EXPECT_TRUE(valid_by_oracle(full.to_mesh_data()));
  EXPECT_TRUE(consistent(full));
  const Boundary_layer_measures m = measure_boundary_layers(full, r, {Boundary_layer_law::Kind::geometric, 0.01, 1.5, 3});
  EXPECT_EQ(m.columns_measured, 16u);
  EXPECT_LT(m.worst_height_error, 1e-9);
}

// The NACA wing in a box (sharp trailing edge, flat caps that are body too):
// the columns at the trailing edge and at the caps' rims go along the
// angle-weighted mean of the body normals there (the wedge's bisector), so
// the prisms on both sides stay positive; ≥ 99 % of the columns are full,
// the few that stop say why, every tet is positive by exact predicates and
// the full columns' heights are h0 q^k.
TEST(BoundaryLayers, WingTrailingEdgeAndCapRimsGetFullColumns) {
  Tet_mesh_3 mesh(io::read_mesh(std::string(AR3_DATA_DIR) + "/naca-wing-in-box.mesh"));
  Boundary_layer_options opt;
  opt.body = {7};
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-4, 1.2, 4};
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_EQ(r.columns, 865u);
  EXPECT_GE(double(r.columns - r.stops.size()), 0.99 * double(r.columns));
  for (const auto& s : r.stops) {
    EXPECT_GT(s.layer, 1);  // none at the first layer (the trailing edge's stopped there before)
    EXPECT_FALSE(s.reason.empty());
  }
  const Validity_report v = check_validity(mesh.to_mesh_data());
  EXPECT_TRUE(v.valid()) << v.summary();
  const Boundary_layer_measures m = measure_boundary_layers(mesh, r, opt.law);
  EXPECT_EQ(m.columns_measured, r.columns - r.stops.size());
  EXPECT_LT(m.worst_height_error, 1e-9);
  // A fan is not made: the trailing edge's columns are one bisector each, the
  // prisms there sheared (skew near 90 degrees) but positive.
  EXPECT_GT(m.prisms, 0u);
  EXPECT_GT(m.prism_skew_max_degrees, 45.0);
}

// The wing's ten layers at h0 = 1e-4: every one of the 865 columns is full
// (850 with the swaps in M_bl after every layer: their flat tets across the
// front stopped 15 columns at layers 4-8), valid by exact predicates.
TEST(BoundaryLayers, WingTenLayersEveryColumnFull) {
  Tet_mesh_3 mesh(io::read_mesh(std::string(AR3_DATA_DIR) + "/naca-wing-in-box.mesh"));
  Boundary_layer_options opt;
  opt.body = {7};
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-4, 1.2, 10};
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_EQ(r.columns, 865u);
  EXPECT_TRUE(r.stops.empty()) << r.stops.size() << " stopped, first: " << r.stops.front().reason;
  EXPECT_EQ(r.layers_complete, 10);
  const Validity_report v = check_validity(mesh.to_mesh_data());
  EXPECT_TRUE(v.valid()) << v.summary();
  const Boundary_layer_measures m = measure_boundary_layers(mesh, r, opt.law);
  EXPECT_EQ(m.columns_measured, 865u);
  EXPECT_LT(m.worst_height_error, 1e-9);
  EXPECT_EQ(m.largest_step_layers, 0);
}

// With the L2-projected grad phi at ridges instead, columns at the trailing
// edge stop at the first layer (the test above is not passing by chance).
TEST(BoundaryLayers, WingWithGradPhiAtRidgesStopsAtTheTrailingEdge) {
  Tet_mesh_3 mesh(io::read_mesh(std::string(AR3_DATA_DIR) + "/naca-wing-in-box.mesh"));
  Boundary_layer_options opt;
  opt.body = {7};
  opt.ridge_pseudo_normal = false;
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-4, 1.2, 1};
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  std::size_t at_trailing_edge = 0;
  for (const auto& s : r.stops) at_trailing_edge += s.point[0] > 0.99 && s.layer == 1;
  EXPECT_GT(at_trailing_edge, 10u);  // 17 of the 37 at the trailing edge
}

// Layers marked in the file (vertex references), recognized when read back,
// and kept through an adaptation above them: every layer tet comes out with
// the same points, the mesh above is adapted (its tets change), the result
// is valid, and a second cycle keeps them again.
TEST(BoundaryLayers, LayersKeptThroughAFollowingAdaptation) {
  Tet_mesh_3 layered = sphere_in_box();
  Boundary_layer_options opt;
  opt.body = {7};
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-3, 1.2, 3};
  const Boundary_layer_report r = generate_boundary_layers(layered, opt);
  ASSERT_EQ(r.layers_complete, 3);
  const Mesh_data written = mark_boundary_layers(layered, r);
  Tet_mesh_3 mesh(written);  // as read back
  const std::size_t layer_tets = count_boundary_layer_tets(mesh);
  EXPECT_EQ(layer_tets, r.prism_tets[0] + r.prism_tets[1] + r.prism_tets[2]);
  auto layer_tet_points = [](const Tet_mesh_3& m) {
    std::set<std::array<std::array<double, 3>, 4>> s;
    for (Index t = 0; t < m.tet_capacity(); ++t) {
      if (!m.is_tet_alive(t) || !is_boundary_layer_tet(m, t)) continue;
      std::array<std::array<double, 3>, 4> p;
      for (int i = 0; i < 4; ++i) {
        const Vector_3 x = m.point(m.tet_vertices(t)[i]);
        p[i] = {x[0], x[1], x[2]};
      }
      std::sort(p.begin(), p.end());
      s.insert(p);
    }
    return s;
  };
  const auto before = layer_tet_points(mesh);
  ASSERT_EQ(before.size(), layer_tets);
  const std::size_t tets_before = mesh.number_of_tets();
  const Analytic_metric_field coarse([](const Vector_3&) { return Metric_3::isotropic(0.3); });
  Adapt_parameters p;
  p.max_passes = 3;
  for (int cycle = 1; cycle <= 2; ++cycle) {
    Frozen_layers_report fr;
    adapt_above_boundary_layers(mesh, coarse, p, &fr);
    EXPECT_EQ(fr.layer_tets, layer_tets);
    EXPECT_GT(fr.interface_faces, 0u);
    EXPECT_EQ(layer_tet_points(mesh), before) << "cycle " << cycle;
    const Validity_report v = check_validity(mesh.to_mesh_data());
    EXPECT_TRUE(v.valid()) << v.summary();
  }
  EXPECT_NE(mesh.number_of_tets(), tets_before);  // the mesh above was adapted
}

namespace boundary_layers_prisms_test {
std::set<std::array<std::array<double, 3>, 4>> tets_by_points(const Mesh_data& m) {
  std::set<std::array<std::array<double, 3>, 4>> s;
  for (const auto& t : m.tetrahedra) {
    std::array<std::array<double, 3>, 4> p = {m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]};
    std::sort(p.begin(), p.end());
    s.insert(p);
  }
  return s;
}
std::set<std::array<std::array<double, 3>, 6>> prisms_by_points(const Mesh_data& m) {
  std::set<std::array<std::array<double, 3>, 6>> s;
  for (const auto& q : m.prisms) {
    std::array<std::array<double, 3>, 6> p;
    for (int i = 0; i < 6; ++i) p[i] = m.points[q[i]];
    std::sort(p.begin(), p.end());
    s.insert(p);
  }
  return s;
}
}  // namespace boundary_layers_prisms_test
class Layer_prism_files : public ar3_test::Temp_dir_test {};

// The layers written as prisms (Medit Prisms, Gmsh wedges, VTU wedges):
// each layer of a floor triangle's three columns is one prism (18 per layer
// on the grid cube's floor), the tets above stay tets; read back, the
// prisms are cut into the very tets the layers were made of (the same cut
// rule) and recognized as layer tets, through every format (Gmsh keeps no
// vertex reference: the levels come from the prism stacks).
TEST_F(Layer_prism_files, LayersWrittenAsPrismsAndReadBackAsTheSameTets) {
  using namespace ar3_test;
  using namespace boundary_layers_prisms_test;
  Grid_options o;
  o.n = 3;
  o.ridge_refs = true;
  Tet_mesh_3 mesh(make_grid(o));
  Boundary_layer_options opt;
  opt.body = {z_min};
  opt.law = {Boundary_layer_law::Kind::geometric, 0.01, 1.5, 3};
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  ASSERT_TRUE(r.stops.empty());
  const Mesh_data layered = mark_boundary_layers(mesh, r);
  Mesh_data hybrid = layered;
  EXPECT_EQ(io::recombine_layer_prisms(hybrid), 3u * 18u);
  EXPECT_EQ(hybrid.tetrahedra.size(), layered.tetrahedra.size() - 3u * 18u * 3u);
  io::Write_options w;
  w.prisms = true;
  for (const std::string name : {"l.mesh", "l.msh", "l.vtu"}) {
    io::write_mesh(path(name), layered, w);
    const Mesh_data back = io::read_mesh(path(name));
    EXPECT_EQ(tets_by_points(back), tets_by_points(layered)) << name;
    const Tet_mesh_3 read(back);
    EXPECT_EQ(count_boundary_layer_tets(read), 3u * 18u * 3u) << name;
    // And written as prisms again: every prism comes back.
    Mesh_data again = read.to_mesh_data();
    EXPECT_EQ(io::recombine_layer_prisms(again), 3u * 18u) << name;
    EXPECT_EQ(prisms_by_points(again), prisms_by_points(hybrid)) << name;
  }
}

// A hybrid file through `ar3 adapt`'s route: the prisms read as tets, the
// layers frozen during the adaptation above them, and written as prisms
// again: every prism is kept, with its points.
TEST_F(Layer_prism_files, HybridMeshKeepsItsPrismsThroughAnAdaptation) {
  using namespace boundary_layers_prisms_test;
  Tet_mesh_3 layered = sphere_in_box();
  Boundary_layer_options opt;
  opt.body = {7};
  opt.law = {Boundary_layer_law::Kind::geometric, 1e-3, 1.2, 3};
  const Boundary_layer_report r = generate_boundary_layers(layered, opt);
  ASSERT_EQ(r.layers_complete, 3);
  const std::size_t prisms = (r.prism_tets[0] + r.prism_tets[1] + r.prism_tets[2]) / 3;
  io::Write_options w;
  w.prisms = true;
  io::write_mesh(path("hybrid.meshb"), mark_boundary_layers(layered, r), w);
  const Mesh_data file = io::read_medit_mesh(path("hybrid.meshb"));
  ASSERT_EQ(file.prisms.size(), prisms);
  Tet_mesh_3 mesh(io::read_mesh(path("hybrid.meshb")));
  const std::size_t tets_before = mesh.number_of_tets();
  const Analytic_metric_field coarse([](const Vector_3&) { return Metric_3::isotropic(0.3); });
  Adapt_parameters p;
  p.max_passes = 2;
  Frozen_layers_report fr;
  adapt_above_boundary_layers(mesh, coarse, p, &fr);
  EXPECT_EQ(fr.layer_tets, 3 * prisms);
  EXPECT_NE(mesh.number_of_tets(), tets_before);
  io::write_mesh(path("adapted.mesh"), mesh.to_mesh_data(), w);
  const Mesh_data adapted = io::read_medit_mesh(path("adapted.mesh"));
  EXPECT_EQ(prisms_by_points(adapted), prisms_by_points(file));
  const Validity_report v = check_validity(io::read_mesh(path("adapted.mesh")));
  EXPECT_TRUE(v.valid()) << v.summary();
}

// The layer run's JSON record (boundary_layers/layer_measures.h, through
// nlohmann-json): valid JSON whatever the input's name and the stop reasons
// hold (quotes, backslashes), the keys in the order benchmark/boundary_layers.sh
// and ar3's report know, a NaN measure written as null.
TEST(BoundaryLayers, JsonRecordKeysEscapesAndNulls) {
  Boundary_layer_report r;
  r.layers_requested = 10;
  r.layers_complete = 9;
  r.columns = 5;
  r.stops.push_back({.layer = 10, .reason = "column \"7\" would invert a tet"});
  r.stops.push_back({.layer = 3, .reason = "odd \\ reason"});
  Boundary_layer_measures m;
  m.worst_height_error = std::numeric_limits<double>::quiet_NaN();
  Wall_column_measures w;
  w.full_columns = 159;
  Boundary_layer_law law;
  law.h0 = 1e-3;
  const std::string text = boundary_layer_json("dir \"a\"\\in.mesh", r, m, w, law, true);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const auto j = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(j["input"], "dir \"a\"\\in.mesh");
  EXPECT_EQ(j.begin().key(), "input");
  EXPECT_EQ((++j.begin()).key(), "h0");
  EXPECT_EQ(j["h0"].get<double>(), 1e-3);
  EXPECT_EQ(j["layers_complete"], 9);
  EXPECT_EQ(j["stops"], 2);
  EXPECT_EQ(j["full_columns"], 3);
  EXPECT_TRUE(j["worst_height_error"].is_null()) << text;
  EXPECT_EQ(j["stop_reasons"]["a tet of the mesh above would invert, layer 10"], 1) << text;
  EXPECT_EQ(j["stop_reasons"]["odd \\ reason, layer 3"], 1) << text;
  EXPECT_EQ(j["wall_columns"]["full_columns"], 159);
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(std::prev(j.end()).key(), "valid");
  EXPECT_EQ(nlohmann::ordered_json::parse(wall_column_json(w)), j["wall_columns"]);
}

namespace {
// The faces of `tets` (labels) that are on one tet only, sorted; fails if a
// face is on more than two.
std::set<std::array<int, 3>> fan_cells_boundary(const std::vector<std::array<int, 4>>& tets) {
  std::map<std::array<int, 3>, int> count;
  for (const auto& t : tets)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> k;
      int m = 0;
      for (int j = 0; j < 4; ++j)
        if (j != f) k[m++] = t[j];
      std::sort(k.begin(), k.end());
      ++count[k];
    }
  std::set<std::array<int, 3>> once;
  for (const auto& [k, c] : count) {
    EXPECT_LE(c, 2) << k[0] << " " << k[1] << " " << k[2];
    if (c == 1) once.insert(k);
  }
  return once;
}
std::array<int, 3> sorted3(int a, int b, int c) {
  std::array<int, 3> k = {a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}
// The faces a strip's first-layer cells must have on their boundary: the
// strip's top triangles, the fan faces (u, u'_i, u'_i+1) and (v, v'_j,
// v'_j+1), and the halves of the two outer quads by their diagonals.
std::set<std::array<int, 3>> fan_cells_expected_boundary(const std::vector<Fan_triangle>& strip, int mu, int mv,
                                                         bool first_from_u, bool last_from_u) {
  auto U = [&](int i) { return 2 + i; };
  auto V = [&](int j) { return 3 + mu + j; };
  std::set<std::array<int, 3>> b;
  for (const auto& t : strip) {
    if (t.two_at_u) b.insert(sorted3(V(t.j), U(t.i), U(t.i + 1))), b.insert(sorted3(0, U(t.i), U(t.i + 1)));
    else b.insert(sorted3(V(t.j), U(t.i), V(t.j + 1))), b.insert(sorted3(1, V(t.j), V(t.j + 1)));
  }
  auto quad = [&](int i, int j, bool from_u) {
    if (from_u) b.insert(sorted3(0, 1, V(j))), b.insert(sorted3(0, V(j), U(i)));
    else b.insert(sorted3(0, 1, U(i))), b.insert(sorted3(1, V(j), U(i)));
  };
  quad(0, 0, first_from_u);
  quad(mu, mv, last_from_u);
  return b;
}
}  // namespace

namespace {
// A fan strip along a straight convex ridge: u = origin, v = (0, 1, 0),
// side A the plane z = 0 towards -x, the fans turning from +z towards +x,
// u's by theta_u in mu steps, v's by theta_v in mv steps (mv = 0: v's one
// column at theta_v / 2), the points u'_i = u + h n_i, v'_j = v + h n_j.
// Returns the strip (outer diagonals free) and checks it: every tet
// positive by exact predicates, and the cells tile the strip (every face
// on at most two tets, those on one exactly the top, fan and outer-quad
// faces).
std::optional<Fan_strip> checked_fan_strip(int mu, int mv, double theta_u, double theta_v) {
  const double h = 1e-3, deg = std::numbers::pi / 180.0;
  std::vector<Vector_3> pt = {Vector_3(0, 0, 0), Vector_3(0, 1, 0)};
  for (int i = 0; i <= mu; ++i) {
    const double a = theta_u * deg * i / mu;
    pt.push_back(pt[0] + h * Vector_3(std::sin(a), 0, std::cos(a)));
  }
  for (int j = 0; j <= mv; ++j) {
    const double a = theta_v * deg * (mv ? double(j) / mv : 0.5);
    pt.push_back(pt[1] + h * Vector_3(std::sin(a), 0, std::cos(a)));
  }
  auto positive = [&](const std::array<int, 4>& t) { return orientation(pt[t[0]], pt[t[1]], pt[t[2]], pt[t[3]]) == CGAL::POSITIVE; };
  auto strip = fan_layer1_strip(mu, mv, std::nullopt, std::nullopt, positive);
  if (!strip) return strip;
  EXPECT_EQ(strip->triangles.size(), std::size_t(mu + mv));
  EXPECT_EQ(strip->tets.size(), 2 * strip->triangles.size());
  for (const auto& t : strip->tets) EXPECT_TRUE(positive(t));
  EXPECT_EQ(fan_cells_boundary(strip->tets),
            fan_cells_expected_boundary(strip->triangles, mu, mv, strip->first_from_u, strip->last_from_u));
  return strip;
}
}  // namespace

// The first layer's cells of a fan strip along a straight convex ridge
// with planar sides (a 150-degree wedge; checked_fan_strip): with two fans
// of the same angle (parallel end slots: the strip's last quad planar) no
// strip has every cell positive, for any path and diagonals; with v's fan
// 1 degree short of side B (ridge_fan's short_of_b_degrees), for fans of
// 2-6 steps each, one has, and its cells tile the strip; so has a fan next
// to a single column (v without a fan).
TEST(BoundaryLayers, FanStripFirstLayerCellsArePositiveAndTile) {
  for (int mu = 2; mu <= 6; ++mu) {  // a fan has 2 steps or more (its angle is above its step)
    SCOPED_TRACE("mu " + std::to_string(mu));
    EXPECT_TRUE(checked_fan_strip(mu, 0, 150.0, 150.0));
    for (int mv = 2; mv <= 6; ++mv) {
      SCOPED_TRACE("mv " + std::to_string(mv));
      EXPECT_FALSE(checked_fan_strip(mu, mv, 150.0, 150.0));
      EXPECT_TRUE(checked_fan_strip(mu, mv, 150.0, 149.0));
      EXPECT_TRUE(checked_fan_strip(mu, mv, 149.0, 150.0));
    }
  }
  // A cell with two corners at u and both quads cut from u cannot be cut.
  EXPECT_FALSE(fan_cell_tets({true, 0, 0}, 2, true, true));
  EXPECT_FALSE(fan_cell_tets({false, 0, 0}, 2, false, false));
  EXPECT_TRUE(fan_cell_tets({true, 0, 0}, 2, true, false));
}

// Fans on the NACA wing (fan angle 30 degrees): the roots are the trailing
// edge's vertices off its two ends (the sides' normals 164 degrees apart),
// the caps' rims (about 90 degrees) and the leading edge (the coarse
// facets meet there at 90-99 degrees), none elsewhere; each fan
// goes from one side's normal to the other's by steps of at most 30
// degrees, in the plane normal to its axis, and every point P + h n_i has P
// as its nearest body point within 1 % of h (a convex ridge: the layers'
// heights are kept; not exactly, as each side's mean normal is off some of
// its facets' normal cones). Along each trailing-edge edge between two
// roots, a strip's first layer's cells at h0 = 1e-4 are positive by exact
// predicates and tile it, with all fans as they are and with every other
// root's fan 1 degree short of side B.
TEST(BoundaryLayers, FanAtTheWingsTrailingEdgeAndCapRims) {
  const Tet_mesh_3 mesh(io::read_mesh(std::string(AR3_DATA_DIR) + "/naca-wing-in-box.mesh"));
  const std::vector<int> ids = {7};
  const Body_surface body(mesh, ids);
  const auto around = boundary_layer_detail::body_triangles_around(body, mesh.vertex_capacity());
  const double step = 30.0, deg = std::numbers::pi / 180.0, h = 1e-4;
  std::map<Index, Ridge_fan> fans;
  std::size_t at_trailing_edge = 0, at_leading_edge = 0, on_rims = 0;
  for (Index p : body.vertices()) {
    auto fan = ridge_fan(body, around[p], p, step);
    if (!fan) continue;
    const Vector_3 P = body.point(p);
    const bool te = P[0] > 0.999, le = P[0] < 1e-9, rim = std::min(std::abs(P[2]), std::abs(P[2] - 1.0)) < 1e-9;
    EXPECT_TRUE(te || le || rim) << "a fan at " << P.transpose();
    at_trailing_edge += te && !rim;
    at_leading_edge += le && !rim;
    on_rims += rim;
    const std::size_t m = fan->normals.size() - 1;
    EXPECT_EQ(m, std::size_t(std::ceil(fan->angle / (step * deg))));
    EXPECT_GT(fan->angle, (te && !rim ? 150.0 : 60.0) * deg);
    EXPECT_NEAR(fan->normals.front().dot(fan->normals.back()), std::cos(fan->angle), 1e-9);
    EXPECT_NEAR(std::acos(std::clamp(fan->normals.front().dot(fan->normals.back()), -1.0, 1.0)), fan->angle, 1e-9);
    double largest_step = 0.0;
    for (std::size_t i = 0; i < m; ++i)
      largest_step = std::max(largest_step, std::acos(std::clamp(fan->normals[i].dot(fan->normals[i + 1]), -1.0, 1.0)));
    EXPECT_LE(largest_step, step * deg + 1e-12);
    for (const Vector_3& n : fan->normals) {
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      EXPECT_NEAR(n.dot(fan->axis), 0.0, 1e-9);
      EXPECT_NEAR(body.closest(P + h * n).distance, h, 0.01 * h);  // the collision test allows 0.2 h
    }
    fans.emplace(p, std::move(*fan));
  }
  EXPECT_EQ(at_trailing_edge, 18u);  // its 20 vertices but the two corners with the caps
  EXPECT_GE(on_rims, 60u);
  auto check_strips = [&](const std::map<Index, Ridge_fan>& fans, std::size_t& strips, std::size_t& with_lexicographic_ends) {
  for (const auto& [p, fp] : fans)
    for (int r = 0; r < 2; ++r) {
    const Index q = fp.ridge[std::size_t(r)];
    const auto it = fans.find(q);
    if (it == fans.end() || p > q || body.point(p)[0] < 0.999 || body.point(q)[0] < 0.999) continue;
    // The strip's u -> v as in its side A triangle: p's first side A triangle has p -> ridge[0], its last ridge[1] -> p.
    const Index u = r == 0 ? p : q, v = r == 0 ? q : p, shared = r == 0 ? fp.side_a.front() : fp.side_a.back();
    const Ridge_fan &fu = fans.at(u), &fv = fans.at(v);
    auto on_b = [&](const Ridge_fan& f) { return std::find(f.side_b.begin(), f.side_b.end(), shared) != f.side_b.end(); };
    const bool u_reversed = on_b(fu), v_reversed = on_b(fv);
    const int mu = int(fu.normals.size()) - 1, mv = int(fv.normals.size()) - 1;
    std::vector<Vector_3> pt = {body.point(u), body.point(v)};
    for (int i = 0; i <= mu; ++i) pt.push_back(pt[0] + h * fu.normals[std::size_t(u_reversed ? mu - i : i)]);
    for (int j = 0; j <= mv; ++j) pt.push_back(pt[1] + h * fv.normals[std::size_t(v_reversed ? mv - j : j)]);
    auto lex = [&](int a, int b) { return std::lexicographical_compare(pt[a].data(), pt[a].data() + 3, pt[b].data(), pt[b].data() + 3); };
    auto from_u = [&](int i, int j) {
      const int qd[4] = {0, 1, 3 + mu + j, 2 + i};
      int m = qd[0];
      for (int x : qd)
        if (lex(x, m)) m = x;
      return m == 0 || m == 3 + mu + j;
    };
    auto positive = [&](const std::array<int, 4>& t) {
      return orientation(pt[t[0]], pt[t[1]], pt[t[2]], pt[t[3]]) == CGAL::POSITIVE;
    };
    const auto strip = fan_layer1_strip(mu, mv, std::nullopt, std::nullopt, positive);
    if (!strip) {
      ADD_FAILURE() << "no strip from " << pt[0].transpose() << " to " << pt[1].transpose();
      continue;
    }
    const bool first = strip->first_from_u, last = strip->last_from_u;
    with_lexicographic_ends += bool(fan_layer1_strip(mu, mv, from_u(0, 0), from_u(mu, mv), positive));
    EXPECT_EQ(strip->triangles.size(), std::size_t(mu + mv));
    for (const auto& t : strip->tets) EXPECT_TRUE(positive(t));
    EXPECT_EQ(fan_cells_boundary(strip->tets), fan_cells_expected_boundary(strip->triangles, mu, mv, first, last));
    ++strips;
    }
  };
  std::size_t strips = 0, with_lexicographic_ends = 0, short_strips = 0, short_lexicographic = 0;
  check_strips(fans, strips, with_lexicographic_ends);
  // Every other trailing-edge root (along z) 1 degree short of side B: the strips as well.
  std::vector<std::pair<double, Index>> along;
  for (const auto& [p, f] : fans)
    if (body.point(p)[0] > 0.999) along.push_back({body.point(p)[2], p});
  std::sort(along.begin(), along.end());
  std::map<Index, Ridge_fan> staggered;
  for (std::size_t k = 0; k < along.size(); ++k)
    staggered.emplace(along[k].second, *ridge_fan(body, around[along[k].second], along[k].second, step, k % 2 ? 1.0 : 0.0));
  check_strips(staggered, short_strips, short_lexicographic);
  EXPECT_EQ(short_strips, 17u);
  EXPECT_EQ(strips, 17u);
  std::cout << "fans: " << at_trailing_edge << " at the trailing edge, " << at_leading_edge << " at the leading edge, " << on_rims << " on the caps' rims; " << strips
            << " trailing-edge strips checked, " << with_lexicographic_ends
            << " of them also with the prisms' outer diagonals; staggered: " << short_strips << ", " << short_lexicographic
            << "\n";
}

namespace {
// The unit cube (4 x 4 x 4 grid cubes, 6 tets each) without the block x <
// 0.5, z < 0.5: the block's faces x = 0.5 and z = 0.5 are the body (patch
// 7), their common edge along y a convex ridge of 90 degrees, planar sides.
Tet_mesh_3 cube_without_a_block() {
  ar3_test::Grid_options o;
  o.n = 4;
  const Mesh_data grid = ar3_test::make_grid(o);
  Mesh_data m;
  std::vector<Index> renumber(grid.points.size(), invalid_index);
  std::map<std::array<Index, 3>, int> face_count;
  auto key = [](Index a, Index b, Index c) {
    std::array<Index, 3> k = {a, b, c};
    std::sort(k.begin(), k.end());
    return k;
  };
  for (std::size_t t = 0; t < grid.tetrahedra.size(); ++t) {
    const auto& tv = grid.tetrahedra[t];
    double x = 0.0, z = 0.0;
    for (Index v : tv) x += grid.points[v][0] / 4, z += grid.points[v][2] / 4;
    if (x < 0.5 && z < 0.5) continue;
    std::array<Index, 4> nt;
    for (int j = 0; j < 4; ++j) {
      if (renumber[tv[j]] == invalid_index) renumber[tv[j]] = Index(m.points.size()), m.points.push_back(grid.points[tv[j]]);
      nt[j] = renumber[tv[j]];
    }
    m.tetrahedra.push_back(nt);
    m.tetrahedron_refs.push_back(1);
    for (int f = 0; f < 4; ++f) {
      const auto& l = tet_face_vertices[f];
      ++face_count[key(nt[l[0]], nt[l[1]], nt[l[2]])];
    }
  }
  m.point_refs.assign(m.points.size(), 0);
  std::set<std::array<Index, 3>> walls;
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const auto& tr = grid.triangles[k];
    if (renumber[tr[0]] == invalid_index || renumber[tr[1]] == invalid_index || renumber[tr[2]] == invalid_index) continue;
    const auto fk = key(renumber[tr[0]], renumber[tr[1]], renumber[tr[2]]);
    if (face_count.count(fk) == 0) continue;  // a face of the removed block only
    walls.insert(fk);
    m.triangles.push_back({renumber[tr[0]], renumber[tr[1]], renumber[tr[2]]});
    m.triangle_refs.push_back(grid.triangle_refs[k]);
  }
  for (const auto& [fk, count] : face_count)
    if (count == 1 && !walls.count(fk)) m.triangles.push_back(fk), m.triangle_refs.push_back(7);
  return Tet_mesh_3(m);
}
}  // namespace

// A box's convex edge (cube_without_a_block, fan angle 30 degrees): its
// three vertices off the walls are the only fan roots, each of 3 steps of
// 30 degrees from +x to +z, every P + h n_i exactly h from the body. The
// fans are parallel (planar sides), so no strip between two of them has
// every first-layer cell positive; with the middle root's fan 1 degree
// short of side B both strips have, positive by exact predicates and
// tiling. The mesh itself is valid by the library's check.
TEST(BoundaryLayers, FanAtABoxsConvexEdge) {
  const Tet_mesh_3 mesh = cube_without_a_block();
  const Validity_report v = check_validity(mesh.to_mesh_data());
  ASSERT_TRUE(v.valid()) << v.summary();
  const std::vector<int> ids = {7};
  const Body_surface body(mesh, ids);
  const auto around = boundary_layer_detail::body_triangles_around(body, mesh.vertex_capacity());
  const double h = 1e-3;
  std::vector<std::pair<double, Index>> roots;  // along y
  for (Index p : body.vertices()) {
    const auto fan = ridge_fan(body, around[p], p, 30.0);
    if (!fan) continue;
    const Vector_3 P = body.point(p);
    EXPECT_NEAR(P[0], 0.5, 1e-15);
    EXPECT_NEAR(P[2], 0.5, 1e-15);
    EXPECT_NEAR(fan->angle, std::numbers::pi / 2, 1e-12);
    ASSERT_EQ(fan->normals.size(), 4u);
    for (std::size_t i = 0; i + 1 < fan->normals.size(); ++i)
      EXPECT_NEAR(fan->normals[i].dot(fan->normals[i + 1]), std::cos(std::numbers::pi / 6), 1e-12);
    for (const Vector_3& n : fan->normals) EXPECT_NEAR(body.closest(P + h * n).distance, h, 1e-12);
    roots.push_back({P[1], p});
  }
  std::sort(roots.begin(), roots.end());
  ASSERT_EQ(roots.size(), 3u);
  // The strip between roots k and k + 1 (u -> v as in the side A triangle on their edge).
  // Checks the cells of a strip found (positive, tiling); returns whether one is.
  auto strip_between = [&](const Ridge_fan& f0, const Ridge_fan& f1) {
    const bool forward = f0.ridge[0] == f1.root;
    EXPECT_TRUE(forward || f0.ridge[1] == f1.root);
    const Index shared = forward ? f0.side_a.front() : f0.side_a.back();
    const Ridge_fan &fu = forward ? f0 : f1, &fv = forward ? f1 : f0;
    auto on_b = [&](const Ridge_fan& f) { return std::find(f.side_b.begin(), f.side_b.end(), shared) != f.side_b.end(); };
    const int mu = int(fu.normals.size()) - 1, mv = int(fv.normals.size()) - 1;
    std::vector<Vector_3> pt = {body.point(fu.root), body.point(fv.root)};
    for (int i = 0; i <= mu; ++i) pt.push_back(pt[0] + h * fu.normals[std::size_t(on_b(fu) ? mu - i : i)]);
    for (int j = 0; j <= mv; ++j) pt.push_back(pt[1] + h * fv.normals[std::size_t(on_b(fv) ? mv - j : j)]);
    auto positive = [&](const std::array<int, 4>& t) { return orientation(pt[t[0]], pt[t[1]], pt[t[2]], pt[t[3]]) == CGAL::POSITIVE; };
    const auto strip = fan_layer1_strip(mu, mv, std::nullopt, std::nullopt, positive);
    if (!strip) return false;
    EXPECT_EQ(strip->triangles.size(), 6u);
    for (const auto& t : strip->tets) EXPECT_TRUE(positive(t));
    EXPECT_EQ(fan_cells_boundary(strip->tets),
              fan_cells_expected_boundary(strip->triangles, mu, mv, strip->first_from_u, strip->last_from_u));
    return true;
  };
  std::vector<Ridge_fan> plain, staggered;
  for (std::size_t k = 0; k < 3; ++k) {
    const Index p = roots[k].second;
    plain.push_back(*ridge_fan(body, around[p], p, 30.0));
    staggered.push_back(*ridge_fan(body, around[p], p, 30.0, k == 1 ? 1.0 : 0.0));
  }
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_FALSE(strip_between(plain[k], plain[k + 1])) << "strip " << k;
    EXPECT_TRUE(strip_between(staggered[k], staggered[k + 1])) << "strip " << k;
  }
}
