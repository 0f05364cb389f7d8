// Tests of jobs/metric_source.h: where a job's metric comes from (its checks,
// the metric at the vertices from a file, a UGAWG case or the identity, the
// scale) and the output checks every job shares.
#include <Anisotropic_remeshing_3/io/medit.h>
#include <Anisotropic_remeshing_3/jobs/metric_source.h>
#include <gtest/gtest.h>

#include <string>

#include "test_files.h"
#include "test_meshes.h"

namespace {

using namespace Anisotropic_remeshing_3;

std::string metric_source_refusal(const Metric_source& m) {
  try {
    check_metric_source(m);
  } catch (const Request_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

class MetricSource : public ar3_test::Temp_dir_test {};

TEST_F(MetricSource, RefusesTwoSourcesAnUnknownCaseAndABadScale) {
  EXPECT_EQ(metric_source_refusal({.solution_path = "m.sol", .ugawg_case = "linear"}),
            "give --metric or --ugawg, not both");
  EXPECT_NE(metric_source_refusal({.ugawg_case = "polar-3"}).find("--ugawg: "), std::string::npos);
  EXPECT_EQ(metric_source_refusal({.scale = 0.0}), "--metric-scale must be a positive number");
  EXPECT_EQ(metric_source_refusal({.scale = std::numeric_limits<double>::infinity()}),
            "--metric-scale must be a positive number");
  EXPECT_NO_THROW(check_metric_source({.ugawg_case = "polar-2", .scale = 2.0}));
}

TEST_F(MetricSource, GivesTheMetricAtEveryVertex) {
  const Mesh_data mesh = ar3_test::make_grid({.n = 2});
  // The identity without a source.
  for (const Metric_3& m : vertex_metrics({}, mesh)) EXPECT_EQ(m.matrix(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(Metric_source{}.description(), "identity (Euclidean lengths)");
  // A UGAWG case, scaled: S x the case's metric at the vertex.
  const auto linear = vertex_metrics({.ugawg_case = "linear", .scale = 3.0}, mesh);
  ASSERT_EQ(linear.size(), mesh.points.size());
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    const auto& q = mesh.points[v];
    const Eigen::Matrix3d expected = 3.0 * ugawg::by_name("linear")(Vector_3(q[0], q[1], q[2])).matrix();
    EXPECT_LE((linear[v].matrix() - expected).norm(), 1e-12 * expected.norm());
  }
  // A file: read, size-checked, scaled (sizes h / sqrt(S)).
  io::write_solution(path("m.sol"), to_solution(std::vector<Metric_3>(mesh.points.size(), Metric_3::isotropic(0.5))));
  const auto from_file = vertex_metrics({.solution_path = path("m.sol"), .scale = 4.0}, mesh);
  EXPECT_NEAR(from_file[0].matrix()(0, 0), 4.0 / 0.25, 1e-12);
  const Mesh_data bigger = ar3_test::make_grid({.n = 3});
  EXPECT_NE(ar3_test::error_of([&] { vertex_metrics({.solution_path = path("m.sol")}, bigger); }).find("vertices"),
            std::string::npos);
}

TEST_F(MetricSource, OutputChecksNameTheFile) {
  EXPECT_THROW(jobs::check_mesh_output("out.txt"), Request_error);
  EXPECT_NO_THROW(jobs::check_mesh_output("out.meshb"));
  EXPECT_NE(ar3_test::error_of([&] {
              jobs::check_output_folder(path("no/such/out.mesh"));
            }).find("the folder does not exist"),
            std::string::npos);
  EXPECT_TRUE(jobs::same_path(path("a.mesh"), path("./a.mesh")));
  EXPECT_FALSE(jobs::same_path(path("a.mesh"), ""));
  EXPECT_THROW(jobs::check_distinct_outputs({path("a.mesh"), "", path("b.sol"), path("./a.mesh")}), Request_error);
  EXPECT_NO_THROW(jobs::check_distinct_outputs({path("a.mesh"), "", path("b.sol")}));
}

}  // namespace
