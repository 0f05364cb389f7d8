// Anisotropic_remeshing_3 — the job of `ar3 plot`: the quality and edge-length
// histograms of a mesh file in a metric and a cut of it by a plane, as three
// SVG files (plot.h).
//
//   run_plot_job({.mesh = "out.mesh", .cut = "z=0.5", .prefix = "figures/out"});
#ifndef ANISOTROPIC_REMESHING_3_JOBS_PLOT_JOB_H
#define ANISOTROPIC_REMESHING_3_JOBS_PLOT_JOB_H

#include <Anisotropic_remeshing_3/jobs/metric_source.h>
#include <Anisotropic_remeshing_3/plot.h>
#include <Anisotropic_remeshing_3/statistics.h>

#include <array>
#include <charconv>
#include <filesystem>
#include <optional>
#include <string>

namespace Anisotropic_remeshing_3 {

/// What `ar3 plot` is asked.
struct Plot_job {
  std::string mesh{};
  Metric_source metric{};
  std::string cut = "z=0.5";  ///< the cutting plane: x=VALUE, y=VALUE or z=VALUE
  std::string window{};       ///< a zoom of the cut, "U0,U1,V0,V1" (the plane's two other coordinates), or empty
  std::string prefix{};       ///< PREFIX-quality.svg, PREFIX-length.svg, PREFIX-cut.svg
};

namespace jobs {

/// "x=0.5" -> (axis 0, 0.5); a Request_error naming the text otherwise.
inline std::pair<int, double> parse_cut_plane(const std::string& cut) {
  double value = 0.0;
  if (cut.size() < 3 || cut[1] != '=' || (cut[0] != 'x' && cut[0] != 'y' && cut[0] != 'z'))
    throw Request_error("--cut: expected x=VALUE, y=VALUE or z=VALUE, got '" + cut + "'");
  auto [end, ec] = std::from_chars(cut.data() + 2, cut.data() + cut.size(), value);
  if (ec != std::errc() || end != cut.data() + cut.size())
    throw Request_error("--cut: '" + cut.substr(2) + "' is not a number");
  return {cut[0] - 'x', value};
}

/// "U0,U1,V0,V1" -> the four numbers, U0 < U1 and V0 < V1.
inline std::array<double, 4> parse_window(const std::string& w) {
  std::array<double, 4> x{};
  const char *s = w.data(), *end = w.data() + w.size();
  for (int i = 0; i < 4; ++i, ++s) {
    auto [next, ec] = std::from_chars(s, end, x[i]);
    if (ec != std::errc() || (i < 3 && (next == end || *next != ',')) || (i == 3 && next != end))
      throw Request_error("--window: expected U0,U1,V0,V1 (four numbers), got '" + w + "'");
    s = next;
  }
  if (!(x[1] > x[0]) || !(x[3] > x[2])) throw Request_error("--window: need U0 < U1 and V0 < V1, got '" + w + "'");
  return x;
}

}  // namespace jobs

/// Checks, reads and writes the three SVG files; returns their names, a line each.
inline std::string run_plot_job(const Plot_job& job) {
  namespace fs = std::filesystem;
  if (job.prefix.empty()) throw Request_error("missing -o PREFIX");
  check_metric_source(job.metric);
  const auto [axis, value] = jobs::parse_cut_plane(job.cut);
  std::optional<std::array<double, 4>> window;
  if (!job.window.empty()) window = jobs::parse_window(job.window);
  const std::string outputs[3] = {job.prefix + "-quality.svg", job.prefix + "-length.svg", job.prefix + "-cut.svg"};
  for (const std::string& o : outputs) io::check_not_same_file(job.mesh, o), jobs::check_output_folder(o);
  const Mesh_data mesh = io::read_mesh(job.mesh);
  const std::vector<Metric_3> metrics = vertex_metrics(job.metric, mesh);
  const Mesh_statistics stats = compute_statistics(mesh, metrics);
  const std::string& sol = job.metric.solution_path;
  const std::string title = fs::path(job.mesh).filename().string() + " (metric: " +
                            (sol.empty() ? job.metric.description() : fs::path(sol).filename().string()) + ")";
  write_text_file(outputs[0], quality_histogram_svg(stats, title));
  write_text_file(outputs[1], length_histogram_svg(stats, title));
  write_text_file(outputs[2], cut_svg(mesh, metrics, axis, value, title, window));
  return "wrote " + outputs[0] + "\nwrote " + outputs[1] + "\nwrote " + outputs[2] + "\n";
}

}  // namespace Anisotropic_remeshing_3

#endif
