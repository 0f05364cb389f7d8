// Tests of adaptive_loop.h: the loop returns a valid mesh with the field
// conserved at its vertices, the complexity it was asked for, an error that
// falls with N, the uniform comparison, a constant field, and bad input.
#include <Anisotropic_remeshing_3/adaptive_loop.h>
#include <Anisotropic_remeshing_3/io/read_write.h>

#include "test_meshes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace Anisotropic_remeshing_3;
using namespace ar3_test;

namespace {

Adaptive_loop_parameters loop_parameters(double complexity, int cycles) {
  Adaptive_loop_parameters q;
  q.lp.p = 2;
  q.lp.complexity = complexity;
  q.cycles = cycles;
  q.adapt.validate_each_pass = true;
  return q;
}

// The UGAWG starting mesh (64 vertices), as in the convergence study.
Mesh_data cube_linear_00() { return io::read_mesh(std::string(AR3_DATA_DIR) + "/cube-linear-00.mesh"); }

Loop_callbacks validating_callbacks(int* validations) {
  Loop_callbacks cb;
  cb.validator = [validations](int, int, const Tet_mesh_3& m) {
    ++*validations;
    ASSERT_TRUE(consistent(m));
  };
  return cb;
}

}  // namespace

TEST(AdaptiveLoop, ValidMeshFieldConservedComplexityKept) {
  const Mesh_data input = cube_linear_00();
  const Invariants before = Invariants::of(input);
  const Scalar_field_3 u = analytic_fields::tanh_plane();
  int validations = 0;
  std::vector<int> cycles_seen;
  Loop_callbacks cb = validating_callbacks(&validations);
  cb.on_cycle_end = [&](const Loop_cycle_report& r) { cycles_seen.push_back(r.cycle); };
  const Loop_result r = adaptive_loop(input, u, loop_parameters(300, 2), cb);

  EXPECT_TRUE(valid_by_oracle(r.mesh));
  EXPECT_TRUE(kept(before, r.mesh));  // patches, volumes, planes of the cube
  EXPECT_GT(validations, 3);
  EXPECT_EQ(cycles_seen, (std::vector<int>{1, 2}));
  ASSERT_EQ(r.cycles.size(), 2u);
  ASSERT_EQ(r.field.size(), r.mesh.points.size());
  ASSERT_EQ(r.metric.size(), r.mesh.points.size());
  // The field at the output vertices is u there, exactly.
  for (std::size_t v = 0; v < r.field.size(); ++v) ASSERT_EQ(r.field[v], u(vec(r.mesh.points[v])));
  for (const Metric_3& m : r.metric) ASSERT_TRUE(m.is_spd());
  for (const Loop_cycle_report& c : r.cycles) {
    // The metric has the target complexity on the mesh it was computed on (the
    // bounds are compensated), and about that on the adapted mesh (at this small
    // N the discrete metric of a coarse mesh moves by up to 15 %; the benchmark
    // shows 1 to 3 % at N >= 1000).
    EXPECT_NEAR(c.metric_complexity / 300.0, 1.0, 2e-3) << "cycle " << c.cycle;
    EXPECT_NEAR(c.adapted_complexity / 300.0, 1.0, 0.2) << "cycle " << c.cycle;
    EXPECT_GT(c.l2_error, 0.0);
    EXPECT_EQ(c.statistics.inverted_tets, 0u);
    EXPECT_EQ(c.vertices, c.statistics.vertices);
  }
  // The reported error is that of the returned mesh.
  EXPECT_DOUBLE_EQ(r.cycles.back().l2_error, interpolation_error(r.mesh, r.field, u).l2);
  EXPECT_EQ(r.cycles.back().vertices, r.mesh.points.size());
  // Later cycles see the shock: the error falls from the first cycle (on the coarse grid's metric).
  EXPECT_LT(r.cycles.back().l2_error, r.cycles.front().l2_error);
}

TEST(AdaptiveLoop, ErrorFallsWithComplexityFasterThanUniform) {
  const Mesh_data input = cube_linear_00();
  const Scalar_field_3 u = analytic_fields::tanh_plane();
  auto last = [&](double n, bool uniform, int cycles) {
    Adaptive_loop_parameters q = loop_parameters(n, cycles);
    q.adapt.validate_each_pass = false;
    q.uniform = uniform;
    return adaptive_loop(input, u, q).cycles.back();
  };
  // Two cycles each (the second sees the shock); small sizes: the test runs under the sanitizers too.
  const Loop_cycle_report small = last(100, false, 2), large = last(800, false, 2);
  // A uniform mesh needs no second cycle: its metric does not depend on u.
  const Loop_cycle_report uniform = last(800, true, 1);
  // Theory: error ∝ N^(−2/3), ×8 in N → ÷4. Asked: at least ÷2.5 here (coarse N).
  EXPECT_LT(large.l2_error, small.l2_error / 2.5);
  EXPECT_GT(double(large.vertices), 4.0 * double(small.vertices));
  // The uniform mesh of the same complexity is far worse on a shock.
  EXPECT_GT(uniform.l2_error, 10.0 * large.l2_error);
  EXPECT_NEAR(uniform.adapted_complexity / 800.0, 1.0, 0.05);
}

TEST(AdaptiveLoop, UniformMetricHasTheTargetComplexity) {
  const Mesh_data m = make_grid({.n = 3});
  const std::vector<Metric_3> metric = internal::uniform_metric(m, 1000.0);
  // h = (1 / 1000)^(1/3) = 0.1 on the unit cube.
  EXPECT_NEAR(metric[0].eigen().values[0], 100.0, 1e-9);
  EXPECT_NEAR(metric_complexity(m, metric), 1000.0, 1e-9);
}

TEST(AdaptiveLoop, ConstantFieldGivesTheCoarsestMesh) {
  // A zero Hessian: M = hmax⁻² I, not a division by zero; the loop coarsens.
  const Mesh_data input = make_grid({.n = 4});
  const Scalar_field_3 u{"constant", "3", [](const Vector_3&) { return 3.0; }};
  Adaptive_loop_parameters q = loop_parameters(1000, 1);
  q.lp.hmax = 0.5;
  const Loop_result r = adaptive_loop(input, u, q);
  EXPECT_TRUE(valid_by_oracle(r.mesh));
  EXPECT_LT(r.mesh.points.size(), input.points.size());
  for (const Metric_3& m : r.metric) EXPECT_NEAR(m.eigen().values.maxCoeff(), 4.0, 1e-9);
  EXPECT_LT(r.cycles[0].l2_error, 1e-12);
}

TEST(AdaptiveLoop, BadInputIsAnError) {
  const Mesh_data input = make_grid({.n = 2});
  const Scalar_field_3 u = analytic_fields::quadratic();
  EXPECT_THROW(adaptive_loop(input, u, loop_parameters(100, 0)), Error);
  Adaptive_loop_parameters q = loop_parameters(100, 1);
  q.lp.p = 0.5;
  EXPECT_THROW(adaptive_loop(input, u, q), Error);
  q = loop_parameters(-5, 1);
  EXPECT_THROW(adaptive_loop(input, u, q), Error);
  q = loop_parameters(0, 1);
  q.lp.error = 1e-3;
  q.uniform = true;  // a uniform mesh is defined by its complexity
  EXPECT_THROW(adaptive_loop(input, u, q), Error);
}

// The cycle's JSON (nlohmann-json): the keys in the order ar3's loop report
// and the scripts know, the adapt() report inside with its passes and rounds,
// NaN written as null (JSON has none), reals that read back exactly.
TEST(AdaptiveLoop, CycleJsonKeysNullsAndRoundTrip) {
  Loop_cycle_report r;
  r.cycle = 2;
  r.vertices = 64;
  r.l2_error = 0.1 + 0.2;
  r.linf_error = std::numeric_limits<double>::quiet_NaN();
  r.adapt.passes.resize(2);
  r.adapt.passes[1].pass = 1;
  r.adapt.passes[1].counts.splits = 7;
  r.adapt.rounds.resize(1);
  r.adapt.rounds[0].parts = 4;
  const std::string text = loop_cycle_json(r);
  const auto j = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"cycle", "input_vertices", "vertices", "tets", "target_complexity",
                                            "metric_complexity", "adapted_complexity", "l2_error", "linf_error",
                                            "transfer_error", "transfer_fallbacks", "seconds_metric", "seconds_adapt",
                                            "seconds_interpolate", "seconds_error", "statistics", "adapt"}))
      << text;
  EXPECT_EQ(j["cycle"], 2);
  EXPECT_EQ(j["l2_error"].get<double>(), 0.1 + 0.2);
  EXPECT_TRUE(j["linf_error"].is_null()) << text;
  EXPECT_EQ(j["statistics"]["vertices"], 0);
  const auto& a = j["adapt"];
  keys.clear();
  for (const auto& item : a.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"seconds", "converged", "gradation_sweeps", "first_relaxation", "total",
                                            "threads", "rounds", "passes"}))
      << text;
  ASSERT_EQ(a["passes"].size(), 2u);
  EXPECT_EQ(a["passes"][1]["pass"], 1);
  EXPECT_EQ(a["passes"][1]["counts"]["splits"], 7);
  EXPECT_EQ(a["rounds"][0]["parts"], 4);
  // The reports of several cycles: an array of the same objects.
  const std::vector<Adapt_report> reports{r.adapt, r.adapt};
  const auto all = nlohmann::ordered_json::parse(adapt_reports_json(reports));
  ASSERT_TRUE(all.is_array());
  EXPECT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1], a);
}
