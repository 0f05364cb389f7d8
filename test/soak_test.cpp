// Soak test of adapt.h: many small adaptations, each with a random initial
// mesh, a random smooth metric field and random parameters, the mesh checked
// after every pass (Adapt_parameters::validator with validate_each_pass) and
// at the end. stress_test.cpp runs 100 larger cases of one kind of field at
// fixed parameters; this one runs many more, smaller ones, and varies what
// stress_test keeps fixed: the mesh (grid size, points moved, 1 to 3
// subdomains, feature lines), the field and every parameter of adapt() that
// a user sets (hgrad, max_passes, optimization_passes, hmin, hmax).
//
// Each run draws, from its own seed (run r: seed 7000 + r, so a failing run
// can be replayed alone with AR3_SOAK_FIRST=r AR3_SOAK_RUNS=1):
//   - the mesh: make_grid of test_meshes.h with n = 2 or 3 cubes per axis,
//     1 to n slabs of subdomains, the points moved inside their planes by
//     up to 0.35 of a cell (so "random interior points"), the 12 cube edges
//     as feature lines or not;
//   - the field: a frame rotating smoothly with position (axis and angle
//     linear in position), two sizes in [0.15, 0.6] varying exponentially
//     with position, the third one divided by an anisotropy that reaches a
//     random A0 in [1, 1e4] (log-uniform) at a random centre and falls off
//     as a Gaussian of random radius 0.1 .. 0.4;
//   - the parameters: max_passes 1 to 3, optimization_passes 0 to 2, hgrad
//     off or in [1.1, 3], hmin off or in [1e-4, 0.05], hmax off or in
//     [0.2, 2].
// Checked after every pass and at the end: the validity oracle
// (check_validity: every tet positive by the exact predicate, conformity,
// boundary triangles, manifold boundary), the patch ids and the area of
// every patch, the volume of every subdomain (all planar) to 1e-12
// relative; at the end also the mesh's own records (consistent()), every
// boundary point on its patch's plane, and the lengths of the feature lines.
//
// Count: AR3_SOAK_RUNS (environment) when set; otherwise 1000 when built
// with optimization (__OPTIMIZE__, the Release build), 50 without it (the
// Debug ASan+UBSan build, where a run is ~75x slower). AR3_SOAK_VERBOSE=1
// prints one line per run. Measured on the shared 2-core machine: Release,
// 1000 runs in 39 s of CPU (147 s of wall time at 26 % of a core), meshes up
// to ~7k tets; ASan+UBSan Debug, AR3_SOAK_RUNS=150 in 445 s of CPU (1049 s
// of wall time at 42 %), 0 failures, which is too close to CTest's 1200 s
// timeout on a loaded machine: hence 50 there.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "test_meshes.h"

namespace {

using namespace ar3_test;

#if defined(__OPTIMIZE__) && !defined(AR3_TEST_SANITIZED)  // the sanitizer pass (-O1) runs the small size
constexpr int default_runs = 1000;
#else
constexpr int default_runs = 50;  // unoptimized (Debug, sanitizers): ~3 s of CPU per run
#endif

int environment_integer(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return fallback;
  return std::max(0, std::atoi(v));
}

/// The random smooth metric field of one run (see the top of the file).
struct Soak_field {
  explicit Soak_field(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto vector = [&](double scale) -> Vector_3 { return Vector_3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * scale; };
    axis0 = vector(2.0), axis_gradient = vector(2.0);
    angle0 = 2.0 * std::numbers::pi * u(rng), angle_gradient = vector(4.0);
    for (int k = 0; k < 2; ++k) size0[k] = 0.15 * std::pow(4.0, u(rng)), size_gradient[k] = vector(1.5);
    anisotropy = std::pow(1e4, u(rng));
    centre = Vector_3(u(rng), u(rng), u(rng));
    radius = 0.1 + 0.3 * u(rng);
  }
  Metric_3 operator()(const Vector_3& p) const {
    Vector_3 axis = axis0 + axis_gradient.cwiseProduct(p);
    if (axis.norm() < 1e-3) axis = Vector_3::UnitZ();
    const Matrix_3 R = Eigen::AngleAxisd(angle0 + angle_gradient.dot(p), axis.normalized()).toRotationMatrix();
    double h[2];
    for (int k = 0; k < 2; ++k) h[k] = std::clamp(size0[k] * std::exp(size_gradient[k].dot(p)), 0.15, 0.6);
    const double a = std::pow(anisotropy, std::exp(-(p - centre).squaredNorm() / (radius * radius)));
    return Metric_3::from_sizes(R, Vector_3(h[0], h[1], std::min(h[0], h[1]) / a));
  }
  Vector_3 axis0, axis_gradient, angle_gradient, size_gradient[2], centre;
  double angle0, size0[2], anisotropy, radius;
};

TEST(Soak, RandomMeshesFieldsAndParameters) {
  const int runs = environment_integer("AR3_SOAK_RUNS", default_runs);
  const int first = environment_integer("AR3_SOAK_FIRST", 0);
  const bool verbose = std::getenv("AR3_SOAK_VERBOSE") != nullptr;
  const auto start = std::chrono::steady_clock::now();
  std::size_t done = 0, failures = 0, passes = 0, splits = 0, collapses = 0, swaps = 0, moves = 0, largest = 0;
  double largest_anisotropy = 1.0;
  for (int run = first; run < first + runs; ++run) {
    std::mt19937 rng(7000u + unsigned(run));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    Grid_options o;
    o.n = pick(2, 3);
    o.subdomains = pick(1, o.n);
    o.jitter = 0.35 * u(rng);
    o.seed = unsigned(run) + 1;
    o.ridge_refs = u(rng) < 0.5;
    const Soak_field field(rng);
    Adapt_parameters p;
    p.max_passes = pick(1, 3);
    p.optimization_passes = pick(0, 2);
    p.hgrad = u(rng) < 0.5 ? 0.0 : 1.1 + 1.9 * u(rng);
    p.hmin = u(rng) < 0.5 ? 0.0 : 1e-4 * std::pow(500.0, u(rng));
    p.hmax = u(rng) < 0.5 ? std::numeric_limits<double>::infinity() : 0.2 + 1.8 * u(rng);
    p.validate_each_pass = true;
    largest_anisotropy = std::max(largest_anisotropy, field.anisotropy);
    const std::string what = "run " + std::to_string(run) + ": n " + std::to_string(o.n) + ", " +
                             std::to_string(o.subdomains) + " subdomain(s), jitter " + std::to_string(o.jitter) +
                             (o.ridge_refs ? ", ridges" : "") + ", anisotropy " + std::to_string(field.anisotropy) +
                             ", max_passes " + std::to_string(p.max_passes) + ", optimization_passes " +
                             std::to_string(p.optimization_passes) + ", hgrad " + std::to_string(p.hgrad) +
                             ", hmin " + std::to_string(p.hmin) + ", hmax " + std::to_string(p.hmax);
    SCOPED_TRACE(what);

    Tet_mesh_3 mesh(make_grid(o));
    const Mesh_data before = mesh.to_mesh_data();
    const Invariants invariants = Invariants::of(before);
    const auto features = feature_lengths(mesh);
    std::vector<std::string> problems;
    p.validator = checking_validator(mesh, invariants, problems);
    Adapt_report report;
    try {
      report = adapt(mesh, Analytic_metric_field(std::cref(field)), p);
    } catch (const std::exception& e) {
      problems.push_back(std::string("adapt threw: ") + e.what());
    }
    const Mesh_data after = mesh.to_mesh_data();
    auto check = [&](const ::testing::AssertionResult& r, const char* name) {
      if (!r) problems.push_back(std::string("end: ") + name + ": " + r.message());
    };
    check(valid_by_oracle(after), "validity");
    check(consistent(mesh), "consistency");
    check(kept(invariants, after), "invariants");
    check(on_patch_planes(after, o), "patch planes");
    const auto features_after = feature_lengths(mesh);
    for (const auto& [ref, length] : features)
      if (!features_after.count(ref) || relative_difference(features_after.at(ref), length) > 1e-12)
        problems.push_back("end: feature line " + std::to_string(ref) + " changed length");
    for (const std::string& problem : problems) ADD_FAILURE() << problem;
    ++done;
    failures += problems.empty() ? 0 : 1;
    passes += report.passes.size();
    splits += report.total.splits, collapses += report.total.collapses, swaps += report.total.swaps(),
        moves += report.total.moves;
    largest = std::max(largest, after.tetrahedra.size());
    if (verbose)
      std::cout << what << ": " << before.tetrahedra.size() << " -> " << after.tetrahedra.size() << " tets, "
                << report.passes.size() << " passes, " << report.seconds << " s" << (problems.empty() ? "" : " FAILED")
                << "\n";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t operations = splits + collapses + swaps + moves;
  std::cout << "soak: " << done << " runs, " << passes << " passes validated, " << operations << " operations ("
            << splits << " splits, " << collapses << " collapses, " << swaps << " swaps, " << moves << " moves), "
            << failures << " failures; largest mesh " << largest << " tets, largest anisotropy " << largest_anisotropy
            << ", " << seconds << " s\n";
  RecordProperty("runs", int(done));
  RecordProperty("operations", std::to_string(operations));
  RecordProperty("failures", int(failures));
  EXPECT_EQ(failures, 0u);
  EXPECT_EQ(done, std::size_t(runs));
}

}  // namespace
