// Tests of boundary_layers.h: 10 layers on the sphere in a box (valid, the
// input kept away from the layers, heights h0 q^k, columns along ∇Φ), the
// stops (collision with the mesh above, medial axis) and bad input.
#include <Anisotropic_remeshing_3/boundary_layers.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <gtest/gtest.h>

#include <set>
#include <string>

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

TEST(BoundaryLayers, TenLayersOnTheSphere) {
  Tet_mesh_3 mesh = sphere_in_box();
  Boundary_layer_options opt;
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
  EXPECT_GE(m.column_edges_aligned, std::size_t(0.95 * 1590));
}

// Layers thicker than the room above the body: the columns stop where the
// layer would reach the next vertex up, and the report says where.
TEST(BoundaryLayers, StopsWhereLayersWouldCollide) {
  Tet_mesh_3 mesh = sphere_in_box();
  Boundary_layer_options opt;
  opt.body = {7};
  opt.law = {Boundary_layer_law::Kind::geometric, 0.05, 1.5, 6};  // y_6 = 0.83: beyond the box
  const Boundary_layer_report r = generate_boundary_layers(mesh, opt);
  EXPECT_LT(r.layers_complete, 6);
  ASSERT_FALSE(r.stops.empty());
  for (const auto& s : r.stops) {
    EXPECT_GE(s.layer, 1);
    EXPECT_TRUE(s.reason.find("collide") != std::string::npos || s.reason.find("no edge") != std::string::npos)
        << s.reason;
  }
  EXPECT_TRUE(check_validity(mesh.to_mesh_data()).valid());
}

// Two opposite box faces as the body: the medial plane x = 0 is where the
// layers from both sides would meet; 10 layers of 0.1 cannot fit.
TEST(BoundaryLayers, OppositeWallsStopBeforeTheMedialPlane) {
  Tet_mesh_3 mesh = sphere_in_box();
  Boundary_layer_options opt;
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
