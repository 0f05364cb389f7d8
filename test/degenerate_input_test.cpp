// Degenerate but legal inputs to adapt() (issue 8, "Robustness"): tiny and
// huge coordinates (the metric scaled with them), slivers in the input mesh,
// metric sizes far below or far above the mesh size, a constant metric. Each
// must give a valid mesh: the validity oracle after every pass and at the
// end, the patch ids, patch areas and subdomain volumes kept (all patches are
// planar) to 1e-12 relative, and the mesh's own records consistent.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/lp_metric.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace {

using namespace ar3_test;

/// Adapts `data` to `field` with the per-pass validator; checks the result.
template <class Field>
Adapt_report adapt_checked(const Mesh_data& data, const Field& field, Adapt_parameters p, Mesh_data* result = nullptr) {
  Tet_mesh_3 mesh(data);
  const Invariants invariants = Invariants::of(mesh.to_mesh_data());
  std::vector<std::string> problems;
  p.validator = checking_validator(mesh, invariants, problems);
  p.validate_each_pass = true;
  Adapt_report report;
  try {
    report = adapt(mesh, Analytic_metric_field(std::cref(field)), p);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "adapt threw: " << e.what();
  }
  for (const std::string& problem : problems) ADD_FAILURE() << problem;
  const Mesh_data after = mesh.to_mesh_data();
  EXPECT_TRUE(valid_by_oracle(after));
  EXPECT_TRUE(consistent(mesh));
  EXPECT_TRUE(kept(invariants, after));
  EXPECT_GE(report.passes.size(), 1u);
  if (result) *result = after;
  return report;
}

/// varying_metric of test_meshes.h for a mesh scaled by s: the same metric
/// lengths, so the same adaptation up to rounding.
struct Scaled_field {
  double s;
  Metric_3 operator()(const Vector_3& p) const { return varying_metric(p / s).scaled(1.0 / (s * s)); }
};

void scaled_run(double s) {
  const Grid_options o{.n = 3, .subdomains = 2, .jitter = 0.2, .seed = 5};
  Mesh_data reference, scaled;
  const Adapt_parameters p{.max_passes = 2, .optimization_passes = 1};
  adapt_checked(make_grid(o), Scaled_field{1.0}, p, &reference);
  const Adapt_report report = adapt_checked(scaled_mesh(make_grid(o), s), Scaled_field{s}, p, &scaled);
  EXPECT_GT(report.total.splits, 0u);
  // Lengths in the metric do not depend on the scale: the result is about the same size.
  const double ratio = double(scaled.tetrahedra.size()) / double(reference.tetrahedra.size());
  EXPECT_GT(ratio, 0.8) << scaled.tetrahedra.size() << " tets at scale " << s << ", " << reference.tetrahedra.size()
                        << " at scale 1";
  EXPECT_LT(ratio, 1.25) << scaled.tetrahedra.size() << " tets at scale " << s << ", " << reference.tetrahedra.size()
                         << " at scale 1";
  // And the mesh is where it was: volume s^3.
  EXPECT_NEAR(check_validity(scaled).total_volume / (s * s * s), 1.0, 1e-12);
}

TEST(Degenerate_input, CoordinatesScaledTo1em9) { scaled_run(1e-9); }
TEST(Degenerate_input, CoordinatesScaledTo1e9) { scaled_run(1e9); }

/// An octahedron around a sliver: the square a b c d (c lifted by eps) is a
/// flat tet; apexes t (above) and u (below) close it with four more tets.
Mesh_data sliver_octahedron(double eps) {
  Mesh_data d;
  d.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, eps}, {0, 1, 0}, {0.5, 0.5, 1}, {0.5, 0.5, -1}};
  enum { a, b, c, dd, t, u };
  d.tetrahedra = {{a, b, c, dd}, {a, b, c, t}, {a, c, dd, t}, {a, b, dd, u}, {b, c, dd, u}};
  for (auto& tet : d.tetrahedra)
    if (det6(d.points[tet[0]], d.points[tet[1]], d.points[tet[2]], d.points[tet[3]]) < 0) std::swap(tet[2], tet[3]);
  d.tetrahedron_refs.assign(d.tetrahedra.size(), 1);
  d.point_refs.assign(d.points.size(), 0);
  return d;
}

TEST(Degenerate_input, SliverInTheInput) {
  for (double eps : {1e-3, 1e-8}) {
    SCOPED_TRACE("eps " + std::to_string(eps));
    const Mesh_data d = sliver_octahedron(eps);
    ASSERT_TRUE(valid_by_oracle(d));
    const std::vector<Metric_3> identity(d.points.size(), Metric_3::isotropic(1.0));
    EXPECT_LT(compute_statistics(d, identity).quality_min, 0.01);  // it is a sliver
    Mesh_data after;
    adapt_checked(d, [](const Vector_3&) { return Metric_3::isotropic(0.25); }, {.max_passes = 4}, &after);
    EXPECT_GT(after.tetrahedra.size(), d.tetrahedra.size());
  }
}

TEST(Degenerate_input, SliversInAGrid) {
  // Points moved by up to 0.49 of a cell: many tets near flat, all positive.
  const Grid_options o{.n = 3, .subdomains = 3, .jitter = 0.49, .seed = 11};
  const Mesh_data d = make_grid(o);
  ASSERT_TRUE(valid_by_oracle(d));
  adapt_checked(d, [](const Vector_3& p) { return varying_metric(p); }, {.max_passes = 3, .optimization_passes = 2});
}

TEST(Degenerate_input, SizesFarBelowTheMeshSize) {
  // Size 1e-4 on a mesh of size 0.5: a pass splits an edge at most once, so
  // a pass limit keeps the run small; every pass must stay valid.
  const Grid_options o{.n = 2, .subdomains = 2};
  Mesh_data after;
  const Adapt_report report =
      adapt_checked(make_grid(o), [](const Vector_3&) { return Metric_3::isotropic(1e-4); },
                    {.max_passes = 2, .optimization_passes = 1}, &after);
  EXPECT_GT(report.total.splits, 0u);
  // Anisotropic too: 1e-4 across, 0.3 along.
  adapt_checked(make_grid(o), [](const Vector_3&) { return Metric_3::diagonal(0.3, 0.3, 1e-4); },
                {.max_passes = 2, .optimization_passes = 1});
}

TEST(Degenerate_input, SizesFarAboveTheMeshSize) {
  // Size 100 on a mesh of size 1/4: collapse everything that can go; the
  // corners, ridges and planar patches stay.
  const Grid_options o{.n = 4, .subdomains = 2, .jitter = 0.2, .ridge_refs = true};
  Mesh_data after;
  const Adapt_report report =
      adapt_checked(make_grid(o), [](const Vector_3&) { return Metric_3::isotropic(100.0); }, {.max_passes = 6}, &after);
  EXPECT_GT(report.total.collapses, 0u);
  EXPECT_LT(after.tetrahedra.size(), make_grid(o).tetrahedra.size());
  EXPECT_TRUE(on_patch_planes(after, o));
  // And 1e6, anisotropic.
  adapt_checked(make_grid(o), [](const Vector_3&) { return Metric_3::diagonal(1e6, 1e5, 1e4); }, {.max_passes = 4});
}

TEST(Degenerate_input, ConstantMetric) {
  const Grid_options o{.n = 3, .subdomains = 2, .jitter = 0.3};
  const Matrix_3 R = (Eigen::AngleAxisd(0.4, Vector_3::UnitZ()) * Eigen::AngleAxisd(0.3, Vector_3::UnitX())).toRotationMatrix();
  const Metric_3 m = Metric_3::from_sizes(R, Vector_3(0.3, 0.2, 0.05));
  adapt_checked(make_grid(o), [m](const Vector_3&) { return m; }, {.max_passes = 3, .optimization_passes = 2});
  adapt_checked(make_grid(o), [](const Vector_3&) { return Metric_3::isotropic(1.0 / 3.0); }, {.max_passes = 3});
  // With gradation and bounds that change nothing in a constant field.
  adapt_checked(make_grid(o), [m](const Vector_3&) { return m; },
                {.max_passes = 2, .optimization_passes = 1, .hgrad = 1.3, .hmin = 1e-3, .hmax = 10});
}

TEST(Degenerate_input, FieldWithAnEmptyRegion) {
  // u = 10 max(0, x − 0.5)³ is flat for x <= 0.5: its Hessian vanishes there,
  // the Lp metric sits at its eigenvalue floor and the sizes end at hmax;
  // the other half is refined. Adapted through the metric on its background mesh.
  const Grid_options o{.n = 4, .subdomains = 2, .jitter = 0.2};
  const Mesh_data grid = make_grid(o);
  std::vector<double> u;
  for (const auto& x : grid.points) u.push_back(10.0 * std::pow(std::max(0.0, x[0] - 0.5), 3));
  Lp_parameters q;
  q.complexity = 300;
  q.hmax = 0.5;
  const std::vector<Metric_3> metrics = lp_metric(grid, u, q);
  for (std::size_t v = 0; v < grid.points.size(); ++v)
    if (grid.points[v][0] < 0.01) {
      EXPECT_NEAR(metrics[v].sizes().maxCoeff(), 0.5, 1e-9) << v;
    }
  const Background_metric_field field(grid, metrics);
  Mesh_data after;
  adapt_checked(grid, [&field](const Vector_3& p) { return field.interpolate(p, {}, {}); }, {.max_passes = 4}, &after);
  std::size_t flat = 0, curved = 0;
  for (const auto& t : after.tetrahedra) {
    double x = 0.0;
    for (Index v : t) x += 0.25 * after.points[v][0];
    (x < 0.5 ? flat : curved) += 1;
  }
  EXPECT_GT(curved, 2 * flat) << flat << " tets in the flat half, " << curved << " in the other";
}

}  // namespace
