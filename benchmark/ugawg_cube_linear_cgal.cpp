// The UGAWG cube/linear protocol on both backends in one run: six cycles of
// adapt_cycles() (progress.h) from data/cube-linear-00.mesh with the analytic
// linear metric and the default parameters, once on Tet_mesh_3 and once in
// place on a CGAL Remeshing_triangulation_3 built from the same file.
//
//   ugawg_cube_linear_cgal [--input MESH] [--cycles N] [--json OUT.json] [--quiet]
//
// Per backend: wall time (building the mesh + the cycles), peak resident
// memory during that backend's run (VmHWM, reset between runs through
// /proc/self/clear_refs after malloc_trim; it includes the process's baseline,
// reported as rss_before_mb), vertices, tets, and the UGAWG statistics of the
// result (statistics.h compute_statistics: unit-edge share, min/mean
// quality); and the checks: the library's validity check (exact orientation,
// conformity), the six sides of the cube (patch ids, areas, points on their
// plane) and the volume kept, and for the CGAL backend the triangulation itself
// (Triangulation_3::is_valid and the orientation of every finite cell).
// The speed ratio is the CGAL backend's wall time over Tet_mesh_3's.
// Exits non-zero when a check fails.
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/backends/CGAL_triangulation_3.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>

#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Tr = CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K>;

namespace {

/// Peak resident set (kB) since the last reset_peak_memory(), from /proc.
long peak_memory_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}
long current_memory_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}
bool reset_peak_memory() {
  malloc_trim(0);  // give the previous backend's freed memory back first
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  return bool(out);
}

struct Result {
  std::string backend;
  double wall_seconds = 0.0, build_seconds = 0.0;
  std::vector<double> cycle_seconds;
  long peak_kb = 0, baseline_kb = 0;
  ar3::Mesh_statistics stats;
  bool valid = false, boundary_kept = false, triangulation_valid = true;
  std::string notes;
};

/// The six sides: ids 1..6, each on one plane x, y or z = 0 or 1 exactly,
/// each of area 1; the volume 1.
bool cube_boundary_kept(const ar3::Mesh_data& d, std::string& why) {
  std::map<int, std::array<std::set<double>, 3>> values;
  std::map<int, double> area;
  for (std::size_t f = 0; f < d.triangles.size(); ++f) {
    const auto& t = d.triangles[f];
    for (ar3::Index v : t)
      for (int k = 0; k < 3; ++k) values[d.triangle_refs[f]][k].insert(d.points[v][k]);
    const ar3::Vector_3 a(d.points[t[0]][0], d.points[t[0]][1], d.points[t[0]][2]);
    const ar3::Vector_3 b(d.points[t[1]][0], d.points[t[1]][1], d.points[t[1]][2]);
    const ar3::Vector_3 c(d.points[t[2]][0], d.points[t[2]][1], d.points[t[2]][2]);
    area[d.triangle_refs[f]] += 0.5 * (b - a).cross(c - a).norm();
  }
  if (values.size() != 6) return why = std::to_string(values.size()) + " patches", false;
  for (const auto& [id, per_axis] : values) {
    bool planar = false;
    for (int k = 0; k < 3; ++k)
      if (per_axis[k].size() == 1 && (*per_axis[k].begin() == 0.0 || *per_axis[k].begin() == 1.0)) planar = true;
    if (!planar) return why = "patch " + std::to_string(id) + " not on a cube face", false;
    if (std::abs(area[id] - 1.0) > 1e-12) return why = "patch " + std::to_string(id) + " area changed", false;
  }
  return true;
}

template <class Mesh>
void measure(Mesh& mesh, int cycles, bool quiet, Result& r, std::chrono::steady_clock::time_point start) {
  const ar3::Analytic_metric_field field(ar3::ugawg::linear);
  std::vector<ar3::Metric_3> metrics;
  ar3::Cycle_callbacks cb;
  if (!quiet) cb.on_pass = [](int c, const ar3::Pass_report& p) { std::cout << ar3::pass_line(p, c) << std::endl; };
  auto last = std::chrono::steady_clock::now();
  cb.on_cycle_end = [&](int, const ar3::Adapt_report&) {
    const auto now = std::chrono::steady_clock::now();
    r.cycle_seconds.push_back(std::chrono::duration<double>(now - last).count());
    last = now;
  };
  if (!quiet) std::cout << r.backend << "\n" << ar3::pass_line_header(true) << std::endl;
  ar3::adapt_cycles(mesh, field, ar3::Adapt_parameters{}, cycles, cb, &metrics);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.peak_kb = peak_memory_kb();
  const ar3::Mesh_data d = mesh.to_mesh_data();
  r.stats = ar3::compute_statistics(d, metrics);
  const ar3::Validity_report v = ar3::check_validity(d);
  r.valid = v.valid() && std::abs(v.total_volume - 1.0) < 1e-12;
  if (!v.valid()) r.notes += v.summary();
  std::string why;
  r.boundary_kept = cube_boundary_kept(d, why);
  if (!r.boundary_kept) r.notes += "boundary: " + why + "; ";
}

std::string json_of(const Result& r) {
  using ar3::internal::progress::json_number;
  std::ostringstream o;
  o << "{\"backend\": \"" << r.backend << "\", \"wall_seconds\": " << json_number(r.wall_seconds)
    << ", \"build_seconds\": " << json_number(r.build_seconds) << ", \"cycle_seconds\": [";
  for (std::size_t i = 0; i < r.cycle_seconds.size(); ++i) o << (i ? ", " : "") << json_number(r.cycle_seconds[i]);
  o << "], \"peak_rss_mb\": " << json_number(r.peak_kb / 1024.0) << ", \"rss_before_mb\": " << json_number(r.baseline_kb / 1024.0)
    << ", \"vertices\": " << r.stats.vertices << ", \"tets\": " << r.stats.tets
    << ", \"unit_share\": " << json_number(r.stats.unit_share) << ", \"quality_min\": " << json_number(r.stats.quality_min)
    << ", \"quality_mean\": " << json_number(r.stats.quality_mean) << ", \"valid\": " << (r.valid ? "true" : "false")
    << ", \"boundary_kept\": " << (r.boundary_kept ? "true" : "false")
    << ", \"triangulation_valid\": " << (r.triangulation_valid ? "true" : "false") << ", \"statistics\": "
    << ar3::statistics_json(r.stats) << "}";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::string input = std::string(AR3_DATA_DIR) + "/cube-linear-00.mesh", json;
  int cycles = 6;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--input" && i + 1 < argc) input = argv[++i];
    else if (a == "--cycles" && i + 1 < argc) cycles = std::stoi(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json = argv[++i];
    else if (a == "--quiet") quiet = true;
    else {
      std::cerr << "usage: " << argv[0] << " [--input MESH] [--cycles N] [--json OUT.json] [--quiet]\n";
      return 2;
    }
  }
  try {
    const ar3::Mesh_data data = ar3::io::read_mesh(input);
    Result tm, cg;
    tm.backend = "Tet_mesh_3", cg.backend = "CGAL Remeshing_triangulation_3";
    {
      reset_peak_memory();
      tm.baseline_kb = current_memory_kb();
      const auto start = std::chrono::steady_clock::now();
      ar3::Tet_mesh_3 mesh(data);
      tm.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      measure(mesh, cycles, quiet, tm, start);
    }
    {
      reset_peak_memory();
      cg.baseline_kb = current_memory_kb();
      const auto start = std::chrono::steady_clock::now();
      Tr tr;
      ar3::build_triangulation(data, tr);
      ar3::Triangulation_3_mesh<Tr> mesh(tr);
      cg.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      measure(mesh, cycles, quiet, cg, start);
      // The result is in the triangulation: check it, and its domain read from it alone.
      std::string why;
      cg.triangulation_valid = ar3::is_valid_triangulation(tr, &why) && tr.number_of_finite_cells() == mesh.number_of_tets();
      const ar3::Mesh_data from_tr = ar3::triangulation_to_mesh_data(tr);
      const ar3::Validity_report v = ar3::check_validity(from_tr);
      std::string why_boundary;
      if (!v.valid() || !cube_boundary_kept(from_tr, why_boundary)) cg.triangulation_valid = false;
      if (!cg.triangulation_valid) cg.notes += "triangulation: " + why + " " + why_boundary + v.summary();
    }
    const double ratio = cg.wall_seconds / tm.wall_seconds;
    std::printf("\n%-32s %8s %8s %9s %7s %7s %8s %6s %6s %8s\n", "backend", "vertices", "tets", "unit %", "min Q",
                "mean Q", "wall s", "s/cyc6", "MB", "valid");
    for (const Result* r : {&tm, &cg})
      std::printf("%-32s %8zu %8zu %9.2f %7.3f %7.3f %8.2f %6.2f %6.1f %8s\n", r->backend.c_str(), r->stats.vertices,
                  r->stats.tets, 100 * r->stats.unit_share, r->stats.quality_min, r->stats.quality_mean,
                  r->wall_seconds, r->cycle_seconds.empty() ? 0.0 : r->cycle_seconds.back(), r->peak_kb / 1024.0,
                  r->valid && r->boundary_kept && r->triangulation_valid ? "yes" : "NO");
    std::printf("speed ratio (CGAL wall / Tet_mesh_3 wall): %.3f\n", ratio);
    for (const Result* r : {&tm, &cg})
      if (!r->notes.empty()) std::printf("%s: %s\n", r->backend.c_str(), r->notes.c_str());
    const std::string j = "{\"input\": \"" + input + "\", \"metric\": \"ugawg linear\", \"cycles\": " +
                          std::to_string(cycles) + ",\n \"runs\": [" + json_of(tm) + ",\n  " + json_of(cg) +
                          "],\n \"speed_ratio_cgal_over_tet_mesh_3\": " + ar3::internal::progress::json_number(ratio) +
                          "}\n";
    if (!json.empty()) std::ofstream(json) << j;
    const bool ok = tm.valid && tm.boundary_kept && cg.valid && cg.boundary_kept && cg.triangulation_valid;
    return ok ? 0 : 1;
  } catch (const ar3::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
