// Tests of adapt.h, the driver: one cycle (max_passes 8) of the UGAWG
// cube-linear case from data/cube-linear-00.mesh, checked against the
// validity oracle and against what must be kept (volume, the six sides, the
// twelve cube edges as feature lines, boundary points exactly on their
// sides), and the share of unit edges it reaches; plus parameter errors, and
// the visitor (a user's linear value carried exactly, one hook call per operation).
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/geometry/analytic_surface_3.h>
#include <Anisotropic_remeshing_3/io/medit.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/predicates.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace {

using namespace ar3_test;

const std::string cube_linear = std::string(AR3_DATA_DIR) + "/cube-linear-00.mesh";

// One cycle of 8 size passes (and the default optimisation passes) takes ~8 s
// in Release but ~10 min unoptimized with ASan+UBSan (the CI's Debug build):
// there the same case runs 3 size passes and 1 optimisation pass, every
// check but the unit-edge share (which needs the full cycle) still applies.
#if defined(__OPTIMIZE__) && !defined(AR3_TEST_SANITIZED)  // the sanitizer pass (-O1) runs the small size
constexpr bool full_cycle = true;
const Adapt_parameters cube_linear_parameters{.max_passes = 8};
#else
constexpr bool full_cycle = false;
const Adapt_parameters cube_linear_parameters{.max_passes = 3, .optimization_passes = 1};
#endif

/// The plane (axis, value) of each patch of a mesh of the unit cube, found
/// from its triangles: the coordinate all of its points share.
std::map<int, std::pair<int, double>> patch_planes_of(const Mesh_data& d) {
  std::map<int, std::array<std::set<double>, 3>> values;
  for (std::size_t f = 0; f < d.triangles.size(); ++f)
    for (Index v : d.triangles[f])
      for (int k = 0; k < 3; ++k) values[d.triangle_refs[f]][k].insert(d.points[v][k]);
  std::map<int, std::pair<int, double>> planes;
  for (const auto& [id, per_axis] : values)
    for (int k = 0; k < 3; ++k)
      if (per_axis[k].size() == 1) planes[id] = {k, *per_axis[k].begin()};
  return planes;
}

/// Volume, validity and size of the result.
void expect_valid_and_refined(const Mesh_data& input, const Tet_mesh_3& mesh, const Mesh_data& result) {
  EXPECT_TRUE(valid_by_oracle(result));
  EXPECT_TRUE(consistent(mesh));
  EXPECT_NEAR(check_validity(result).total_volume, 1.0, 1e-12);
  EXPECT_GT(result.tetrahedra.size(), 5 * input.tetrahedra.size()) << "the linear metric asks for many more tets";
}

/// The six sides: same ids, area 1 each, every boundary point exactly on its side.
void expect_six_sides(const Mesh_data& input, const Mesh_data& result) {
  EXPECT_EQ(patch_ids(result), (std::set<int>{1, 2, 3, 4, 5, 6}));
  const auto planes = patch_planes_of(input);
  ASSERT_EQ(planes.size(), 6u);
  for (const auto& [id, area] : patch_areas(result)) EXPECT_NEAR(area, 1.0, 1e-12) << "side " << id;
  std::size_t checked = 0;
  for (std::size_t f = 0; f < result.triangles.size(); ++f) {
    const auto [axis, value] = planes.at(result.triangle_refs[f]);
    for (Index v : result.triangles[f]) {
      ++checked;
      ASSERT_EQ(result.points[v][axis], value) << "a point of side " << result.triangle_refs[f];
    }
  }
  EXPECT_GT(checked, 0u);
}

/// The twelve cube edges, each still covered by feature edges of total length 1
/// (12 in all), every feature edge on a cube edge; the eight corners.
void expect_twelve_feature_lines(const Tet_mesh_3& mesh, const Mesh_data& result) {
  double length = 0.0;
  std::map<std::pair<int, std::pair<double, double>>, double> per_line;  // (free axis, fixed values) -> length
  for (const auto& [key, ref] : mesh.feature_edges()) {
    const Vector_3 a = mesh.point(Index(key >> 32)), b = mesh.point(Index(key & 0xffffffffu));
    length += (b - a).norm();
    std::vector<int> fixed;  // both ends on one cube edge: two coordinates equal and in {0, 1}
    for (int k = 0; k < 3; ++k)
      if (a[k] == b[k] && (a[k] == 0.0 || a[k] == 1.0)) fixed.push_back(k);
    ASSERT_EQ(fixed.size(), 2u) << "feature edge off the cube edges: " << a.transpose() << " – " << b.transpose();
    const int free_axis = 3 - fixed[0] - fixed[1];
    per_line[{free_axis, {a[fixed[0]], a[fixed[1]]}}] += (b - a).norm();
  }
  EXPECT_NEAR(length, 12.0, 1e-12);
  ASSERT_EQ(per_line.size(), 12u);
  for (const auto& [line, l] : per_line) EXPECT_NEAR(l, 1.0, 1e-12);
  EXPECT_EQ(result.corners.size(), 8u);
}

/// The share of edges whose eq. 1 length (UGAWG tolerance 1e-3) in the linear
/// metric is in [1/√2, √2], measured from the final points and the analytic
/// metric at their ends; it must agree with the driver's report.
double unit_edge_share(const Tet_mesh_3& mesh, const Adapt_report& report) {
  std::size_t unit = 0, total = 0;
  for (const auto& [a, b] : mesh_edges(mesh)) {
    const double l =
        edge_length(mesh.point(a), mesh.point(b), ugawg::linear(mesh.point(a)), ugawg::linear(mesh.point(b)));
    ++total;
    if (l >= unit_length_min && l <= unit_length_max) ++unit;
  }
  const double share = double(unit) / double(total);
  std::cout << "unit edges: " << unit << " of " << total << " = " << share
            << " (driver's last pass: " << report.passes.back().unit_share << ")\n";
  EXPECT_NEAR(share, report.passes.back().unit_share, 1e-12);
  return share;
}

// One test (one adapt run, also under CTest, which runs each test in its own process).
TEST(Adapt, CubeLinearOneCycle) {
  const Mesh_data input = io::read_medit_mesh(cube_linear);
  Tet_mesh_3 mesh(input);
  const auto start = std::chrono::steady_clock::now();
  const Adapt_report report = adapt(mesh, Analytic_metric_field(ugawg::linear), cube_linear_parameters);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Mesh_data result = mesh.to_mesh_data();
  std::cout << "cube-linear, " << cube_linear_parameters.max_passes << " size passes: " << result.points.size()
            << " vertices, " << result.tetrahedra.size() << " tets, " << report.total.splits << " splits, "
            << report.total.collapses << " collapses, " << report.total.swaps() << " swaps, " << report.total.moves
            << " moves in " << seconds << " s\n";
  for (const Pass_report& p : report.passes)
    std::cout << "  pass " << p.pass << (p.optimization ? " (opt)" : "") << ": " << p.vertices << " vertices, worst Q "
              << p.worst_quality << ", mean Q " << p.mean_quality << ", unit edges " << p.unit_share << "\n";
  {
    SCOPED_TRACE("valid, volume 1");
    expect_valid_and_refined(input, mesh, result);
  }
  {
    SCOPED_TRACE("six sides");
    expect_six_sides(input, result);
  }
  {
    SCOPED_TRACE("twelve feature lines");
    expect_twelve_feature_lines(mesh, result);
  }
  const double share = unit_edge_share(mesh, report);
  if (full_cycle) {
    EXPECT_GT(share, 0.9);
  } else {
    std::cout << "(unoptimized build: the unit-edge share is not checked, it needs the full cycle)\n";
  }
}

/// The largest distance from the midpoint of an edge of patch `patch`'s
/// triangles to `g`'s surface, over edges with no corner end (corners stay
/// where the input had them, off the surface).
double largest_chord_deviation(const Tet_mesh_3& mesh, const Boundary_projector& g, int patch) {
  double worst = 0.0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t) {
    if (!mesh.is_tet_alive(t)) continue;
    const auto tv = mesh.tet_vertices(t);
    for (int i = 0; i < 4; ++i) {
      if (mesh.face_patch(t, i) != patch) continue;
      const auto& f = tet_face_vertices[i];
      for (int k = 0; k < 3; ++k) {
        const Index a = tv[f[k]], b = tv[f[(k + 1) % 3]];
        if (mesh.vertex_class(a) == Vertex_class::corner || mesh.vertex_class(b) == Vertex_class::corner) continue;
        const Vector_3 m = 0.5 * (mesh.point(a) + mesh.point(b));
        worst = std::max(worst, (g.project(patch, m).point - m).norm());
      }
    }
  }
  return worst;
}

TEST(Adapt, GeometricSplitCheckBoundsTheChordDeviation) {
  // The top of a unit cube (patch 6, z = 1) is bent onto a cylinder of radius
  // 1 along x through the top's edges y = 0 and y = 1. The metric is coarse
  // (size 0.6): it alone leaves chords far off the cylinder; with hausd the
  // top's edges come near it.
  const double r = 1.0, z0 = 1.0 - std::sqrt(r * r - 0.25);
  Analytic_geometry_3 cylinder;
  cylinder.assign(6, Analytic_surface_3::cylinder(Vector_3(0, 0.5, z0), Vector_3(1, 0, 0), r));
  const Boundary_projector g(cylinder);
  const Analytic_metric_field field([](const Vector_3&) { return Metric_3::isotropic(0.6); });
  const double hausd = 0.004;
  double deviation[2];
  std::size_t vertices[2];
  for (int run = 0; run < 2; ++run) {
    Tet_mesh_3 mesh(make_grid({.n = 3}));
    Adapt_parameters p;
    p.geometry = &g;
    p.hausd = run == 0 ? 0.0 : hausd;
    adapt(mesh, field, p);
    EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data())) << "run " << run;
    deviation[run] = largest_chord_deviation(mesh, g, 6);
    vertices[run] = mesh.number_of_vertices();
  }
  // The metric alone leaves chords far off the bend; the check brings them
  // near hausd (not all within: smoothing does not check chords, and splits
  // the quality rule refuses stay unsplit).
  EXPECT_GT(deviation[0], 4.0 * hausd);
  EXPECT_LE(deviation[1], 3.0 * hausd) << "without the check: " << deviation[0];
  EXPECT_LT(deviation[1], 0.5 * deviation[0]);
  EXPECT_GT(vertices[1], vertices[0]);
  EXPECT_THROW(
      [&] {
        Tet_mesh_3 mesh(make_grid({.n = 2}));
        adapt(mesh, field, {.hausd = -1.0});
      }(),
      Error);
}

TEST(Adapt, RefusesBadParameters) {
  Tet_mesh_3 mesh(make_grid({.n = 2}));
  const Analytic_metric_field field(ugawg::linear);
  const Mesh_data before = mesh.to_mesh_data();
  EXPECT_THROW(adapt(mesh, field, {.relative_tolerance = 0.5}), Error);
  EXPECT_THROW(adapt(mesh, field, {.hmin = 0.2, .hmax = 0.1}), Error);
  EXPECT_THROW(adapt(mesh, field, {.hmin = -1.0}), Error);
  EXPECT_THROW(adapt(mesh, field, {.hmax = 0.0}), Error);
  EXPECT_THROW(adapt(mesh, field, {.max_passes = -1}), Error);
  EXPECT_THROW(adapt(mesh, field, {.absolute_tolerance = 1.0}), Error);
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), before)) << "nothing is done before the parameters are checked";
  try {
    adapt(mesh, field, {.relative_tolerance = 0.5});
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("relative"), std::string::npos) << e.what();
  }
}

// A small case end to end with every option on: gradation, size bounds, a
// validator after each pass; the result is valid with volume and sides kept.
TEST(Adapt, SmallRunWithGradationAndBounds) {
  const Grid_options o{.n = 3, .subdomains = 3};
  Tet_mesh_3 mesh(make_grid(o));
  const Invariants invariants = Invariants::of(mesh.to_mesh_data());
  int validated = 0;
  const Adapt_report r = adapt(mesh, Analytic_metric_field(varying_metric),
                               {.max_passes = 4,
                                .optimization_passes = 1,
                                .hgrad = 1.5,
                                .hmin = 0.08,
                                .hmax = 0.4,
                                .max_anisotropy = 4.0,
                                .validate_each_pass = true,
                                .validator =
                                    [&](int) {
                                      ++validated;
                                      ASSERT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
                                    }});
  EXPECT_EQ(validated, int(r.passes.size()));
  EXPECT_GT(r.total.splits, 0u);
  const Mesh_data after = mesh.to_mesh_data();
  EXPECT_TRUE(valid_by_oracle(after));
  EXPECT_TRUE(consistent(mesh));
  EXPECT_TRUE(kept(invariants, after));
  EXPECT_TRUE(on_patch_planes(after, o));
}

TEST(Adapt, GrowthGuardStopsARunPastItsPredictedSize) {
  // A uniform size 0.1 on the unit cube: 2 x 1000 vertices predicted. With
  // the guard at 0.3 x that (a run pretending its metric cannot be followed),
  // the size passes stop at the first pass past 1000 vertices, before their
  // number and unconverged, and the report says why.
  const Analytic_metric_field uniform([](const Vector_3&) { return Metric_3::isotropic(0.1); });
  Tet_mesh_3 guarded(make_grid({.n = 3}));
  const Adapt_report r = adapt(guarded, uniform, {.max_passes = 4, .optimization_passes = 0, .max_vertex_ratio = 0.3});
  EXPECT_NE(r.stopped.find("stopped growing"), std::string::npos) << r.stopped;
  EXPECT_NE(r.stopped.find("more than 0.30 x the"), std::string::npos) << r.stopped;
  EXPECT_GT(guarded.number_of_vertices(), 1000u);
  EXPECT_LT(r.passes.size(), 4u);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(valid_by_oracle(guarded.to_mesh_data()));
}

}  // namespace

namespace {

// Re-adapting an adapted mesh: the driver starts at q_r = 1 (the mesh is near
// unit, Adapt_parameters::adaptive_relaxation), the work lists hold only what
// changed, and the passes stop when there is nothing left: a second adapt()
// to the same field does almost nothing and ends after its first size pass.
Metric_3 mild_metric(const Vector_3& p) { return Metric_3::diagonal(0.25, 0.25, 0.12 + 0.1 * p[2]); }

TEST(Adapt, ReadaptingAnAdaptedMeshIsNearlyFree) {
  Tet_mesh_3 mesh(make_grid({.n = 3}));
  const Analytic_metric_field field(mild_metric);
  // A mesh this small reaches about 97 % unit edges: count it as adapted from
  // 95 % (the defaults, 99 % and 96 %, suit meshes of thousands of vertices).
  const Adapt_parameters p{.near_unit_share = 0.95, .far_unit_share = 0.9};
  const Adapt_report first = adapt(mesh, field, p);
  ASSERT_GT(first.total.splits, 0u);
  EXPECT_EQ(first.first_relaxation, p.relative_tolerance) << "a coarse mesh gets the full relaxation";
  const Adapt_report again = adapt(mesh, field, p);
  const Adapt_report third = adapt(mesh, field, p);
  for (const Adapt_report* r : {&again, &third}) {
    const std::size_t vertices = r->passes.back().vertices;
    std::cout << "re-adapt: unit share " << r->passes.front().unit_share << ", q_r " << r->first_relaxation << ", "
              << r->total.splits << " splits, " << r->total.collapses << " collapses, " << r->total.moves
              << " moves, " << r->passes.size() << " passes, " << vertices << " vertices\n";
    EXPECT_EQ(r->first_relaxation, 1.0) << "an adapted mesh is not made worse first";
    EXPECT_LE(double(r->total.splits + r->total.collapses), 0.01 * double(vertices));
    EXPECT_TRUE(r->converged);
    EXPECT_LT(r->passes.size(), first.passes.size());
  }
  // The third call: the size pass finds nothing to do, so it is the only one.
  EXPECT_EQ(third.passes.front().counts.splits + third.passes.front().counts.collapses, 0u);
  EXPECT_TRUE(valid_by_oracle(mesh.to_mesh_data()));
  EXPECT_TRUE(consistent(mesh));
  // Smoothing an input near unit asks each move for a real gain
  // (near_unit_smooth_min_gain): fewer moves than without it.
  Tet_mesh_3 a(mesh.to_mesh_data()), b(mesh.to_mesh_data());
  Adapt_parameters any_gain = p;
  any_gain.near_unit_smooth_min_gain = 0.0;
  const Adapt_report ra = adapt(a, field, p), rb = adapt(b, field, any_gain);
  std::cout << "re-adapt moves: " << ra.total.moves << " (min gain " << p.near_unit_smooth_min_gain << "), "
            << rb.total.moves << " (none)\n";
  EXPECT_LT(ra.total.moves, rb.total.moves);
}

// A settled mesh whose unit share is under near_unit_share: the input rule
// does not apply, but once a size pass changes at most settled_ratio ×
// vertices, moves must gain near_unit_smooth_min_gain too: fewer moves than
// with the rule off (settled_ratio 0), and no worse a mesh.
TEST(Adapt, ASettledMeshSmoothsOnlyByRealGains) {
  Tet_mesh_3 mesh(make_grid({.n = 3}));
  const Analytic_metric_field field(mild_metric);
  adapt(mesh, field, {.near_unit_share = 0.95, .far_unit_share = 0.9});
  adapt(mesh, field, {.near_unit_share = 0.95, .far_unit_share = 0.9});
  // Now re-adapted with the input rule out of reach (an input is never "near unit").
  Adapt_parameters p{.near_unit_share = 1.0, .far_unit_share = 0.9};
  p.settled_ratio = 0.05;  // this small mesh's size passes change a few of its ~100 vertices
  Adapt_parameters off = p;
  off.settled_ratio = 0.0;
  Tet_mesh_3 a(mesh.to_mesh_data()), b(mesh.to_mesh_data());
  const Adapt_report ra = adapt(a, field, p), rb = adapt(b, field, off);
  std::cout << "settled: " << ra.total.moves << " moves (rule on), " << rb.total.moves << " (off); worst "
            << ra.passes.back().worst_quality << " / " << rb.passes.back().worst_quality << "\n";
  ASSERT_GT(rb.total.moves, 0u);
  EXPECT_LT(ra.total.moves, rb.total.moves);
  EXPECT_GE(ra.passes.back().worst_quality, rb.passes.back().worst_quality - 0.05);
  EXPECT_TRUE(valid_by_oracle(a.to_mesh_data()));
}

// The end game (polish_worst_tets): the cube with the linear metric × 0.05
// (about 650 tets, the case of benchmark/callgrind_count.sh) ends with tets
// below 0.6 that the passes' operators leave (0.55 without the end game);
// with it, its swaps and optimisation-based moves lift them, in a progress
// line of its own, and the mesh stays valid with its sides.
TEST(Adapt, EndGameLiftsTheWorstTets) {
  const Mesh_data input = io::read_medit_mesh(cube_linear);
  const Analytic_metric_field field([](const Vector_3& p) { return ugawg::linear(p).scaled(0.05); });
  Tet_mesh_3 without(input), with(input);
  Adapt_parameters p;
  p.polish_rounds = 0;
  const Adapt_report r0 = adapt(without, field, p);
  p.polish_rounds = 4;
  const Adapt_report r1 = adapt(with, field, p);
  const Pass_report& polish = r1.passes.back();
  std::cout << "worst quality without the end game " << r0.passes.back().worst_quality << ", with it "
            << polish.worst_quality << " (" << polish.counts.moves << " moves, " << polish.counts.swaps()
            << " swaps in its pass)\n";
  EXPECT_LT(r0.passes.back().worst_quality, p.polish_quality) << "the case must leave tets below the threshold";
  EXPECT_TRUE(polish.optimization);
  EXPECT_GT(polish.counts.moves + polish.counts.swaps(), 0u);
  EXPECT_GT(polish.worst_quality, r0.passes.back().worst_quality + 0.01);
  EXPECT_GE(polish.worst_quality, r1.passes[r1.passes.size() - 2].worst_quality);
  const Mesh_data result = with.to_mesh_data();
  EXPECT_TRUE(valid_by_oracle(result));
  expect_six_sides(input, result);
}

// Work lists by time stamps: a phase revisits only vertices changed since it
// last started, and with nothing changed it has nothing to do.
TEST(Adapt, ChangeClockRevisitsOnlyWhatChanged) {
  internal::Change_clock clock;
  clock.reset(4);
  const auto s0 = clock.start(internal::Change_clock::smooth);
  for (Index v = 0; v < 4; ++v) EXPECT_TRUE(clock.changed_since(v, s0)) << "everything is new at first";
  const auto s1 = clock.start(internal::Change_clock::smooth);
  for (Index v = 0; v < 4; ++v) EXPECT_FALSE(clock.changed_since(v, s1)) << "nothing changed since";
  clock.touch(2, false);
  clock.touch(7, true);  // a new vertex
  const auto s2 = clock.start(internal::Change_clock::smooth);
  EXPECT_TRUE(clock.changed_since(2, s1));
  EXPECT_FALSE(clock.rebuilt_since(2, s1)) << "a move reshapes, it does not rebuild";
  EXPECT_TRUE(clock.rebuilt_since(7, s1));
  EXPECT_FALSE(clock.changed_since(1, s1));
  EXPECT_EQ(clock.count_changed(8, s1), 2u);
  EXPECT_EQ(clock.count_changed(8, s2 + 1), 0u);
  // Renumbering keeps each vertex's stamp.
  clock.renumber({3, 2, 1, 0, invalid_index, invalid_index, invalid_index, 4});
  EXPECT_TRUE(clock.changed_since(1, s1));   // was 2
  EXPECT_TRUE(clock.rebuilt_since(4, s1));   // was 7
  EXPECT_FALSE(clock.changed_since(2, s1));  // was 1
}

}  // namespace

namespace {

// The visitor (Adapt_parameters::visitor, operators/adapt_visitor.h): a
// user's value per vertex rides along through the hooks alone. The value is
// linear in space (1 + x + 2y + 3z), which the hooks' weights keep exact at
// every split and move on a mesh with planar sides; each hook is called once
// per operation counted in the report; and the library's own vertex-field
// transfer, driven by the same hook calls, gives bit for bit the same values.
double linear_value(const Vector_3& p) { return 1.0 + p[0] + 2.0 * p[1] + 3.0 * p[2]; }

struct Linear_value_visitor : Adapt_visitor {
  explicit Linear_value_visitor(const Tet_mesh_3& m) : mesh(m) {
    value.resize(m.vertex_capacity());
    for (Index v = 0; v < m.vertex_capacity(); ++v) value[v] = linear_value(m.point(v));
  }
  const Tet_mesh_3& mesh;
  std::vector<double> value;
  std::size_t splits = 0, before_collapses = 0, collapses = 0, swaps = 0, moves = 0, renumbers = 0;
  std::size_t bad_hooks = 0;  // a hook called with a dead vertex or tet, or with weights not summing to 1
  double worst_error = 0.0;   // |carried - exact| where a split or move put a vertex

  double carried(std::span<const Index> src, std::span<const double> w) {
    double s = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < src.size(); ++i) s += w[i] * value.at(src[i]), sum += w[i];
    if (std::abs(sum - 1.0) > 1e-12) ++bad_hooks;
    return s;
  }
  void put(Index v, double x) {
    if (v >= value.size()) value.resize(v + 1, std::nan(""));
    value[v] = x;
    if (!mesh.is_vertex_alive(v)) ++bad_hooks;
    worst_error = std::max(worst_error, std::abs(x - linear_value(mesh.point(v))));
  }
  void after_split(Index v, std::span<const Index> src, std::span<const double> w) override {
    ++splits;
    put(v, carried(src, w));
  }
  void after_move(Index v, std::span<const Index> src, std::span<const double> w) override {
    ++moves;
    put(v, carried(src, w));
  }
  void before_collapse(Index removed, Index kept) override {
    ++before_collapses;
    if (!mesh.is_vertex_alive(removed) || !mesh.is_vertex_alive(kept)) ++bad_hooks;
  }
  void after_collapse(Index removed, Index kept) override {
    ++collapses;
    if (mesh.is_vertex_alive(removed) || !mesh.is_vertex_alive(kept)) ++bad_hooks;
  }
  void after_swap(std::span<const Index> tets) override {
    ++swaps;
    for (Index t : tets)
      if (!mesh.is_tet_alive(t)) ++bad_hooks;
  }
  void after_renumber(std::span<const Index> old_to_new) override {
    ++renumbers;
    std::vector<double> v(mesh.vertex_capacity(), std::nan(""));
    for (Index i = 0; i < old_to_new.size() && i < value.size(); ++i)
      if (old_to_new[i] != invalid_index) v.at(old_to_new[i]) = value[i];
    value = std::move(v);
  }
};

TEST(Adapt, VisitorCarriesAUsersLinearValueExactly) {
  const Grid_options o{.n = 3};
  Tet_mesh_3 reference(make_grid(o)), mesh(make_grid(o));
  const Analytic_metric_field field(varying_metric);
  const Adapt_parameters p{.max_passes = 4, .optimization_passes = 1};
  const Adapt_report plain = adapt(reference, field, p);

  Linear_value_visitor visitor(mesh);
  Vertex_field linear{.components = 1, .values = visitor.value};
  Adapt_parameters q = p;
  q.visitor = &visitor;
  q.vertex_fields = std::span<const Vertex_field>(&linear, 1);
  const Adapt_result r = adapt(mesh, field, q);

  // The visitor watches: the same mesh as without it.
  EXPECT_EQ(r.total.splits, plain.total.splits);
  EXPECT_EQ(r.total.moves, plain.total.moves);
  EXPECT_TRUE(same_mesh(mesh.to_mesh_data(), reference.to_mesh_data()));
  // One call per operation of each kind.
  ASSERT_GT(r.total.splits, 0u);
  ASSERT_GT(r.total.collapses, 0u);
  ASSERT_GT(r.total.swaps(), 0u);
  ASSERT_GT(r.total.moves, 0u);
  EXPECT_EQ(visitor.splits, r.total.splits);
  EXPECT_EQ(visitor.collapses, r.total.collapses);
  EXPECT_EQ(visitor.before_collapses, r.total.collapses);
  EXPECT_EQ(visitor.swaps, r.total.swaps());
  EXPECT_EQ(visitor.moves, r.total.moves);
  EXPECT_GE(visitor.renumbers, 1u);
  EXPECT_EQ(visitor.bad_hooks, 0u);
  // Exact where it was put, and at every vertex of the result (final numbering).
  EXPECT_LT(visitor.worst_error, 1e-12);
  ASSERT_EQ(visitor.value.size(), mesh.vertex_capacity());
  ASSERT_EQ(r.vertex_fields.size(), 1u);
  ASSERT_EQ(r.vertex_fields[0].values.size(), mesh.vertex_capacity());
  double worst = 0.0;
  std::size_t differ = 0;
  for (Index v = 0; v < mesh.vertex_capacity(); ++v) {
    worst = std::max(worst, std::abs(visitor.value[v] - linear_value(mesh.point(v))));
    differ += visitor.value[v] != r.vertex_fields[0].values[v];
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(differ, 0u) << "the built-in transfer and the visitor are the same mechanism";
}

}  // namespace
