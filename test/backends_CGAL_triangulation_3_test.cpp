// Tests of backends/CGAL_triangulation_3.h, the CGAL backend: a
// Remeshing_triangulation_3 built from the UGAWG cube, from a grid of two
// subdomains, and with cells of index 0 inside its convex hull (an L-shaped
// domain), adapted in place by the same templates as Tet_mesh_3. After each
// adaptation the triangulation itself is checked (Triangulation_3::is_valid,
// exact orientation of every finite cell, the index-0 cells included), and so
// is its domain, read back from the triangulation alone (validity oracle,
// patches, planes, volumes, subdomain indices, surface patch indices).
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/backends/CGAL_triangulation_3.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace {

using namespace ar3_test;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Tr = CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K>;
using Mesh = Triangulation_3_mesh<Tr>;

static_assert(Remeshable_mesh_3<Mesh>);
// The three optional refinements the operators ask for by name (concepts.h):
// the adapter models all three (its cells outside the domain follow every
// change of the boundary), Tet_mesh_3 none.
static_assert(Cavity_vetoing_mesh_3<Mesh>);
static_assert(Cavity_observing_mesh_3<Mesh>);
static_assert(Move_vetoing_mesh_3<Mesh>);
static_assert(!Cavity_vetoing_mesh_3<Tet_mesh_3> && !Cavity_observing_mesh_3<Tet_mesh_3> && !Move_vetoing_mesh_3<Tet_mesh_3>);

// Mesh_3's types: a regular triangulation of weighted points, surface patch
// indices that are pairs of subdomain indices.
using Mesh_domain = CGAL::Labeled_mesh_domain_3<K>;
using C3t3_triangulation = CGAL::Mesh_triangulation_3<Mesh_domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<C3t3_triangulation>;
static_assert(Remeshable_mesh_3<Mesh_complex_3_mesh<C3t3>>);
static_assert(Cavity_vetoing_mesh_3<Mesh_complex_3_mesh<C3t3>> && Cavity_observing_mesh_3<Mesh_complex_3_mesh<C3t3>> &&
              Move_vetoing_mesh_3<Mesh_complex_3_mesh<C3t3>>);

const std::string backend_cube_linear = std::string(AR3_DATA_DIR) + "/cube-linear-00.mesh";

#if defined(__OPTIMIZE__) && !defined(AR3_TEST_SANITIZED)  // the sanitizer pass (-O1) runs the small size
const Adapt_parameters cube_parameters{.max_passes = 8};
constexpr bool backend_full_cycle = true;
#else
const Adapt_parameters cube_parameters{.max_passes = 3, .optimization_passes = 1};
constexpr bool backend_full_cycle = false;
#endif

template <class T>
::testing::AssertionResult valid_triangulation(const T& tr) {
  std::string why;
  if (is_valid_triangulation(tr, &why)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << why;
}

/// Every facet between different indices carries a surface patch index on
/// both sides, and no other facet of a domain cell does.
::testing::AssertionResult patch_indices_consistent(const Tr& tr) {
  std::size_t boundary = 0;
  for (auto c = tr.all_cells_begin(); c != tr.all_cells_end(); ++c)
    for (int i = 0; i < 4; ++i) {
      const auto n = c->neighbor(i);
      const int sc = c->subdomain_index(), sn = n->subdomain_index();
      const int pc = c->surface_patch_index(i), pn = n->surface_patch_index(n->index(c));
      if (sc != sn) {
        ++boundary;
        if (pc == 0 || pc != pn)
          return ::testing::AssertionFailure() << "boundary facet with patch indices " << pc << " / " << pn;
      } else if ((sc != 0) && pc != 0) {
        return ::testing::AssertionFailure() << "interior facet of the domain with patch index " << pc;
      }
    }
  if (boundary == 0) return ::testing::AssertionFailure() << "no boundary facet";
  return ::testing::AssertionSuccess();
}

/// The triangles of each patch all lie on one axis-aligned plane, exactly.
::testing::AssertionResult patches_on_planes(const Mesh_data& d) {
  std::map<int, std::array<std::set<double>, 3>> values;
  for (std::size_t f = 0; f < d.triangles.size(); ++f)
    for (Index v : d.triangles[f])
      for (int k = 0; k < 3; ++k) values[d.triangle_refs[f]][k].insert(d.points[v][k]);
  for (const auto& [id, per_axis] : values)
    if (per_axis[0].size() != 1 && per_axis[1].size() != 1 && per_axis[2].size() != 1)
      return ::testing::AssertionFailure() << "patch " << id << " is not on an axis-aligned plane";
  return ::testing::AssertionSuccess();
}

TEST(CGAL_triangulation_3, BuildsTheCubeAndReadsItsDomain) {
  const Mesh_data input = io::read_mesh(backend_cube_linear);
  Tr tr;
  build_triangulation(input, tr);
  EXPECT_TRUE(valid_triangulation(tr));
  EXPECT_EQ(tr.number_of_vertices(), input.points.size());
  EXPECT_EQ(tr.number_of_finite_cells(), input.tetrahedra.size());
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) EXPECT_EQ(c->subdomain_index(), 1);
  EXPECT_TRUE(patch_indices_consistent(tr));

  Mesh mesh(tr);
  EXPECT_EQ(mesh.number_of_vertices(), input.points.size());
  EXPECT_EQ(mesh.number_of_tets(), input.tetrahedra.size());
  // The same boundary as Tet_mesh_3 reads from the file: classes, patches, ridges.
  const Tet_mesh_3 reference(input);
  std::map<int, int> classes, reference_classes;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) ++classes[int(mesh.vertex_class(v))];
  for (Index v = 0; v < reference.vertex_capacity(); ++v) ++reference_classes[int(reference.vertex_class(v))];
  EXPECT_EQ(classes, reference_classes);
  EXPECT_EQ(mesh.feature_edges().size(), reference.feature_edges().size());
  const Mesh_data d = mesh.to_mesh_data();
  EXPECT_TRUE(valid_by_oracle(d));
  EXPECT_EQ(patch_ids(d), (std::set<int>{1, 2, 3, 4, 5, 6}));
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    const auto tv = mesh.tet_vertices(t);
    EXPECT_TRUE(is_positive(d.points[tv[0]], d.points[tv[1]], d.points[tv[2]], d.points[tv[3]]));
    for (int i = 0; i < 4; ++i) {
      const Index n = mesh.neighbor(t, i);
      EXPECT_EQ(n == invalid_index, tr.is_infinite(mesh.cell_handle(t)->neighbor(i)));
      if (n != invalid_index) {
        EXPECT_EQ(mesh.cell_handle(n), mesh.cell_handle(t)->neighbor(i));
      }
    }
  }
}

// The same templates on both backends, from the same input in the same
// order: the same operations, the same result; and the result is in the
// user's triangulation.
TEST(CGAL_triangulation_3, SameTemplatesSameResultAsTetMesh3InPlace) {
  const Mesh_data input = io::read_mesh(backend_cube_linear);
  Tr tr;
  build_triangulation(input, tr);
  Mesh mesh(tr);
  Tet_mesh_3 reference(mesh.to_mesh_data());
  const Analytic_metric_field field(ugawg::linear);
  std::vector<Metric_3> metrics, reference_metrics;
  // The CGAL backend refuses boundary swaps (it cannot re-plan its exterior
  // cells for them): the same operations need them off on both.
  Adapt_parameters p = cube_parameters;
  p.boundary_swaps = false;
  p.keep_metrics = true;
  Adapt_result r = adapt(mesh, field, p);
  Adapt_result rr = adapt(reference, field, p);
  metrics = std::move(r.metrics), reference_metrics = std::move(rr.metrics);
  ASSERT_EQ(r.passes.size(), rr.passes.size());
  for (std::size_t k = 0; k < r.passes.size(); ++k) {
    EXPECT_EQ(r.passes[k].counts.splits, rr.passes[k].counts.splits) << "pass " << k + 1;
    EXPECT_EQ(r.passes[k].counts.collapses, rr.passes[k].counts.collapses) << "pass " << k + 1;
    EXPECT_EQ(r.passes[k].counts.swaps(), rr.passes[k].counts.swaps()) << "pass " << k + 1;
    EXPECT_EQ(r.passes[k].counts.moves, rr.passes[k].counts.moves) << "pass " << k + 1;
    EXPECT_EQ(r.passes[k].tets, rr.passes[k].tets) << "pass " << k + 1;
  }
  const Mesh_data d = mesh.to_mesh_data();
  EXPECT_TRUE(same_mesh(d, reference.to_mesh_data()));

  // In place: the triangulation is the adapted mesh.
  EXPECT_TRUE(valid_triangulation(tr));
  EXPECT_EQ(tr.number_of_finite_cells(), mesh.number_of_tets());  // the cube fills its hull: no cell of index 0
  EXPECT_EQ(tr.number_of_vertices(), mesh.number_of_vertices());
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) ASSERT_EQ(c->subdomain_index(), 1);
  EXPECT_TRUE(patch_indices_consistent(tr));
  const Mesh_data from_tr = triangulation_to_mesh_data(tr);
  EXPECT_TRUE(valid_by_oracle(from_tr));
  const Invariants before = Invariants::of(input), after = Invariants::of(from_tr);
  EXPECT_EQ(after.ids, before.ids);  // the six sides
  for (const auto& [id, area] : before.areas) EXPECT_LT(relative_difference(area, after.areas.at(id)), 1e-12) << id;
  EXPECT_LT(relative_difference(check_validity(from_tr).total_volume, 1.0), 1e-12);
  EXPECT_EQ(after.volumes.size(), 1u);  // one subdomain (index 1: the file's reference 0 is CGAL's outside)
  EXPECT_TRUE(patches_on_planes(from_tr));
  EXPECT_EQ(from_tr.tetrahedra.size(), d.tetrahedra.size());
  if (backend_full_cycle) {
    const Mesh_statistics s = compute_statistics(d, metrics);
    EXPECT_GT(s.unit_share, 0.94);
    EXPECT_GT(s.quality_min, 0.25);
  }
}

// Two subdomains: the interface is kept, so are the indices and volumes.
TEST(CGAL_triangulation_3, TwoSubdomainsKeepTheirInterface) {
  const Grid_options o{.n = 3, .subdomains = 2};
  const Mesh_data input = make_grid(o);
  Tr tr;
  build_triangulation(input, tr);
  Mesh mesh(tr);
  adapt(mesh, Analytic_metric_field(varying_metric), {.max_passes = 4, .optimization_passes = 1});
  EXPECT_TRUE(valid_triangulation(tr));
  EXPECT_TRUE(patch_indices_consistent(tr));
  std::set<int> indices;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) indices.insert(c->subdomain_index());
  EXPECT_EQ(indices, (std::set<int>{1, 2}));
  const Mesh_data from_tr = triangulation_to_mesh_data(tr);
  EXPECT_TRUE(valid_by_oracle(from_tr));
  const Validity_report before = check_validity(input), after = check_validity(from_tr);
  for (const auto& [s, v] : before.volume_by_subdomain)
    EXPECT_LT(relative_difference(v, after.volume_by_subdomain.at(s)), 1e-12) << "subdomain " << s;
  EXPECT_TRUE(patches_on_planes(from_tr));
  EXPECT_GT(mesh.number_of_tets(), input.tetrahedra.size());
}

// Threads: the CGAL backend is adapted by the serial engine only. threads > 1
// with parts (the partitioned driver's) is refused with a message naming the
// backend; with parts = 1 (the serial engine) the thread count does not matter.
TEST(CGAL_triangulation_3, ThreadsRefusedWithPartsAcceptedWithoutThem) {
  const Mesh_data input = make_grid({.n = 2});
  Tr tr;
  build_triangulation(input, tr);
  Mesh mesh(tr);
  Adapt_parameters p;
  p.max_passes = 2;
  p.optimization_passes = 0;
  p.threads = 2;
  p.parts = 0;
  try {
    adapt(mesh, Analytic_metric_field(varying_metric), p);
    ADD_FAILURE() << "threads = 2 with parts = 0 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("adapts on one thread"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(valid_triangulation(tr));  // refused before any work
  EXPECT_EQ(mesh.number_of_tets(), input.tetrahedra.size());
  p.parts = 1;
  adapt(mesh, Analytic_metric_field(varying_metric), p);
  EXPECT_TRUE(valid_triangulation(tr));
  EXPECT_GT(mesh.number_of_tets(), input.tetrahedra.size());
}

// An L-shaped domain inside the cube: the cells of the notch get index 0 and
// stay in the triangulation (between the domain and its convex hull). They
// follow every change of the domain boundary and stay positive.
TEST(CGAL_triangulation_3, CellsOfIndexZeroFollowTheBoundary) {
  const Mesh_data input = make_grid({.n = 4});
  Tr tr;
  build_triangulation(input, tr);
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    double x = 0, y = 0;
    for (int i = 0; i < 4; ++i) x += c->vertex(i)->point().x() / 4, y += c->vertex(i)->point().y() / 4;
    if (x > 0.5 && y > 0.5) c->set_subdomain_index(0);
    for (int i = 0; i < 4; ++i) c->set_surface_patch_index(i, 0);  // patches derived by the adaptor
  }
  const std::size_t hull_cells_before = tr.number_of_finite_cells();
  Mesh mesh(tr);
  const Mesh_data domain_before = mesh.to_mesh_data();
  EXPECT_EQ(mesh.number_of_tets() * 4, hull_cells_before * 3);
  adapt(mesh, Analytic_metric_field(varying_metric), {.max_passes = 5, .optimization_passes = 1});
  EXPECT_TRUE(valid_triangulation(tr));  // every finite cell positive, those of index 0 too
  EXPECT_TRUE(patch_indices_consistent(tr));
  std::size_t zero = 0;
  double zero_volume = 0.0, domain_volume = 0.0;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    std::array<std::array<double, 3>, 4> p;
    for (int i = 0; i < 4; ++i) p[i] = {c->vertex(i)->point().x(), c->vertex(i)->point().y(), c->vertex(i)->point().z()};
    const double v = signed_volume(p[0], p[1], p[2], p[3]);
    if (c->subdomain_index() == 0) ++zero, zero_volume += v;
    else domain_volume += v;
  }
  EXPECT_GT(zero, 0u);
  EXPECT_NEAR(zero_volume, 0.25, 1e-12);
  EXPECT_NEAR(domain_volume, 0.75, 1e-12);
  EXPECT_EQ(tr.number_of_finite_cells(), mesh.number_of_tets() + zero);
  const Mesh_data from_tr = triangulation_to_mesh_data(tr);
  EXPECT_TRUE(valid_by_oracle(from_tr));
  EXPECT_TRUE(patches_on_planes(from_tr));
  EXPECT_TRUE(kept(Invariants::of(domain_before), mesh.to_mesh_data()));
  EXPECT_GT(mesh.number_of_tets(), 3 * domain_before.tetrahedra.size());
}

// Rejections leave the triangulation as it was: a field so coarse that
// everything collapses as far as allowed still leaves a valid triangulation
// with its index-0 cells positive.
TEST(CGAL_triangulation_3, CoarseningKeepsTheExteriorValid) {
  const Mesh_data input = make_grid({.n = 5, .jitter = 0.3});
  Tr tr;
  build_triangulation(input, tr);
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    double z = 0;
    for (int i = 0; i < 4; ++i) z += c->vertex(i)->point().z() / 4;
    if (z > 0.6) c->set_subdomain_index(0);
    for (int i = 0; i < 4; ++i) c->set_surface_patch_index(i, 0);
  }
  Mesh mesh(tr);
  const Mesh_data domain_before = mesh.to_mesh_data();
  const Analytic_metric_field coarse([](const Vector_3&) { return Metric_3::from_sizes(Matrix_3::Identity(), Vector_3(2, 2, 2)); });
  adapt(mesh, coarse, {.max_passes = 4, .optimization_passes = 1});
  EXPECT_TRUE(valid_triangulation(tr));
  EXPECT_TRUE(patch_indices_consistent(tr));
  EXPECT_LT(mesh.number_of_tets(), domain_before.tetrahedra.size());
  EXPECT_TRUE(valid_by_oracle(triangulation_to_mesh_data(tr)));
  // The domain boundary against the index-0 cells is not planar (jittered),
  // so the domain's volume may change; the hull (planar) is filled exactly.
  double hull_volume = 0.0;
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    std::array<std::array<double, 3>, 4> p;
    for (int i = 0; i < 4; ++i) p[i] = {c->vertex(i)->point().x(), c->vertex(i)->point().y(), c->vertex(i)->point().z()};
    hull_volume += signed_volume(p[0], p[1], p[2], p[3]);
  }
  EXPECT_NEAR(hull_volume, 1.0, 1e-12);
}

TEST(CGAL_triangulation_3, ErrorsForEmptyDomainsAndNonConvexInput) {
  const Mesh_data input = make_grid({.n = 2});
  Tr tr;
  build_triangulation(input, tr);
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) c->set_subdomain_index(0);
  EXPECT_THROW(Mesh mesh(tr), Error);
  // An L of cubes does not fill its convex hull.
  Mesh_data l = make_grid({.n = 2});
  Mesh_data cut = l;
  cut.tetrahedra.clear(), cut.tetrahedron_refs.clear(), cut.triangles.clear(), cut.triangle_refs.clear();
  for (std::size_t t = 0; t < l.tetrahedra.size(); ++t) {
    double x = 0, y = 0;
    for (Index v : l.tetrahedra[t]) x += l.points[v][0] / 4, y += l.points[v][1] / 4;
    if (x > 0.5 && y > 0.5) continue;
    cut.tetrahedra.push_back(l.tetrahedra[t]), cut.tetrahedron_refs.push_back(1);
  }
  Tr tl;
  EXPECT_THROW(build_triangulation(cut, tl), Error);
}

// A Mesh_3 complex: its edges in complex (the cube's 12 edges, curve indices
// 1..12) are the ridges, kept in the complex as they are split; cells and
// facets in complex are counted again; all in place.
TEST(CGAL_triangulation_3, MeshComplexKeepsItsFeaturesAndCounts) {
  const Mesh_data input = make_grid({.n = 3});
  C3t3 c3t3;
  build_triangulation(input, c3t3.triangulation());
  auto& tr = c3t3.triangulation();
  // The 12 cube edges: mesh edges along which two coordinates stay at 0 or 1.
  auto cube_edge = [](const Vector_3& p, const Vector_3& q) {
    int id = 0, fixed = 0;
    for (int k = 0; k < 3; ++k)
      if (p[k] == q[k] && (p[k] == 0.0 || p[k] == 1.0)) ++fixed, id = id * 3 + k, id = id * 2 + int(p[k]);
    return fixed == 2 ? 1 + id % 97 : 0;  // a distinct curve index per cube edge
  };
  std::set<int> curves;
  for (auto e = tr.finite_edges_begin(); e != tr.finite_edges_end(); ++e) {
    const auto a = e->first->vertex(e->second), b = e->first->vertex(e->third);
    const Vector_3 p(a->point().x(), a->point().y(), a->point().z()), q(b->point().x(), b->point().y(), b->point().z());
    if (const int c = cube_edge(p, q)) c3t3.add_to_complex(a, b, c), curves.insert(c);
  }
  ASSERT_EQ(curves.size(), 12u);
  c3t3.rescan_after_load_of_triangulation();
  const std::size_t edges_before = c3t3.number_of_edges_in_complex();
  EXPECT_EQ(edges_before, 36u);
  {
    Mesh_complex_3_mesh<C3t3> mesh(c3t3);
    EXPECT_EQ(mesh.feature_edges().size(), 36u);
    adapt(mesh, Analytic_metric_field(varying_metric), {.max_passes = 4, .optimization_passes = 1});
    EXPECT_EQ(c3t3.number_of_cells_in_complex(), mesh.number_of_tets());
    EXPECT_EQ(c3t3.number_of_edges_in_complex(), mesh.feature_edges().size());
  }
  EXPECT_TRUE(valid_triangulation(tr));
  EXPECT_GT(c3t3.number_of_edges_in_complex(), edges_before);  // ridges were split
  double length = 0.0;
  std::set<int> curves_after;
  for (auto e = c3t3.edges_in_complex_begin(); e != c3t3.edges_in_complex_end(); ++e) {
    const auto a = e->first->vertex(e->second), b = e->first->vertex(e->third);
    ASSERT_FALSE(tr.is_infinite(a) || tr.is_infinite(b));
    const Vector_3 p(a->point().x(), a->point().y(), a->point().z()), q(b->point().x(), b->point().y(), b->point().z());
    EXPECT_EQ(cube_edge(p, q), c3t3.curve_index(*e)) << "an edge in complex left its cube edge";
    curves_after.insert(c3t3.curve_index(*e));
    length += (p - q).norm();
  }
  EXPECT_EQ(curves_after, curves);
  EXPECT_NEAR(length, 12.0, 1e-12);
  std::size_t boundary = 0;
  for (auto f = tr.finite_facets_begin(); f != tr.finite_facets_end(); ++f) {
    const auto c = f->first, n = c->neighbor(f->second);
    if ((tr.is_infinite(c) ? 0 : c->subdomain_index()) != (tr.is_infinite(n) ? 0 : n->subdomain_index())) {
      ++boundary;
      EXPECT_TRUE(c3t3.is_in_complex(*f));
    }
  }
  EXPECT_EQ(c3t3.number_of_facets_in_complex(), boundary);
  const Mesh_data from_tr = triangulation_to_mesh_data(tr);
  EXPECT_TRUE(valid_by_oracle(from_tr));
  EXPECT_LT(relative_difference(check_validity(from_tr).total_volume, 1.0), 1e-12);
}

// Jittered points, a notch of index-0 cells and a varying anisotropic field:
// the triangulation is checked after every pass, not only at the end.
TEST(CGAL_triangulation_3, ValidAfterEveryPassWithJitterAndExterior) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Mesh_data input = make_grid({.n = 4, .jitter = 0.25, .seed = seed});
    Tr tr;
    build_triangulation(input, tr);
    for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
      double x = 0, z = 0;
      for (int i = 0; i < 4; ++i) x += c->vertex(i)->point().x() / 4, z += c->vertex(i)->point().z() / 4;
      if (x > 0.5 && z > 0.5) c->set_subdomain_index(0);
      for (int i = 0; i < 4; ++i) c->set_surface_patch_index(i, 0);
    }
    Mesh mesh(tr);
    int checked = 0;
    Adapt_parameters p{.max_passes = 4, .optimization_passes = 1, .validate_each_pass = true};
    p.validator = [&](int pass) {
      std::string why;
      if (!is_valid_triangulation(tr, &why)) throw Error("pass " + std::to_string(pass) + ": " + why);
      const Validity_report r = check_validity(triangulation_to_mesh_data(tr));
      if (!r.valid()) throw Error("pass " + std::to_string(pass) + ": " + r.summary());
      ++checked;
    };
    EXPECT_NO_THROW(adapt(mesh, Analytic_metric_field(varying_metric), p))
        << "seed " << seed;
    EXPECT_EQ(checked, 6) << "seed " << seed;  // 4 size passes, 1 optimisation pass, the end game
    EXPECT_TRUE(patch_indices_consistent(tr)) << "seed " << seed;
  }
}

}  // namespace
