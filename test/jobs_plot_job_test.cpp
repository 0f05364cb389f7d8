// Tests of jobs/plot_job.h: the cut plane and window texts (every refusal
// names what was given), and the three SVG files written.
#include <Anisotropic_remeshing_3/io/medit.h>
#include <Anisotropic_remeshing_3/jobs/plot_job.h>
#include <gtest/gtest.h>

#include <string>

#include "test_files.h"
#include "test_meshes.h"

namespace {

using namespace Anisotropic_remeshing_3;

class PlotJob : public ar3_test::Temp_dir_test {};

TEST_F(PlotJob, ParsesTheCutPlaneAndTheWindow) {
  EXPECT_EQ(jobs::parse_cut_plane("y=0.25"), std::make_pair(1, 0.25));
  EXPECT_EQ(jobs::parse_cut_plane("z=-1e-3"), std::make_pair(2, -1e-3));
  for (const char* bad : {"w=1", "x0.5", "x=", "x=abc", "x=1;"})
    EXPECT_THROW(jobs::parse_cut_plane(bad), Request_error) << bad;
  EXPECT_EQ(jobs::parse_window("0,1,-2,2.5"), (std::array<double, 4>{0, 1, -2, 2.5}));
  for (const char* bad : {"0,1,2", "0,1,2,3,4", "1,0,0,1", "0,1,1,1", "a,b,c,d", "0;1;0;1"})
    EXPECT_THROW(jobs::parse_window(bad), Request_error) << bad;
}

TEST_F(PlotJob, WritesThreeSvgFiles) {
  io::write_mesh(path("m.mesh"), ar3_test::make_grid({.n = 2}));
  EXPECT_THROW(run_plot_job({.mesh = path("m.mesh")}), Request_error);  // no prefix
  const std::string said = run_plot_job({.mesh = path("m.mesh"), .cut = "x=0.5", .prefix = path("p")});
  for (const char* suffix : {"-quality.svg", "-length.svg", "-cut.svg"}) {
    EXPECT_NE(said.find("wrote " + path("p") + suffix), std::string::npos);
    EXPECT_EQ(ar3_test::slurp(path(std::string("p") + suffix)).rfind("<svg", 0), 0u) << suffix;
  }
}

}  // namespace
