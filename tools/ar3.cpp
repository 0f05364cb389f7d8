// ar3 — the command line of Anisotropic_remeshing_3.
//
//   ar3 stats   MESH [--metric SOL | --ugawg CASE] [--json [FILE]]
//   ar3 check   MESH
//   ar3 convert IN OUT [--metric SOL | --ugawg CASE]
//   ar3 plot    MESH [--metric SOL | --ugawg CASE] [--cut x|y|z=VALUE] -o PREFIX
//   ar3 adapt   IN [--metric SOL | --ugawg CASE] -o OUT [options]   (also mmg3d's -in -sol -out -hmin -hmax -hgrad)
//   ar3 metric  MESH FIELD.sol --lp P (--complexity N | --error E) -o METRIC.sol
//   ar3 layers  IN --body IDS --h0 H --growth Q -o OUT
//   ar3 interpolate OLD.mesh OLD.sol NEW.mesh -o NEW.sol   (-o NEW.cgns: NEW with the fields)
//   ar3 loop    MESH --field NAME (--complexity N | --error E) [--cycles K] -o OUT
//   ar3 error   MESH --field NAME [--solution SOL]
//
// Thin on purpose: this file declares the options (parsed by CLI11), turns
// them into the library's requests (jobs/adapt_job.h, jobs/loop_job.h,
// jobs/metric_job.h, ...) and calls them; JSON reports go through
// nlohmann-json. The command-line reference is doc/ar3.md.
#include <Anisotropic_remeshing_3/jobs/adapt_job.h>
#include <Anisotropic_remeshing_3/jobs/distance_job.h>
#include <Anisotropic_remeshing_3/jobs/field_jobs.h>
#include <Anisotropic_remeshing_3/jobs/layers_job.h>
#include <Anisotropic_remeshing_3/jobs/loop_job.h>
#include <Anisotropic_remeshing_3/jobs/metric_job.h>
#include <Anisotropic_remeshing_3/jobs/plot_job.h>

#include <nlohmann/json.hpp>

#include "command_line.h"

#include <charconv>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;
namespace io = Anisotropic_remeshing_3::io;
using json = nlohmann::ordered_json;
using ar3::Request_error;
using ar3::text_format::lower_extension;

namespace {

using namespace ar3_cli;

// ============================================================================
// From options to the library's values
// ============================================================================

ar3::Metric_source metric_source(const Arguments& a) {
  if (a.has("--metric") && a.get("--metric").empty()) throw Request_error("--metric needs a file name");
  ar3::Metric_source m{a.get("--metric"), a.get("--ugawg"), a.finite("--metric-scale", 1.0)};
  ar3::check_metric_source(m);
  return m;
}

io::Write_options write_options(const Arguments& a) {
  return {.gmsh_binary = a.has("--gmsh-binary"),
          .vtu_binary = !a.has("--vtu-ascii"),
          .vtu_boundary_triangles = !a.has("--vtu-tets-only"),
          .prisms = a.has("--prisms")};
}

/// --lp, --complexity, --error, --hmin, --hmax, --hgrad (of `ar3 metric` and `ar3 loop`).
ar3::Lp_parameters lp_parameters(const Arguments& a) {
  return {.p = a.real("--lp", 2.0),
          .complexity = a.finite("--complexity", 0.0),
          .error = a.finite("--error", 0.0),
          .hmin = a.finite("--hmin", 0.0),
          .hmax = a.finite("--hmax", 0.0),
          .hgrad = a.finite("--hgrad", 0.0)};
}

/// --body IDS --h0 H --growth Q [--law L] [--layers K] (of `ar3 layers`, `ar3 columns`, --boundary-layer).
ar3::Boundary_layer_law boundary_layer_law(const Arguments& a, int default_layers) {
  for (const char* o : {"--body", "--h0", "--growth"}) a.required(o, o);
  const std::string kind = a.get("--law", "geometric");
  if (kind != "geometric" && kind != "exponential")
    throw Request_error("--law: geometric or exponential, got '" + kind + "'");
  ar3::Boundary_layer_law law;
  law.kind =
      kind == "geometric" ? ar3::Boundary_layer_law::Kind::geometric : ar3::Boundary_layer_law::Kind::exponential;
  law.h0 = a.finite("--h0", 0.0);
  law.growth = a.finite("--growth", 1.2);
  law.layers = a.integer("--layers", default_layers, 0);
  law.check();
  return law;
}

/// Writes a JSON document to FILE (atomically), `-` or empty: standard output.
void write_json(const std::string& file, const json& j) {
  if (file.empty() || file == "-")
    std::cout << j.dump(2) << "\n";
  else
    ar3::write_text_file(file, j.dump(2) + "\n");
}

// ============================================================================
// The commands
// ============================================================================

int run_stats(const Arguments& a) {
  const std::string path = a.positionals[0], file = a.get("--json");
  const ar3::Metric_source source = metric_source(a);
  const ar3::Mesh_data mesh = io::read_mesh(path);
  const ar3::Mesh_statistics stats = ar3::compute_statistics(mesh, ar3::vertex_metrics(source, mesh));
  const bool to_stdout = file.empty() || file == "-";
  for (const std::string& in : {path, source.solution_path})
    if (a.has("--json") && !to_stdout && !in.empty()) io::check_not_same_file(in, file);
  if (a.has("--json")) write_json(file, json::parse(ar3::statistics_json(stats)));
  if (a.has("--json") && to_stdout) return 0;
  std::cout << path << " (metric: " << source.description() << ")\n" << ar3::format_statistics(stats);
  return 0;
}

int run_check(const Arguments& a) {
  const std::string path = a.positionals[0];
  ar3::Validity_options options;
  options.max_reported_per_kind = std::size_t(a.integer("--max-per-kind", 0, 0));
  if (options.max_reported_per_kind == 0) options.max_reported_per_kind = std::numeric_limits<std::size_t>::max();
  const ar3::Validity_report report = ar3::check_validity(io::read_mesh(path), options);
  std::cout << path << ": " << report.summary();
  if (!report.valid())
    std::cout.flush(),
        std::cerr << "ar3: error: " << path << ": invalid tetrahedral mesh (the problems are listed above)\n";
  return report.valid() ? 0 : 1;
}

int run_convert(const Arguments& a) {
  const std::string in = a.positionals[0], out = a.positionals[1];
  const ar3::Metric_source source = metric_source(a);
  ar3::jobs::check_mesh_output(out);
  const bool vtu = lower_extension(out) == ".vtu";
  if (source.given() && !vtu)
    throw Request_error("--metric and --ugawg are only used when writing .vtu (the quality and metric data)");
  for (const std::string& i : {in, source.solution_path})
    if (!i.empty()) io::check_not_same_file(i, out);
  const ar3::Mesh_data mesh = io::read_mesh(in);
  ar3::jobs::write_mesh_for_users(out, mesh, vtu ? ar3::vertex_metrics(source, mesh) : std::vector<ar3::Metric_3>(),
                                  source.given(), write_options(a));
  std::cout << in << " -> " << out << ": " << mesh.points.size() << " vertices, " << mesh.tetrahedra.size()
            << " tetrahedra, " << mesh.triangles.size() << " triangles\n";
  return 0;
}

int run_plot(const Arguments& a) {
  if (a.has("--window") && a.get("--window").empty())
    throw Request_error("--window: expected U0,U1,V0,V1 (four numbers), got ''");
  std::cout << ar3::run_plot_job({.mesh = a.positionals[0],
                                  .metric = metric_source(a),
                                  .cut = a.get("--cut", "z=0.5"),
                                  .window = a.get("--window"),
                                  .prefix = a.required("-o", "-o PREFIX")});
  return 0;
}

int run_metric(const Arguments& a) {
  ar3::Metric_job job{.mesh = a.positionals[0],
                      .field = a.positionals.size() > 1 ? a.positionals[1] : "",
                      .output = a.required("-o", "-o METRIC.sol"),
                      .lp = lp_parameters(a),
                      .body = a.get("--body"),
                      .background = a.get("--background"),
                      .overwrite = a.has("--overwrite"),
                      .write = write_options(a)};
  if (a.has("--boundary-layer")) job.boundary_layer = boundary_layer_law(a, 0);
  for (const char* o : {"--h0", "--growth", "--law", "--layers"})
    if (a.has(o) && !job.boundary_layer) throw Request_error(std::string(o) + " is an option of --boundary-layer");
  std::cout << ar3::run_metric_job(job);
  return 0;
}

int run_layers(const Arguments& a) {
  ar3::Layers_job job{.input = a.positionals[0], .output = a.get("-o")};
  job.options.law = boundary_layer_law(a, 10);
  job.options.body = ar3::parse_patch_ids(a.get("--body"));
  job.options.hmax = a.finite("--hmax", 0.0);
  const std::string method = a.get("--method", "prisms");
  if (method != "prisms" && method != "paper") throw Request_error("--method: prisms or paper, got '" + method + "'");
  job.options.method = method == "prisms" ? ar3::Boundary_layer_method::prisms : ar3::Boundary_layer_method::paper;
  job.options.taper_stopped_columns = a.has("--taper");
  job.options.remesh_above = !a.has("--no-remesh-above");
  job.options.swap_every_layer = a.has("--swap-every-layer");
  job.overwrite = a.has("--overwrite"), job.write = write_options(a);
  const ar3::Layers_job_result r = ar3::run_layers_job(job);
  std::cout << r.summary;
  if (a.has("--json")) write_json(a.get("--json"), json::parse(r.json));
  return 0;
}

int run_columns(const Arguments& a) {
  const std::string in = a.positionals[0];
  const ar3::Boundary_layer_law law = boundary_layer_law(a, 10);
  const ar3::Tet_mesh_3 mesh(io::read_mesh(in));
  const double angle = a.finite("--angle", 15.0);
  const ar3::Wall_column_measures w =
      ar3::measure_wall_columns(mesh, ar3::parse_patch_ids(a.get("--body")), law, angle);
  std::cout << in << ": " << mesh.number_of_vertices() << " vertices, " << mesh.number_of_tets() << " tets; "
            << ar3::wall_column_summary(w, law, angle);
  if (a.has("--json"))
    write_json(a.get("--json"), {{"input", in},
                                 {"vertices", mesh.number_of_vertices()},
                                 {"tets", mesh.number_of_tets()},
                                 {"wall_columns", json::parse(ar3::wall_column_json(w))}});
  return 0;
}

int run_interpolate(const Arguments& a) {
  std::cout << ar3::run_interpolate_job({.old_mesh = a.positionals[0],
                                         .old_solution = a.positionals[1],
                                         .new_mesh = a.positionals[2],
                                         .output = a.get("-o"),
                                         .overwrite = a.has("--overwrite"),
                                         .write = write_options(a)});
  return 0;
}

int run_adapt(const Arguments& a) {
  ar3::Adapt_job job{.input = a.positionals[0], .output = a.get("-o"), .metric = metric_source(a)};
  job.cycles = a.integer("--cycles", 1, 1), job.boundary_layer = a.has("--boundary-layer");
  for (const char* o : {"--body", "--h0", "--growth", "--law", "--layers"})
    if (a.has(o) && !job.boundary_layer) throw Request_error(std::string(o) + " is an option of --boundary-layer");
  if (job.boundary_layer && job.metric.ugawg_case.empty())
    job.layer_law = boundary_layer_law(a, 10), job.body = a.get("--body");
  ar3::Adapt_parameters& p = job.params;
  p.max_passes = a.integer("--max-passes", p.max_passes, 0);
  p.hgrad = a.finite("--hgrad", p.hgrad);
  p.hmin = a.finite("--hmin", p.hmin);
  p.hmax = a.real("--hmax", p.hmax);
  job.hmin_given = a.has("--hmin"), job.hgrad_given = a.has("--hgrad");
  p.validate_each_pass = a.has("--validate-each-pass"), p.profile = a.has("--profile"),
  p.keep_boundary = a.has("--nosurf");
  p.threads = a.integer("--threads", 0, 0);  // 0: all cores
  p.parts = a.integer("--parts", 1, 0);      // 1 (default): the serial engine; 0: from the mesh and metric size
  p.max_vertex_ratio = a.finite("--max-vertex-ratio", 4.0);
  for (const char* o : {"--geometry", "--cad-association", "--local-parameters", "--json", "--field", "--field-output"})
    if (a.has(o) && a.get(o).empty()) throw Request_error(std::string(o) + " needs a file name");
  job.geometry = a.get("--geometry");
  if (a.has("--hausd")) {  // --hausd EPS, or --hausd input: the input surface's own deviation
    const std::string h = a.get("--hausd");
    double eps = 0.0;
    auto [end, ec] = std::from_chars(h.data(), h.data() + h.size(), eps);
    if (h != "input" && (ec != std::errc() || end != h.data() + h.size() || !(eps > 0.0) || !std::isfinite(eps)))
      throw Request_error("--hausd: expected a positive number or 'input', got '" + h + "'");
    job.hausd = eps;
  }
  job.exact_curvature = a.has("--exact-curvature"), job.cad_curvature = a.has("--cad-curvature");
  job.quadric_fit = a.has("--quadric-fit"), job.cad_association = a.get("--cad-association");
  job.surface_field = a.has("--surface-field");
  job.classification.ridge_angle_degrees = a.real("--angle", job.classification.ridge_angle_degrees);
  job.local_parameters = a.get("--local-parameters");
  job.field = a.get("--field"), job.field_output = a.get("--field-output"), job.report = a.get("--json");
  job.max_elements = a.real("--max-elements", job.max_elements);
  job.quiet = a.has("--quiet"), job.overwrite = a.has("--overwrite"), job.write = write_options(a);
  const ar3::Adapt_job_result r = ar3::run_adapt_job(job, std::cout);
  if (!job.report.empty()) {
    json j = {{"input", job.input}, {"metric", r.metric_name}, {"output", job.output}};
    if (!r.solution_output.empty()) j["output_metric"] = r.solution_output;
    j["cycles"] = json::parse(ar3::adapt_reports_json(r.reports)),
    j["statistics"] = json::parse(ar3::statistics_json(r.statistics));
    write_json(job.report, j);
  }
  std::cout << ar3::adapt_job_summary(job, r);
  return 0;
}

int run_loop(const Arguments& a) {
  ar3::Loop_job job;
  job.input = a.positionals[0], job.output = a.required("-o", "-o OUT"),
  job.field = a.required("--field", "--field NAME");
  job.metric_output = a.get("--metric-output"), job.report = a.get("--json");
  job.quiet = a.has("--quiet"), job.overwrite = a.has("--overwrite"), job.write = write_options(a);
  if (a.has("--json") && job.report.empty()) throw Request_error("--json needs a file name (REPORT)");
  ar3::Adaptive_loop_parameters& q = job.loop;
  q.lp = lp_parameters(a);
  q.cycles = a.integer("--cycles", 5, 1);
  q.uniform = a.has("--uniform");
  const std::string interpolation = a.get("--metric-interpolation", "background");
  if (interpolation != "background" && interpolation != "neighbours")
    throw Request_error("--metric-interpolation: expected background or neighbours, got '" + interpolation + "'");
  q.background_metric = interpolation == "background";
  q.adapt.max_passes = a.integer("--max-passes", q.adapt.max_passes, 0);
  q.adapt.validate_each_pass = a.has("--validate-each-pass");
  const ar3::Loop_job_result r = ar3::run_loop_job(job, std::cout);
  if (!job.report.empty()) {
    json cycles = json::array();
    for (const auto& c : r.loop.cycles) cycles.push_back(json::parse(ar3::loop_cycle_json(c)));
    write_json(job.report, {{"input", job.input},
                            {"field", r.field.name},
                            {"formula", r.field.formula},
                            {"metric", q.uniform ? "uniform" : "Lp"},
                            {"metric_interpolation", interpolation},
                            {"p", q.lp.p},
                            {"output", job.output},
                            {"cycles", cycles}});
  }
  std::cout << ar3::loop_job_summary(job, r);
  return 0;
}

int run_distance(const Arguments& a) {
  if (a.has("--json") && a.get("--json").empty()) throw Request_error("--json needs a file name");
  const ar3::Distance_job_result r =
      ar3::run_distance_job({.mesh = a.positionals[0], .geometry = a.get("--geometry"), .report = a.get("--json")});
  std::cout << r.text;
  if (a.has("--json")) write_json(a.get("--json"), json::parse(ar3::surface_distance_json(r.report)));
  return 0;
}

int run_error(const Arguments& a) {
  const ar3::Error_job_result r =
      ar3::run_error_job({.mesh = a.positionals[0], .field = a.get("--field"), .solution = a.get("--solution")});
  std::cout << r.text;
  if (!a.has("--json")) return 0;
  json j = {{"mesh", a.positionals[0]},       {"field", r.field.name},
            {"vertices", r.vertices},         {"tets", r.tets},
            {"volume", r.mesh_error.volume},  {"l2_error", r.mesh_error.l2},
            {"linf_error", r.mesh_error.linf}};
  if (r.solution_error)
    j["solution"] = a.get("--solution"), j["solution_vertex_difference"] = r.solution_vertex_difference,
    j["solution_l2_error"] = r.solution_error->l2;
  io::check_not_same_file(a.positionals[0], a.get("--json"));
  write_json(a.get("--json"), j);
  return 0;
}

// ============================================================================
// The command table
// ============================================================================

std::vector<Command> commands() {
  const Option metric =
      value({"--metric", "-sol"}, "SOL", "metric at the vertices (.sol/.solb: symmetric tensors, or scalar sizes)");
  const Option ugawg = value({"--ugawg"}, "CASE", "analytic UGAWG metric: linear, polar-1 or polar-2");
  const Option scale =
      value({"--metric-scale"}, "S", "multiply the metric by S > 0 (sizes / sqrt(S), complexity x S^1.5; default 1)");
  const Option help = flag({"--help", "-h"}, "show this help and exit");
  const Option overwrite = flag({"--overwrite"}, "allow an output to be the same file as an input");
  const Option prisms = flag({"--prisms"},
                             ".mesh/.meshb/.msh/.vtu output: the boundary layers' tets written as prisms\n"
                             "(io/prism_layers.h; a hybrid mesh, read back as tets with the layers frozen)");
  const std::vector<Option> writers = {
      flag({"--gmsh-binary"}, ".msh output: binary instead of ASCII"),
      flag({"--vtu-ascii"}, ".vtu output: ASCII instead of appended binary"),
      flag({"--vtu-triangles"}, ".vtu output: also write the boundary triangles as cells (the default)"),
      flag({"--vtu-tets-only"}, ".vtu output: the tetrahedra only, without the boundary triangles")};
  auto with = [](std::vector<Option> a, const std::vector<Option>& b) {
    return a.insert(a.end(), b.begin(), b.end()), a;
  };
  const std::vector<Option> law = {
      value({"--body"}, "IDS", "the body's patch ids, e.g. 7 or 1,2,7"),
      value({"--h0"}, "H", "the first layer's height, > 0"),
      value({"--growth"}, "Q",
            "the ratio q >= 1 (geometric law h0 q^k)\nor alpha >= 0 (exponential law h0 exp(alpha phi))"),
      value({"--law"}, "LAW", "geometric (default) or exponential"),
      value({"--layers"}, "K",
            "the number of layers (default 10; ar3 metric: no limit, the metric is off beyond\nthe K-th layer)")};
  const Option field = value({"--field"}, "NAME", "tanh-plane, spherical-shock, shear-layer or quadratic (required)");
  const Option hmin = value({"--hmin", "-hmin"}, "H", "smallest size (default: none)");
  const Option hmax = value({"--hmax", "-hmax"}, "H", "largest size (default: the bounding-box diagonal)");
  const Option hgrad = value({"--hgrad", "-hgrad"}, "B", "gradation of the metric, B > 1 (default: none)");
  const Option max_passes = value({"--max-passes"}, "N", "size passes per cycle at most (default 10)");
  const Option validate = flag({"--validate-each-pass"}, "run the full validity check after every pass (slow)");
  const Option lp = value({"--lp"}, "P", "the norm, P >= 1 or inf (default 2)");
  std::vector<Command> c;
  c.push_back({"stats",
               "UGAWG statistics of a mesh in a metric (text or JSON)",
               "ar3 stats MESH [--metric SOL | --ugawg CASE] [--json [FILE]]",
               "Prints the UGAWG statistics of MESH in a metric: counts, volume, edge lengths (share in\n"
               "[1/sqrt2, sqrt2]) and mean-ratio qualities with their histograms. Without a metric the\n"
               "identity is used (Euclidean lengths).",
               {"MESH"},
               {metric,
                ugawg,
                scale,
                {{"--json"},
                 Arity::optional_value,
                 "FILE",
                 "print the statistics as JSON instead of text (to FILE if given,\nthen the text goes to the "
                 "terminal); FILE is the next argument\n"
                 "unless it begins with '-' or names a mesh or solution file"},
                help},
               "",
               run_stats});
  c.push_back(
      {"check",
       "full validity check; exit status 1 if the mesh is invalid",
       "ar3 check MESH [--max-per-kind N]",
       "Full validity check of MESH: indices, exact orientation of every tetrahedron, duplicates,\n"
       "conformity, boundary triangles, manifold boundary, volumes. Prints every problem entity by\n"
       "entity (numbered from 1, as in mesh files) and a summary. Exit status 0 if the mesh is\nvalid, 1 if not.",
       {"MESH"},
       {value({"--max-per-kind"}, "N", "list at most N problems of each kind (default: all)"), help},
       "",
       run_check});
  c.push_back({"convert",
               "convert between .mesh .meshb .msh .ugrid .su2 .vtu",
               "ar3 convert IN OUT [--metric SOL | --ugawg CASE]",
               "Converts a mesh by extension: reads and writes .mesh .meshb .msh .ugrid (.b8.ugrid .lb8.ugrid,\n"
               "with the .mapbc beside it) .su2 .vtu (doc/formats.md).\n"
               "A .vtu also gets the cell data \"quality\" (UGAWG mean ratio in the metric, identity by\n"
               "default) and \"subdomain\", and the point data \"metric\" when a metric is given.",
               {"IN", "OUT"},
               with(with({metric, ugawg, scale}, writers), {prisms, help}),
               "",
               run_convert});
  c.push_back({"plot",
               "SVG histograms of quality and edge length, and a cut of the mesh",
               "ar3 plot MESH [--metric SOL | --ugawg CASE] [--cut x|y|z=VALUE] -o PREFIX",
               "Writes PREFIX-quality.svg (quality histogram), PREFIX-length.svg (edge length histogram)\n"
               "and PREFIX-cut.svg (the tetrahedra cut by a plane, colored by quality).",
               {"MESH"},
               {metric, ugawg, scale, value({"--cut"}, "AXIS=VALUE", "cutting plane of PREFIX-cut.svg (default z=0.5)"),
                value({"--window"}, "U0,U1,V0,V1", "zoom of the cut: the plane's two other coordinates, in order"),
                value({"-o", "--output"}, "PREFIX", "prefix of the three .svg files (required)"), help},
               "",
               run_plot});
  std::vector<Option> adapt_law;
  for (const Option& o : law) adapt_law.push_back({o.names, o.arity, o.metavar, "with --boundary-layer: " + o.help});
  c.push_back(
      {"adapt",
       "adapt a mesh to a metric field (mmg3d-like options)",
       "ar3 adapt IN [--metric SOL | --ugawg CASE] -o OUT [options]\n"
       "       ar3 adapt -in IN -sol SOL -out OUT [-hmin H] [-hmax H] [-hgrad B]   (mmg3d spellings)",
       "Adapts the tetrahedral mesh IN to a metric by local operations (split, collapse, swap, smooth)\n"
       "and writes OUT (.mesh .meshb .msh .ugrid .su2 .vtu). Prints a progress line per pass and the statistics\n"
       "of the result. The input is validated first. With --metric SOL the metric of the result is\n"
       "written beside OUT with SOL's extension (out.mesh -> out.sol). Without a metric, the identity\n"
       "bounded by --hmin/--hmax: --hmax 0.1 asks for a uniform mesh of size 0.1.",
       {"IN"},
       with(
           with(
               with({value({"-in"}, "IN", "the input mesh (mmg3d spelling of the positional IN)"), metric, ugawg, scale,
                     flag({"--boundary-layer"},
                          "the boundary-layer metric of eq. 11 (Section 3.4), evaluated exactly at every point by a\n"
                          "distance query to the body (--body, --h0, --growth, [--law, --layers]; with --metric SOL:\n"
                          "intersected with it): the metric route to boundary layers (doc/boundary_layers.md)")},
                    adapt_law),
               {value({"-o", "-out", "--output"}, "OUT", "the adapted mesh (required)"),
                value({"--hgrad", "-hgrad"}, "B", "gradation of the metric, B > 1 (default: none; B <= 1: none)"),
                value({"--hmin", "-hmin"}, "H", "smallest size allowed (default: none)"),
                value({"--hmax", "-hmax"}, "H", "largest size allowed (default: none)"),
                max_passes,
                value({"--max-elements"}, "N",
                      "refuse, before any work, a metric whose complexity asks for more than N tets\n"
                      "(default 5e7, about 20 GB at ~400 bytes per tet)"),
                value({"--max-vertex-ratio"}, "R",
                      "growth guard: stop growing when the mesh has more than R x the vertices its metric's\n"
                      "complexity predicts (2 per unit; default 4; 0: no guard)"),
                value({"--cycles"}, "N",
                      "adapt cycles (default 1); each evaluates the analytic metric at\n"
                      "the current vertices, then adapts: the UGAWG protocol (--ugawg only)"),
                value({"--json"}, "REPORT", "write the report of every pass and the final statistics as JSON"),
                value({"--field"}, "SOL",
                      "solution fields at the input vertices to carry along (linear interpolation)"),
                value({"--field-output"}, "FILE", "where the carried fields go (.sol/.solb), at the output vertices"),
                flag({"--quiet", "-q"}, "no progress lines (the final statistics are still printed)"),
                value({"--threads"}, "N",
                      "threads for the parts of --parts (default 0: all cores): N changes the time,\n"
                      "never the mesh (doc/parallel.md)"),
                value({"--parts"}, "K",
                      "parts of the first round (default 1: no parts, the serial engine; 0: from the mesh\n"
                      "and metric size only; experimental: the worst tet is below the serial one's)"),
                overwrite,
                validate,
                flag({"--profile"},
                     "time per phase (metric, collapse, split, swap, smooth, gradation, projection, validity), printed "
                     "and in --json"),
                value(
                    {"--geometry"}, "FILE",
                    "the true geometry of boundary patches: new and moved boundary points go on it.\n"
                    "FILE: the text format (lines 'patch ID plane|sphere|cylinder|cone|torus ...', doc/surfaces.md),\n"
                    "or a surface mesh (.stl: patch 1; .mesh/.meshb triangles, refs = patch ids),\n"
                    "or a CAD model (.step/.stp, .iges/.igs, .brep; OpenCASCADE): patches matched to faces "
                    "(doc/cad.md)"),
                value({"--local-parameters"}, "FILE",
                      "hmin, hmax and hausd per boundary patch, hmin and hmax per subdomain (as mmg3d's local\n"
                      "parameters), by number or by the name the mesh's format carries: lines such as\n"
                      "'patch wall hmax=0.01 hausd=0.001', 'subdomain 2 hmin=0.1' (doc/formats.md). A patch's\n"
                      "sizes bound the metric at its vertices, a subdomain's in its tets, in place of --hmin/--hmax;\n"
                      "a patch's hausd replaces --hausd EPS there (hausd entries need --hausd)"),
                value({"--hausd", "-hausd"}, "EPS",
                      "surface metric (eqs. 8-10; the geometry's curvatures, else a quadric fit) for a distance\n"
                      "EPS between the mesh and the surface,\n"
                      "intersected with the volume metric; 'input': the input surface's own deviation. Without\n"
                      "a volume metric, sizes away from the surface are hmax (default: bounding-box diagonal / 10)\n"
                      "and --hgrad defaults to 1.3. The surface metric's sizes are at least hmin (default:\n"
                      "bounding-box diagonal / 1000; --hmin overrides it) and never fitted across a ridge (--angle)"),
                flag({"--exact-curvature"},
                     "with --hausd and a --geometry of analytic surfaces or a CAD model: the surface\n"
                     "metric from the geometry's principal curvatures instead of the quadric fit\n"
                     "(the default with such a geometry)"),
                flag({"--quadric-fit"},
                     "with --hausd: the surface metric from the quadric fit of the mesh's own surface\n"
                     "even when the --geometry gives curvatures"),
                flag({"--surface-field"},
                     "with --hausd and a --geometry that gives curvatures: the surface metric evaluated\n"
                     "at each point from the geometry (graded over the distance to the surface), the\n"
                     "same field whatever the mesh, instead of its values at the input's vertices"),
                flag({"--cad-curvature"},
                     "with --hausd and a CAD --geometry: the CAD faces' principal curvatures\n"
                     "instead of the quadric fit"),
                value({"--cad-association"}, "FILE",
                      "with a CAD --geometry: write per boundary vertex its CAD face (u, v),\n"
                      "edge (t) or vertex (format in doc/cad.md)"),
                value({"--angle", "-ar"}, "DEG", "dihedral angle above which a boundary edge is a ridge (default 45)"),
                flag({"--nosurf", "-nosurf"}, "keep boundary vertices, edges and faces as they are")}),
           with(writers, {prisms, help})),
       "Outputs are written to a temporary file and renamed, so an interrupted run leaves no partial\n"
       "output under the requested name.",
       run_adapt});
  c.push_back(
      {"metric",
       "the Lp interpolation-error metric of solution fields (eq. 6)",
       "ar3 metric MESH FIELD.sol --lp P (--complexity N | --error E) [--hmin H] [--hmax H] [--hgrad B] -o METRIC.sol",
       "Recovers the Hessian of every scalar field of FIELD.sol (least squares on the vertex balls),\n"
       "makes the Lp metric of each (eq. 6), normalized to the complexity N or to the error E (eq. 7),\n"
       "intersects them, bounds sizes to [hmin, hmax], grades with B > 1, and writes METRIC.sol.",
       {"MESH", "FIELD"},
       with(with({lp, flag({"--boundary-layer"},
                           "the boundary-layer metric (eq. 11) of the body patches instead:\n"
                           "FIELD is then optional (its Lp metric is intersected with it)")},
                 adapt_law),
            {value({"--background"}, "SOL", "with --boundary-layer: intersect with this metric (.sol)"),
             value({"--complexity"}, "N", "target complexity (about half the vertex count)"),
             value({"--error"}, "E", "target interpolation error"), hmin, hmax, hgrad,
             value({"-o", "--output"}, "METRIC", "the metric file (.sol/.solb, required)"), overwrite, help}),
       "",
       run_metric,
       1});
  c.push_back({"layers",
               "add boundary layers on body patches, layer by layer (Section 4.2)",
               "ar3 layers IN --body IDS --h0 H --growth Q [--layers K] -o OUT",
               "Builds the distance map to the body patches IDS and, for K layers of heights h0 q^k, inserts\n"
               "at every body vertex a point at the layer height along the edge closest to grad phi, aligns\n"
               "it with grad phi and swaps edges to raise the quality in the boundary-layer metric. The\n"
               "mesh away from the body is kept. Columns stop (and are reported) where layers would collide\n"
               "or a point cannot be inserted without an invalid tet. Prints the figures of the layers.",
               {"IN"},
               with(law, {value({"--method"}, "M",
                                "prisms (default: the front advances, a sheet of prisms per layer)\n"
                                "or paper (a point per column on the edge going up, then edge removal)"),
                          value({"--hmax"}, "H",
                                "largest size of the boundary-layer metric (default: the bounding-box diagonal)"),
                          value({"-o", "--output"}, "OUT", "the mesh with its layers (required)"),
                          value({"--json"}, "REPORT", "also write the figures as JSON"), overwrite,
                          flag({"--taper"},
                               "the neighbours of a stopped column taper: at most one layer more per\n"
                               "front edge away from it (no step; shorter columns around each stop)"),
                          flag({"--no-remesh-above"},
                               "where pushing the mesh above does not make room for a layer, stop the\n"
                               "column instead of re-meshing the mesh above there"),
                          flag({"--swap-every-layer"},
                               "the edge swaps in the boundary-layer metric after every layer (default:\n"
                               "after the last: their flat tets would stop the next layer's columns)"),
                          prisms, writers[0], help}),
               "",
               run_layers});
  c.push_back({"columns",
               "measure the wall-aligned cells above body patches (any mesh: either boundary-layer route)",
               "ar3 columns IN --body IDS --h0 H --growth Q [--layers K]",
               "From every vertex of the body patches IDS, walks up the edges within --angle degrees of\n"
               "grad phi (the edge closest in angle at each step) below 1.2 times the layers' thickness,\n"
               "and prints how many such cells the columns have, the first cell's height and the vertices\n"
               "within the layers' thickness: the figures to compare `ar3 layers` with the metric route.",
               {"IN"},
               with(law, {value({"--angle"}, "DEG", "largest angle of a column edge to grad phi (default 15)"),
                          value({"--json"}, "REPORT", "also write the figures as JSON"), help}),
               "",
               run_columns});
  c.push_back({"interpolate",
               "carry solution fields from an old mesh to a new one",
               "ar3 interpolate OLD.mesh OLD.sol NEW.mesh -o NEW.sol",
               "Locates every vertex of NEW.mesh in OLD.mesh (walk along the adjacency, AABB tree for points\n"
               "outside) and interpolates every field of OLD.sol there (linear; tensors Log-Euclidean).",
               {"OLD", "SOL", "NEW"},
               {value({"-o", "--output"}, "NEW.sol",
                      "the interpolated fields (.sol/.solb; .cgns: NEW with them as FlowSolution; required)"),
                overwrite, help},
               "",
               run_interpolate});
  c.push_back(
      {"loop",
       "the adaptive loop (field, Lp metric, adapt, interpolate) for an analytic field",
       "ar3 loop MESH --field NAME (--complexity N | --error E) [--lp P] [--cycles K] -o OUT [options]",
       "Runs the paper's Section 2.2 cycle K times from MESH with an analytic field NAME in place of\n"
       "a solver: evaluate the field at the vertices, recover its Hessian, make the Lp metric\n"
       "(normalized to N or E, bounded, graded), adapt, carry the field to the new mesh (reported:\n"
       "the largest difference to the exact field), and measure the L2 interpolation error. Prints a\n"
       "line per pass and per cycle. Writes OUT, the field at its vertices beside it (OUT.sol), and\n"
       "with a .vtu the field (point data named after it) and \"metric\".",
       {"MESH"},
       with({field, lp, value({"--complexity"}, "N", "target complexity (the vertex count is about 2 N)"),
             value({"--error"}, "E", "target interpolation error"), value({"--cycles"}, "K", "cycles (default 5)"),
             flag({"--uniform"},
                  "isotropic metric of complexity N instead of the Lp metric\n(the uniform mesh of the same size)"),
             value({"--metric-interpolation"}, "MODE",
                   "metric at new and moved points: background (located in the\nmesh it was computed on, default) or "
                   "neighbours "
                   "(Log-Euclidean\nbetween the point's current neighbours)"),
             hmin, hmax, hgrad, max_passes,
             value({"-o", "--output"}, "OUT", "the last mesh (.mesh .meshb .msh .ugrid .su2 .vtu, required)"),
             value({"--metric-output"}, "FILE", "also write the last metric (.sol/.solb)"),
             value({"--json"}, "REPORT", "write every cycle's report (passes, errors, statistics) as JSON"),
             flag({"--quiet", "-q"}, "no progress lines (the cycle table is still printed)"), overwrite, validate},
            with(writers, {help})),
       ar3::analytic_fields::help_list(),
       run_loop});
  c.push_back({"distance",
               "distance of a mesh's boundary to the true geometry, per patch",
               "ar3 distance MESH --geometry FILE [--json FILE]",
               "For every boundary patch the geometry has, the largest and mean distance of the patch's\n"
               "vertices, triangle centroids and edge midpoints to the surface (closest-point projection).",
               {"MESH"},
               {value({"--geometry"}, "FILE",
                      "the geometry (text format, .stl, a surface .mesh or a CAD model; see ar3 adapt --help)"),
                value({"--json"}, "FILE", "also write the figures as JSON"), help},
               "",
               run_distance});
  c.push_back({"error",
               "the L2 interpolation error of a mesh (or of a solution) for an analytic field",
               "ar3 error MESH --field NAME [--solution SOL] [--json FILE]",
               "Prints the L2 and largest error of the linear interpolant of the analytic field NAME on MESH\n"
               "(exact integration of degree 7 per tetrahedron). With --solution, also compares the first\n"
               "field of SOL with the exact field at the vertices, and gives the L2 error of its interpolant.",
               {"MESH"},
               {field, value({"--solution"}, "SOL", "vertex values to compare (.sol/.solb, first field scalar)"),
                value({"--json"}, "FILE", "also write the figures as JSON"), help},
               ar3::analytic_fields::help_list(),
               run_error});
  return c;
}

}  // namespace

#ifdef AR3_HAVE_OCCT
// Under LeakSanitizer: OpenCASCADE's STEP and IGES readers keep static tables
// they never free (allocated through Standard_MMgrRaw); not leaks of ours.
extern "C" const char* __lsan_default_suppressions() { return "leak:Standard_MMgrRaw\nleak:IFSelect_Editor\n"; }
#endif

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  io::install_signal_cleanup("ar3");  // SIGINT/SIGTERM/SIGHUP: remove the temporary outputs, then die by the signal
  return ar3_cli::run_command_line("ar3", "Anisotropic remeshing of tetrahedral meshes (Anisotropic_remeshing_3).",
                                   commands(), argc, argv);
}
