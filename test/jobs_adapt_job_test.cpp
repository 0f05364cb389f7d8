// Tests of jobs/adapt_job.h, the request `ar3 adapt` runs: every combination
// check_adapt_job() refuses (a Request_error naming the options), the
// defaults it derives, the field make_metric_field() builds for each metric
// source (and how many cycles it allows), the size refusal before any work,
// and a whole job on a file: the outputs written, valid, the input untouched.
#include <Anisotropic_remeshing_3/io/medit.h>
#include <Anisotropic_remeshing_3/jobs/adapt_job.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "test_files.h"
#include "test_meshes.h"

namespace {

using namespace Anisotropic_remeshing_3;
using ar3_test::Temp_dir_test;

/// The message of the Request_error that check_adapt_job throws for `job` ("" and a failure if none).
std::string refusal_of(Adapt_job job) {
  try {
    check_adapt_job(job);
  } catch (const Request_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "check_adapt_job accepted the job";
  return "";
}

class AdaptJob : public Temp_dir_test {
 protected:
  /// A valid job: a 3 x 3 x 3 grid of the unit cube written to in.mesh, out.mesh beside it.
  Adapt_job job() {
    if (!std::filesystem::exists(path("in.mesh"))) io::write_mesh(path("in.mesh"), ar3_test::make_grid({.n = 3}));
    return Adapt_job{.input = path("in.mesh"), .output = path("out.mesh")};
  }
};

TEST_F(AdaptJob, RefusesCombinationsThatDoNotGoTogether) {
  auto with = [&](auto change) {
    Adapt_job j = job();
    change(j);
    return refusal_of(j);
  };
  EXPECT_NE(with([](Adapt_job& j) { j.output.clear(); }).find("missing -o OUT"), std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.metric = {.solution_path = "m.sol", .ugawg_case = "linear"}; }).find("not both"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.metric.ugawg_case = "linar"; }).find("--ugawg"), std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.metric.scale = -1.0; }).find("--metric-scale"), std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.metric.solution_path = "m.sol", j.cycles = 3; }).find("allows a single cycle"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.boundary_layer = true, j.metric.ugawg_case = "linear"; }).find("not --ugawg"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.boundary_layer = true, j.hausd = 0.01; }).find("give one of them"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.params.hmin = 0.5, j.params.hmax = 0.1; }).find("hmin <= hmax"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.params.keep_boundary = true, j.geometry = "g.geometry"; }).find("--nosurf"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.params.keep_boundary = true, j.hausd = 0.01; }).find("--nosurf"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.cad_curvature = true; }).find("needs --hausd"), std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) {
              j.hausd = 0.01, j.cad_curvature = true, j.geometry = "g.geometry";
            }).find("needs --geometry MODEL"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) {
              j.hausd = 0.01, j.quadric_fit = true, j.exact_curvature = true;
            }).find("give one of them"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.hausd = 0.01, j.exact_curvature = true; }).find("needs a --geometry"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.classification.ridge_angle_degrees = 190.0; }).find("--angle"),
            std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.field = "u.sol"; }).find("go together"), std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) { j.max_elements = 0.0; }).find("--max-elements"), std::string::npos);
  EXPECT_NE(with([](Adapt_job& j) {
              j.local_parameters = "l.txt", j.params.parts = 2;
            }).find("--local-parameters and --parts"),
            std::string::npos);
  EXPECT_NE(with([&](Adapt_job& j) { j.report = j.output; }).find("the report would overwrite"), std::string::npos);
  EXPECT_NE(with([&](Adapt_job& j) { j.field = "u.sol", j.field_output = j.output; }).find("--field-output"),
            std::string::npos);
  EXPECT_NE(with([&](Adapt_job& j) { j.output = path("out.txt"); }).find("unknown extension .txt"), std::string::npos);
  // An output over the input is an Error of the file layer (not a usage error).
  Adapt_job over = job();
  over.output = over.input;
  EXPECT_THROW(check_adapt_job(over), Error);
  // The same, allowed.
  over.overwrite = true;
  EXPECT_NO_THROW(check_adapt_job(over));
}

TEST_F(AdaptJob, DerivesTheDefaultsThatDependOnOtherValues) {
  Adapt_job surface_only = job();
  surface_only.hausd = 0.01;
  check_adapt_job(surface_only);
  EXPECT_EQ(surface_only.params.hgrad, 1.3);  // as mmg3d: the surface metric alone is graded into the volume
  Adapt_job given = job();
  given.hausd = 0.01, given.hgrad_given = true, given.params.hgrad = 0.0;
  check_adapt_job(given);
  EXPECT_EQ(given.params.hgrad, 0.0);
  Adapt_job with_volume = job();
  with_volume.hausd = 0.01, with_volume.metric.ugawg_case = "linear";
  check_adapt_job(with_volume);
  EXPECT_EQ(with_volume.params.hgrad, 0.0);
  EXPECT_EQ(jobs::solution_output(Adapt_job{.output = "a/out.mesh", .metric = {.solution_path = "m.solb"}}),
            "a/out.solb");
  EXPECT_EQ(jobs::solution_output(Adapt_job{.output = "out.vtu", .metric = {.solution_path = "m.sol"}}), "out.sol");
  EXPECT_EQ(jobs::solution_output(Adapt_job{.output = "out.vtu"}), "");
}

TEST_F(AdaptJob, BuildsTheFieldTheRequestAsksFor) {
  Adapt_job j = job();
  const Mesh_data input = io::read_mesh(j.input);
  const Tet_mesh_3 mesh(input);
  const Vector_3 p(0.3, 0.4, 0.5);
  {
    j.metric.ugawg_case = "linear", j.cycles = 3;
    const Job_metric_field f = make_metric_field(j, input, mesh, nullptr, nullptr);
    EXPECT_EQ(f.cycles, 3);
    const Metric_3 expected = ugawg::by_name("linear")(p), got = f.field.interpolate(p, {}, {});
    EXPECT_NEAR((got.matrix() - expected.matrix()).norm(), 0.0, 1e-12 * expected.matrix().norm());
  }
  {
    // A .sol at the vertices: located in the input, one cycle only; scaled by metric_scale.
    std::vector<Metric_3> m(input.points.size(), Metric_3::isotropic(0.25));
    io::write_solution(path("m.sol"), to_solution(m));
    Adapt_job s = job();
    s.metric = {.solution_path = path("m.sol"), .scale = 4.0};
    const Job_metric_field f = make_metric_field(s, input, mesh, nullptr, nullptr);
    EXPECT_EQ(f.cycles, 1);
    EXPECT_NEAR(f.field.interpolate(p, {}, {}).matrix()(0, 0), 4.0 / (0.25 * 0.25), 1e-9);
  }
  {
    // No metric: the identity.
    Adapt_job none = job();
    const Job_metric_field f = make_metric_field(none, input, mesh, nullptr, nullptr);
    EXPECT_NEAR((f.field.interpolate(p, {}, {}).matrix() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  }
  {
    // --hausd alone: hmax gets its default, a tenth of the bounding box's diagonal.
    Adapt_job h = job();
    h.hausd = 0.01;
    check_adapt_job(h);
    const Job_metric_field f = make_metric_field(h, input, mesh, nullptr, nullptr);
    EXPECT_NEAR(h.params.hmax, 0.1 * std::sqrt(3.0), 1e-12);
    EXPECT_NE(f.description.find("surface metric: Hausdorff tolerance 0.01"), std::string::npos);
    // The field holds its surface metric (nothing else is kept): on the
    // cube's flat faces and in its volume, hmax⁻² I.
    for (Index v : {Index(0), Index(input.points.size() / 2)}) {
      const Vector_3 x(input.points[v][0], input.points[v][1], input.points[v][2]);
      const Matrix_3 expected = Metric_3::isotropic(h.params.hmax).matrix();
      EXPECT_NEAR((metric_at_vertex(f.field, v, x).matrix() - expected).norm(), 0.0, 1e-9 * expected.norm()) << v;
    }
  }
}

TEST_F(AdaptJob, RefusesAMetricAskingForTooManyTetsBeforeAnyWork) {
  Adapt_job j = job();
  j.params.hmax = 0.01, j.max_elements = 1000;  // about 1.4e6 tets asked
  std::ostringstream log;
  const std::string message = ar3_test::error_of([&] { run_adapt_job(j, log); });
  EXPECT_NE(message.find("more than --max-elements 1e+03"), std::string::npos) << message;
  EXPECT_NE(message.find(j.input), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(j.output));
}

TEST_F(AdaptJob, RunsAndWritesAValidMeshAndItsMetric) {
  Adapt_job j = job();
  const std::string before = ar3_test::slurp(j.input);
  std::vector<Metric_3> m(io::read_mesh(j.input).points.size(), Metric_3::isotropic(0.25));
  io::write_solution(path("m.sol"), to_solution(m));
  j.metric.solution_path = path("m.sol");
  j.params.max_passes = 3, j.params.optimization_passes = 1;
  j.quiet = true;
  std::ostringstream log;
  const Adapt_job_result r = run_adapt_job(j, log);
  EXPECT_EQ(log.str(), "");  // quiet
  ASSERT_EQ(r.reports.size(), 1u);
  EXPECT_EQ(r.metric_name, path("m.sol"));
  EXPECT_EQ(r.solution_output, path("out.sol"));
  const Mesh_data out = io::read_mesh(j.output);
  EXPECT_TRUE(ar3_test::valid_by_oracle(out));
  EXPECT_EQ(out.points.size(), r.mesh.points.size());
  EXPECT_GT(out.points.size(), 64u);  // refined from h = 1/3 towards 0.25
  EXPECT_EQ(io::read_solution(r.solution_output).vertex_count, out.points.size());
  EXPECT_EQ(r.statistics.vertices, out.points.size());
  EXPECT_EQ(ar3_test::slurp(j.input), before);  // the input is untouched
  const std::string summary = adapt_job_summary(j, r);
  EXPECT_NE(summary.find("wrote " + j.output + " and " + r.solution_output), std::string::npos) << summary;
}

}  // namespace
