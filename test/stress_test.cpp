// Stress test of the engine: adapt() on many random smooth anisotropic metric
// fields, on the unit cube and on boxes of two or three subdomains, each run
// checked against the validity oracle and against what must be kept (the
// volume of every subdomain, every patch's area, the patch ids, the points of
// every patch on its plane, the feature lines' lengths).
//
// The fields: an orthonormal frame rotated by angles that are smooth
// functions of position (sums of sines of random frequency and phase); two
// sizes between 0.1 and 0.3 (random, varying smoothly); the third size their
// smaller one divided by an anisotropy that reaches a random A0 in [1, 1e3]
// (log-uniform) on a random plane and falls linearly (in the exponent) to 1
// at a random distance 0.02 .. 0.06 from it. With few passes (a pass splits
// an edge at most once) the runs stay small while the metrics stay extreme.
// Measured in Release on a 2-core machine: ~85 s for the 100 runs (largest
// mesh ~40k tets); sizes down to 0.05 took ~240 s, a band up to 0.15 wide
// with sizes down to 0.05 over 13 minutes.
//
// Count: 100 runs when built with optimization (__OPTIMIZE__); without it
// (the CI's Debug ASan+UBSan build) 4 runs: unoptimized with sanitizers a
// run is ~100× slower (10 runs took 640 s there), and the first 4 runs, the
// cube and boxes of 2 and 3 subdomains at anisotropies 4 .. 400, take ~70 s.
// See `run_count` below.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/predicates.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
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

#if defined(__OPTIMIZE__) && !defined(AR3_TEST_SANITIZED)  // the sanitizer pass (-O1) runs the small size
constexpr int run_count = 100;
#else
constexpr int run_count = 4;  // unoptimized (Debug, sanitizers): about 100× slower per run
#endif

/// A smooth random anisotropic metric field (see the top of the file).
struct Random_field {
  explicit Random_field(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double tau = 2.0 * std::numbers::pi;
    for (auto& a : angles)
      for (auto& w : a) w = {tau * u(rng), 1.0 + 4.0 * u(rng), tau * u(rng), 0.3 + 0.7 * u(rng)};
    for (auto& h : sizes) h = min_size * std::pow(max_size / min_size, u(rng));
    size_wave = {tau * u(rng), 1.0 + 3.0 * u(rng), tau * u(rng)};
    anisotropy = std::pow(1e3, u(rng));
    normal = Vector_3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    offset = normal.dot(Vector_3(0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng)));
    band = 0.02 + 0.04 * u(rng);
  }
  static constexpr double min_size = 0.1, max_size = 0.3;
  Metric_3 operator()(const Vector_3& p) const {
    auto wave = [&](const std::array<double, 4>& w) {
      // amplitude · sin(frequency · (direction(w0) · p) + phase)
      const Vector_3 d(std::cos(w[0]), std::sin(w[0]), std::cos(2.0 * w[0]));
      return w[3] * std::sin(w[1] * d.dot(p) + w[2]);
    };
    std::array<double, 3> theta;
    for (int k = 0; k < 3; ++k) theta[k] = wave(angles[k][0]) + wave(angles[k][1]);
    const Matrix_3 R = (Eigen::AngleAxisd(theta[0], Vector_3::UnitZ()) *
                        Eigen::AngleAxisd(theta[1], Vector_3::UnitY()) * Eigen::AngleAxisd(theta[2], Vector_3::UnitX()))
                           .toRotationMatrix();
    const double s = 1.0 + 0.25 * std::sin(size_wave[1] * (p[0] + p[1] + p[2]) + size_wave[2]);
    const double h1 = std::clamp(sizes[0] * s, min_size, max_size), h2 = std::clamp(sizes[1] / s, min_size, max_size);
    const double d = std::abs(normal.dot(p) - offset) / band;
    const double a = std::pow(anisotropy, std::max(0.0, 1.0 - d));  // A0 on the plane, 1 from `band` away
    return Metric_3::from_sizes(R, Vector_3(h1, h2, std::min(h1, h2) / a));
  }
  std::array<std::array<std::array<double, 4>, 2>, 3> angles;
  std::array<double, 2> sizes;
  std::array<double, 3> size_wave;
  double anisotropy, offset, band;
  Vector_3 normal;
};

TEST(Stress, RandomAnisotropicFieldsKeepTheMeshValid) {
  const auto start = std::chrono::steady_clock::now();
  std::size_t runs = 0, failures = 0, operations = 0, splits = 0, collapses = 0, swaps = 0, moves = 0;
  std::size_t largest = 0;
  double worst_anisotropy = 1.0;
  for (int run = 0; run < run_count; ++run) {
    // Even runs: the unit cube; odd runs: two or three subdomains.
    const Grid_options o{.n = 4, .subdomains = run % 2 == 0 ? 1 : 2 + (run / 2) % 2};
    const Random_field field(1000u + unsigned(run));
    worst_anisotropy = std::max(worst_anisotropy, field.anisotropy);
    SCOPED_TRACE("run " + std::to_string(run) + ": " + std::to_string(o.subdomains) + " subdomain(s), anisotropy " +
                 std::to_string(field.anisotropy));
    Tet_mesh_3 mesh(make_grid(o));
    const Mesh_data before = mesh.to_mesh_data();
    const Invariants invariants = Invariants::of(before);
    const auto features = feature_lengths(mesh);
    Adapt_report report;
    bool ok = true;
    try {
      report = adapt(mesh, Analytic_metric_field(std::cref(field)), {.max_passes = 4, .optimization_passes = 1});
    } catch (const std::exception& e) {
      ADD_FAILURE() << "adapt threw: " << e.what();
      ok = false;
    }
    const Mesh_data after = mesh.to_mesh_data();
    auto check = [&](const ::testing::AssertionResult& r) {
      EXPECT_TRUE(r);
      ok = ok && bool(r);
    };
    check(valid_by_oracle(after));
    check(consistent(mesh));
    check(kept(invariants, after));
    check(on_patch_planes(after, o));
    const auto features_after = feature_lengths(mesh);
    for (const auto& [ref, length] : features) {
      const bool same = features_after.count(ref) && relative_difference(features_after.at(ref), length) < 1e-12;
      EXPECT_TRUE(same) << "feature line " << ref;
      ok = ok && same;
    }
    ++runs;
    failures += ok ? 0 : 1;
    splits += report.total.splits, collapses += report.total.collapses, swaps += report.total.swaps(),
        moves += report.total.moves;
    largest = std::max(largest, after.tetrahedra.size());
    if (std::getenv("AR3_STRESS_VERBOSE"))  // one line per run
      std::cout << "run " << run << ": " << o.subdomains << " subdomain(s), sizes " << field.sizes[0] << ", "
                << field.sizes[1] << ", anisotropy " << field.anisotropy << ", band " << field.band << ": "
                << after.tetrahedra.size() << " tets, " << report.seconds << " s\n";
  }
  operations = splits + collapses + swaps + moves;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "stress: " << runs << " runs, " << operations << " operations (" << splits << " splits, " << collapses
            << " collapses, " << swaps << " swaps, " << moves << " moves), " << failures << " failures; largest mesh "
            << largest << " tets, largest anisotropy " << worst_anisotropy << ", " << seconds << " s\n";
  EXPECT_EQ(failures, 0u);
  EXPECT_EQ(runs, std::size_t(run_count));
}

}  // namespace
