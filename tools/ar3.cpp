// ar3 — the command line of Anisotropic_remeshing_3.
//
//   ar3 stats   MESH [--metric SOL | --ugawg CASE] [--json [FILE]]
//   ar3 check   MESH
//   ar3 convert IN OUT [--metric SOL | --ugawg CASE]
//   ar3 plot    MESH [--metric SOL | --ugawg CASE] [--cut x|y|z=VALUE] -o PREFIX
//   ar3 adapt   IN [--metric SOL | --ugawg CASE] -o OUT [options]   (also mmg3d's -in -sol -out -hmin -hmax -hgrad)
//   ar3 metric  MESH FIELD.sol --lp P (--complexity N | --error E) -o METRIC.sol
//   ar3 interpolate OLD.mesh OLD.sol NEW.mesh -o NEW.sol   (-o NEW.cgns: NEW with the fields)
//   ar3 loop    MESH --field NAME (--complexity N | --error E) [--cycles K] -o OUT
//   ar3 error   MESH --field NAME [--solution SOL]
//
// Thin on purpose: this file parses options and calls the public API users
// call (io/, validity.h, statistics.h, plot.h, adapt.h, progress.h). The
// command-line reference is doc/ar3.md.
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/adaptive_loop.h>
#include <Anisotropic_remeshing_3/boundary_layers.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/geometry/geometry_source.h>
#include <Anisotropic_remeshing_3/geometry/surface_distance.h>
#include <Anisotropic_remeshing_3/interpolation_error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/local_parameters.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/io/vtu.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/any_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/boundary_layer_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/gradation.h>
#include <Anisotropic_remeshing_3/metric_fields/intersection_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/local_parameters.h>
#include <Anisotropic_remeshing_3/metric_fields/lp_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/surface_metric.h>
#ifdef AR3_HAVE_OCCT
#include <Anisotropic_remeshing_3/metric_fields/cad_surface_metric.h>
#endif
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>
#include <Anisotropic_remeshing_3/plot.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/solution_interpolation.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/text_format.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;
namespace io = Anisotropic_remeshing_3::io;
namespace fs = std::filesystem;

namespace {

// ============================================================================
// Option parsing: hand-written, small. An option has one or more spellings
// (the first is its canonical name), takes no value, a value, or an optional
// value. A spelling may stand for a positional argument (mmg3d's -in).
// ============================================================================

/// Bad usage: reported with a hint to --help, exit status 2.
struct Usage_error {
  std::string message;
};

enum class Arity { flag, value, optional_value };

struct Option {
  std::vector<std::string> names;
  Arity arity = Arity::flag;
  std::string metavar;
  std::string help;
};

struct Command {
  std::string name;
  std::string brief;  // one line, for `ar3 --help`
  std::string synopsis;
  std::string summary;
  std::vector<std::string> positionals;  // metavars, all required
  std::vector<Option> options;
  std::string epilog = {};
  std::function<int(const struct Arguments&)> run;
  std::size_t optional_positionals = 0;  // the last ones may be left out
};

struct Arguments {
  const Command* command = nullptr;
  std::map<std::string, std::string> values;  // canonical name -> value ("" for flags)
  std::vector<std::string> positionals;

  bool has(const std::string& name) const { return values.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const {
    auto it = values.find(name);
    return it == values.end() ? fallback : it->second;
  }
  double real(const std::string& name, double fallback) const {
    if (!has(name)) return fallback;
    const std::string& s = values.at(name);
    double x = 0.0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x))
      throw Usage_error{"option " + name + ": '" + s + "' is not a number"};
    return x;
  }
  int integer(const std::string& name, int fallback, int minimum) const {
    if (!has(name)) return fallback;
    const std::string& s = values.at(name);
    int x = 0;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || end != s.data() + s.size())
      throw Usage_error{"option " + name + ": '" + s + "' is not an integer"};
    if (x < minimum) throw Usage_error{"option " + name + ": must be >= " + std::to_string(minimum) + ", got " + s};
    return x;
  }
};

using ar3::text_format::lower_extension;

bool looks_like_mesh_or_solution(const std::string& s) {
  const std::string ext = lower_extension(s);
  return io::is_mesh_output(s) || ext == ".sol" || ext == ".solb";
}

/// Parses argv[first..] for `cmd`. Names map to the first spelling of their option.
Arguments parse(const Command& cmd, int argc, char** argv, int first) {
  Arguments a;
  a.command = &cmd;
  auto find = [&](std::string_view spelling) -> const Option* {
    for (const Option& o : cmd.options)
      for (const std::string& n : o.names)
        if (n == spelling) return &o;
    return nullptr;
  };
  bool only_positionals = false;
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (only_positionals || arg.size() < 2 || arg[0] != '-') {
      a.positionals.push_back(arg);
      continue;
    }
    if (arg == "--") {
      only_positionals = true;
      continue;
    }
    std::optional<std::string> inline_value;
    std::string spelling = arg;
    if (arg.rfind("--", 0) == 0) {
      if (auto eq = arg.find('='); eq != std::string::npos) {
        spelling = arg.substr(0, eq);
        inline_value = arg.substr(eq + 1);
      }
    }
    const Option* o = find(spelling);
    if (!o) throw Usage_error{"unknown option '" + spelling + "'"};
    const std::string& name = o->names.front();
    if (a.has(name)) throw Usage_error{"option " + spelling + " given twice (or under two spellings)"};
    std::string value;
    if (o->arity == Arity::flag) {
      if (inline_value) throw Usage_error{"option " + spelling + " takes no value"};
    } else if (inline_value) {
      value = *inline_value;
    } else if (o->arity == Arity::value) {
      // Always the next argument, even when it begins with '-' (mmg3d's -hgrad -1).
      if (i + 1 >= argc) throw Usage_error{"option " + spelling + " needs a value (" + o->metavar + ")"};
      value = argv[++i];
    } else if (i + 1 < argc && argv[i + 1][0] != '-' && !looks_like_mesh_or_solution(argv[i + 1])) {
      // Optional value: the next argument, unless it is an option or a mesh/solution file.
      value = argv[++i];
    }
    a.values[name] = value;
  }
  // A spelling that stands for the positional (mmg3d's -in) fills it.
  if (a.has("-in")) {
    if (!a.positionals.empty()) throw Usage_error{"the input is given twice (as -in and as " + a.positionals[0] + ")"};
    a.positionals.insert(a.positionals.begin(), a.get("-in"));
  }
  if (a.positionals.size() < cmd.positionals.size() - cmd.optional_positionals)
    throw Usage_error{"missing " + cmd.positionals[a.positionals.size()]};
  if (a.positionals.size() > cmd.positionals.size())
    throw Usage_error{"unexpected argument '" + a.positionals[cmd.positionals.size()] + "'"};
  return a;
}

std::string help_text(const Command& cmd) {
  std::string s = "usage: " + cmd.synopsis + "\n\n" + cmd.summary + "\n";
  if (!cmd.options.empty()) s += "\noptions:\n";
  for (const Option& o : cmd.options) {
    std::string names;
    for (const std::string& n : o.names) names += (names.empty() ? "" : ", ") + n;
    if (o.arity == Arity::value) names += " " + o.metavar;
    if (o.arity == Arity::optional_value) names += " [" + o.metavar + "]";
    s += "  " + names;
    s += names.size() < 26 ? std::string(28 - names.size() - 2, ' ') : "\n" + std::string(28, ' ');
    // Indent continuation lines of the help under the first.
    for (char c : o.help) s += c == '\n' ? "\n" + std::string(28, ' ') : std::string(1, c);
    s += "\n";
  }
  if (!cmd.epilog.empty()) s += "\n" + cmd.epilog + "\n";
  return s;
}

// ============================================================================
// Shared pieces of the commands
// ============================================================================

const Option metric_option{{"--metric", "-sol"},
                           Arity::value,
                           "SOL",
                           "metric at the vertices (.sol/.solb: symmetric tensors, or scalar sizes)"};
const Option ugawg_option{{"--ugawg"}, Arity::value, "CASE", "analytic UGAWG metric: linear, polar-1 or polar-2"};
const Option metric_scale_option{
    {"--metric-scale"}, Arity::value, "S", "multiply the metric by S > 0 (sizes / sqrt(S), complexity x S^1.5; default 1)"};
const Option help_option{{"--help", "-h"}, Arity::flag, "", "show this help and exit"};
const Option vtu_ascii_option{{"--vtu-ascii"}, Arity::flag, "", ".vtu output: ASCII instead of appended binary"};
const Option vtu_triangles_option{
    {"--vtu-triangles"}, Arity::flag, "", ".vtu output: also write the boundary triangles as cells (the default)"};
const Option vtu_tets_only_option{
    {"--vtu-tets-only"}, Arity::flag, "", ".vtu output: the tetrahedra only, without the boundary triangles"};
const Option gmsh_binary_option{{"--gmsh-binary"}, Arity::flag, "", ".msh output: binary instead of ASCII"};

/// Where the metric comes from: a file, an analytic case, or none (identity).
struct Metric_source {
  std::string solution_path;  // --metric
  std::string ugawg_case;     // --ugawg
  double scale = 1.0;         // --metric-scale
  bool given() const { return !solution_path.empty() || !ugawg_case.empty(); }
  std::string description() const {
    if (!solution_path.empty()) return solution_path;
    if (!ugawg_case.empty()) return "UGAWG " + ugawg_case;
    return "identity (Euclidean lengths)";
  }
};

Metric_source metric_source(const Arguments& a) {
  Metric_source m;
  if (a.has("--metric") && a.has("--ugawg")) throw Usage_error{"give --metric or --ugawg, not both"};
  m.solution_path = a.get("--metric");
  m.ugawg_case = a.get("--ugawg");
  m.scale = a.real("--metric-scale", 1.0);
  if (!(m.scale > 0.0) || !std::isfinite(m.scale)) throw Usage_error{"--metric-scale must be a positive number"};
  if (a.has("--metric") && m.solution_path.empty()) throw Usage_error{"--metric needs a file name"};
  if (a.has("--ugawg")) {
    try {
      ar3::ugawg::by_name(m.ugawg_case);
    } catch (const ar3::Error& e) {
      throw Usage_error{std::string("--ugawg: ") + e.what()};
    }
  }
  return m;
}

/// The metric given by a .sol file for `mesh`, its size and positivity checked.
ar3::Vertex_metric_field read_metric_field(const std::string& path, const ar3::Mesh_data& mesh, double scale = 1.0) {
  const ar3::Solution_data sol = io::read_solution(path);
  io::check_solution_size(sol, mesh.points.size(), path);
  ar3::Vertex_metric_field field = ar3::Vertex_metric_field::from_solution(sol, path);
  if (scale == 1.0) return field;
  std::vector<ar3::Metric_3> scaled = field.metrics();
  for (ar3::Metric_3& m : scaled) m = m.scaled(scale);
  return ar3::Vertex_metric_field(std::move(scaled));
}

/// The analytic UGAWG metric of the source, multiplied by its scale.
auto analytic_metric(const Metric_source& source) {
  const ar3::ugawg::Function f = ar3::ugawg::by_name(source.ugawg_case);
  const double s = source.scale;
  return ar3::Analytic_metric_field([f, s](const ar3::Vector_3& p) { return s == 1.0 ? f(p) : f(p).scaled(s); });
}

/// The metric at every vertex of `mesh`: from the file, the analytic case, or the identity.
std::vector<ar3::Metric_3> vertex_metrics(const Metric_source& source, const ar3::Mesh_data& mesh) {
  if (!source.solution_path.empty()) return read_metric_field(source.solution_path, mesh, source.scale).metrics();
  if (!source.ugawg_case.empty()) return ar3::metrics_at_vertices(analytic_metric(source), mesh);
  return std::vector<ar3::Metric_3>(mesh.points.size());  // default-constructed: identity
}

io::Write_options write_options(const Arguments& a) {
  io::Write_options w;
  w.gmsh_binary = a.has("--gmsh-binary");
  w.vtu_binary = !a.has("--vtu-ascii");
  w.vtu_boundary_triangles = !a.has("--vtu-tets-only");
  return w;
}

/// Writes a mesh by extension; a .vtu also gets the cell data "quality" and
/// "subdomain", and the point data "metric" when a metric was given.
void write_mesh_for_users(const std::string& path, const ar3::Mesh_data& mesh,
                          const std::vector<ar3::Metric_3>& metrics, bool metric_given, const io::Write_options& w,
                          std::vector<ar3::Field_data> extra_point_fields = {}) {
  if (lower_extension(path) != ".vtu") return io::write_mesh(path, mesh, w);
  io::Vtu_fields fields;
  for (ar3::Field_data& f : extra_point_fields) fields.point_fields.push_back(std::move(f));
  fields.cell_fields.push_back({"quality", ar3::ugawg_tet_qualities(mesh, metrics)});
  fields.int_cell_fields.push_back({"subdomain", mesh.tetrahedron_refs});
  fields.int_cell_fields.back().second.resize(mesh.tetrahedra.size(), 0);
  if (metric_given) {
    ar3::Field_data f = std::move(ar3::to_solution(metrics).fields.front());
    f.name = "metric";
    fields.point_fields.push_back(std::move(f));
  }
  io::write_vtu(path, mesh, fields,
                {.binary = w.vtu_binary, .boundary_triangles = w.vtu_boundary_triangles, .triangle_values_from_tets = true});
}

/// Refuses, before any long work, an output the writers could not produce.
void check_mesh_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (!io::is_mesh_output(path))
    throw Usage_error{"cannot write a mesh to " + path + ": unknown extension " + (ext.empty() ? "(none)" : ext) +
                      " (expected " + io::mesh_output_extensions() + ")"};
}

/// Whether two spellings name the same (maybe not yet existing) file.
bool same_path(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ea, eb;
  const fs::path pa = fs::weakly_canonical(a, ea), pb = fs::weakly_canonical(b, eb);
  return !ea && !eb && pa == pb;
}

void check_output_folder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw ar3::Error(path + ": cannot write: " + parent.string() +
                     (fs::exists(parent, ec) ? " is not a folder" : ": the folder does not exist"));
}

using ar3::text_format::json_string;

// ============================================================================
// The commands
// ============================================================================

int run_stats(const Arguments& a) {
  const std::string path = a.positionals[0];
  const Metric_source source = metric_source(a);
  const ar3::Mesh_data mesh = io::read_mesh(path);
  const std::vector<ar3::Metric_3> metrics = vertex_metrics(source, mesh);
  const ar3::Mesh_statistics stats = ar3::compute_statistics(mesh, metrics);
  if (a.has("--json")) {
    const std::string json = ar3::statistics_json(stats) + "\n";
    const std::string file = a.get("--json");
    if (file.empty() || file == "-") {
      std::cout << json;
      return 0;
    }
    io::check_not_same_file(path, file);
    if (!source.solution_path.empty()) io::check_not_same_file(source.solution_path, file);
    ar3::write_text_file(file, json);
  }
  std::cout << path << " (metric: " << source.description() << ")\n" << ar3::format_statistics(stats);
  return 0;
}

int run_check(const Arguments& a) {
  const std::string path = a.positionals[0];
  ar3::Validity_options options;
  options.max_reported_per_kind = std::size_t(a.integer("--max-per-kind", 0, 0));
  if (options.max_reported_per_kind == 0) options.max_reported_per_kind = std::numeric_limits<std::size_t>::max();
  const ar3::Mesh_data mesh = io::read_mesh(path);
  const ar3::Validity_report report = ar3::check_validity(mesh, options);
  std::cout << path << ": " << report.summary();
  if (!report.valid()) {
    std::cout.flush();
    std::cerr << "ar3: error: " << path << ": invalid tetrahedral mesh (the problems are listed above)\n";
  }
  return report.valid() ? 0 : 1;
}

int run_convert(const Arguments& a) {
  const std::string in = a.positionals[0], out = a.positionals[1];
  const Metric_source source = metric_source(a);
  check_mesh_output(out);
  if (source.given() && lower_extension(out) != ".vtu")
    throw Usage_error{"--metric and --ugawg are only used when writing .vtu (the quality and metric data)"};
  io::check_not_same_file(in, out);
  if (!source.solution_path.empty()) io::check_not_same_file(source.solution_path, out);
  const ar3::Mesh_data mesh = io::read_mesh(in);
  const std::vector<ar3::Metric_3> metrics =
      lower_extension(out) == ".vtu" ? vertex_metrics(source, mesh) : std::vector<ar3::Metric_3>();
  write_mesh_for_users(out, mesh, metrics, source.given(), write_options(a));
  std::cout << in << " -> " << out << ": " << mesh.points.size() << " vertices, " << mesh.tetrahedra.size()
            << " tetrahedra, " << mesh.triangles.size() << " triangles\n";
  return 0;
}

int run_plot(const Arguments& a) {
  const std::string path = a.positionals[0];
  const Metric_source source = metric_source(a);
  if (!a.has("-o")) throw Usage_error{"missing -o PREFIX"};
  const std::string prefix = a.get("-o");
  // --cut AXIS=VALUE
  const std::string cut = a.get("--cut", "z=0.5");
  if (cut.size() < 3 || cut[1] != '=' || (cut[0] != 'x' && cut[0] != 'y' && cut[0] != 'z'))
    throw Usage_error{"--cut: expected x=VALUE, y=VALUE or z=VALUE, got '" + cut + "'"};
  double value = 0.0;
  {
    auto [end, ec] = std::from_chars(cut.data() + 2, cut.data() + cut.size(), value);
    if (ec != std::errc() || end != cut.data() + cut.size())
      throw Usage_error{"--cut: '" + cut.substr(2) + "' is not a number"};
  }
  // --window U0,U1,V0,V1: a zoom of the cut
  std::optional<std::array<double, 4>> window;
  if (a.has("--window")) {
    const std::string w = a.get("--window");
    std::array<double, 4> x{};
    const char* s = w.data();
    const char* end = w.data() + w.size();
    for (int i = 0; i < 4; ++i) {
      auto [next, ec] = std::from_chars(s, end, x[i]);
      if (ec != std::errc() || (i < 3 && (next == end || *next != ',')) || (i == 3 && next != end))
        throw Usage_error{"--window: expected U0,U1,V0,V1 (four numbers), got '" + w + "'"};
      s = next + 1;
    }
    if (!(x[1] > x[0]) || !(x[3] > x[2])) throw Usage_error{"--window: need U0 < U1 and V0 < V1, got '" + w + "'"};
    window = x;
  }
  const std::string outputs[3] = {prefix + "-quality.svg", prefix + "-length.svg", prefix + "-cut.svg"};
  for (const std::string& o : outputs) {
    io::check_not_same_file(path, o);
    check_output_folder(o);
  }
  const ar3::Mesh_data mesh = io::read_mesh(path);
  const std::vector<ar3::Metric_3> metrics = vertex_metrics(source, mesh);
  const ar3::Mesh_statistics stats = ar3::compute_statistics(mesh, metrics);
  const std::string title = fs::path(path).filename().string() + " (metric: " +
                            (source.solution_path.empty() ? source.description() : fs::path(source.solution_path).filename().string()) + ")";
  ar3::write_text_file(outputs[0], ar3::quality_histogram_svg(stats, title));
  ar3::write_text_file(outputs[1], ar3::length_histogram_svg(stats, title));
  ar3::write_text_file(outputs[2], ar3::cut_svg(mesh, metrics, cut[0] - 'x', value, title, window));
  for (const std::string& o : outputs) std::cout << "wrote " << o << "\n";
  return 0;
}

/// --lp, --complexity, --error, --hmin, --hmax, --hgrad (of `ar3 metric` and `ar3 loop`).
ar3::Lp_parameters lp_parameters(const Arguments& a) {
  ar3::Lp_parameters q;
  const std::string p = a.has("--lp") ? a.get("--lp") : "2";
  q.p = (p == "inf" || p == "infinity") ? std::numeric_limits<double>::infinity() : a.real("--lp", 2.0);
  q.complexity = a.real("--complexity", 0.0);
  q.error = a.real("--error", 0.0);
  q.hmin = a.real("--hmin", 0.0);
  q.hmax = a.real("--hmax", 0.0);
  q.hgrad = a.real("--hgrad", 0.0);
  return q;
}

/// --field NAME: an analytic field, or a usage error listing the names.
ar3::Scalar_field_3 analytic_field(const Arguments& a) {
  if (!a.has("--field")) throw Usage_error{"missing --field NAME"};
  try {
    return ar3::analytic_fields::by_name(a.get("--field"));
  } catch (const ar3::Error& e) {
    throw Usage_error{std::string("--field: ") + e.what()};
  }
}

/// --body IDS --h0 H --growth Q [--law L] [--layers K] (of `ar3 layers` and `ar3 metric --boundary-layer`).
ar3::Boundary_layer_law boundary_layer_law(const Arguments& a, int default_layers) {
  for (const char* o : {"--body", "--h0", "--growth"})
    if (!a.has(o)) throw Usage_error{std::string("missing ") + o};
  ar3::Boundary_layer_law law;
  const std::string kind = a.get("--law", "geometric");
  if (kind != "geometric" && kind != "exponential") throw Usage_error{"--law: geometric or exponential, got '" + kind + "'"};
  law.kind = kind == "geometric" ? ar3::Boundary_layer_law::Kind::geometric : ar3::Boundary_layer_law::Kind::exponential;
  law.h0 = a.real("--h0", 0.0);
  law.growth = a.real("--growth", 1.2);
  law.layers = a.integer("--layers", default_layers, 0);
  law.check();
  return law;
}

/// The metric route: eq. 11 at the vertices, intersected with FIELD's Lp metric
/// or a --background metric when given, graded with --hgrad.
int run_boundary_layer_metric(const Arguments& a) {
  const std::string mesh_path = a.positionals[0];
  if (!a.has("-o")) throw Usage_error{"missing -o METRIC.sol"};
  const std::string out = a.get("-o");
  if (!a.has("--overwrite")) io::check_not_same_file(mesh_path, out);
  check_output_folder(out);
  const ar3::Boundary_layer_law law = boundary_layer_law(a, 0);
  const std::vector<int> body = ar3::parse_patch_ids(a.get("--body"));
  const ar3::Mesh_data data = io::read_mesh(mesh_path);
  const ar3::Tet_mesh_3 mesh(data);
  double hmax = a.real("--hmax", 0.0);
  if (!(hmax > 0.0)) {
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto& p : data.points)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    hmax = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  }
  std::vector<ar3::Metric_3> metric = ar3::boundary_layer_metric_at_vertices(mesh, body, law, hmax);
  metric.resize(data.points.size());
  std::string with;
  if (a.positionals.size() > 1) {
    if (a.has("--complexity") == a.has("--error")) throw Usage_error{"with FIELD, give exactly one of --complexity N or --error E"};
    const ar3::Solution_data field = io::read_solution(a.positionals[1]);
    io::check_solution_size(field, data.points.size(), a.positionals[1]);
    ar3::Lp_parameters q = lp_parameters(a);
    q.hgrad = 0.0;
    const std::vector<ar3::Metric_3> lp = ar3::lp_metric(data, field, q);
    for (std::size_t v = 0; v < metric.size(); ++v) metric[v] = ar3::intersection(metric[v], lp[v]);
    with = ", intersected with the Lp metric of " + a.positionals[1];
  }
  if (a.has("--background")) {
    const ar3::Solution_data sol = io::read_solution(a.get("--background"));
    io::check_solution_size(sol, data.points.size(), a.get("--background"));
    const auto background = ar3::Vertex_metric_field::from_solution(sol, a.get("--background"));
    for (std::size_t v = 0; v < metric.size(); ++v) metric[v] = ar3::intersection(metric[v], background.metrics()[v]);
    with += ", intersected with " + a.get("--background");
  }
  if (a.has("--hgrad")) {
    std::vector<ar3::Vector_3> points;
    for (const auto& p : data.points) points.emplace_back(p[0], p[1], p[2]);
    ar3::gradate(metric, points, ar3::unique_edges(data.tetrahedra), {.beta = a.real("--hgrad", 1.5)});
  }
  io::write_solution(out, ar3::to_solution(metric), write_options(a));
  std::cout << mesh_path << " -> " << out << ": boundary-layer metric at " << metric.size() << " vertices (h0 " << law.h0
            << ", growth " << law.growth << ", thickness " << law.thickness() << ", hmax " << hmax << with
            << "), complexity " << ar3::metric_complexity(data, metric) << "\n";
  return 0;
}

int run_metric(const Arguments& a) {
  if (a.has("--boundary-layer")) return run_boundary_layer_metric(a);
  for (const char* o : {"--body", "--h0", "--growth", "--law", "--layers", "--background"})
    if (a.has(o)) throw Usage_error{std::string(o) + " is an option of --boundary-layer"};
  if (a.positionals.size() < 2) throw Usage_error{"missing FIELD"};
  const std::string mesh_path = a.positionals[0], field_path = a.positionals[1];
  if (!a.has("-o")) throw Usage_error{"missing -o METRIC.sol"};
  const std::string out = a.get("-o");
  if (a.has("--complexity") == a.has("--error")) throw Usage_error{"give exactly one of --complexity N or --error E"};
  if (!a.has("--overwrite"))
    for (const std::string& in : {mesh_path, field_path}) io::check_not_same_file(in, out);
  check_output_folder(out);
  const ar3::Lp_parameters q = lp_parameters(a);
  const std::string p = a.has("--lp") ? a.get("--lp") : "2";
  const ar3::Mesh_data mesh = io::read_mesh(mesh_path);
  const ar3::Solution_data field = io::read_solution(field_path);
  io::check_solution_size(field, mesh.points.size(), field_path);
  const std::vector<ar3::Metric_3> metric = ar3::lp_metric(mesh, field, q);
  io::write_solution(out, ar3::to_solution(metric), write_options(a));
  std::cout << field_path << " -> " << out << ": L" << p << " metric at " << metric.size()
            << " vertices, complexity " << ar3::metric_complexity(mesh, metric) << "\n";
  return 0;
}

int run_layers(const Arguments& a) {
  const std::string in = a.positionals[0];
  if (!a.has("-o")) throw Usage_error{"missing -o OUT"};
  const std::string out = a.get("-o");
  if (!a.has("--overwrite")) io::check_not_same_file(in, out);
  check_output_folder(out);
  ar3::Boundary_layer_options opt;
  opt.law = boundary_layer_law(a, 10);
  if (opt.law.layers < 1) throw Usage_error{"--layers must be >= 1"};
  opt.body = ar3::parse_patch_ids(a.get("--body"));
  opt.hmax = a.real("--hmax", 0.0);
  const std::string method = a.get("--method", "prisms");
  if (method != "prisms" && method != "paper") throw Usage_error{"--method: prisms or paper, got '" + method + "'"};
  opt.method = method == "prisms" ? ar3::Boundary_layer_method::prisms : ar3::Boundary_layer_method::paper;
  const ar3::Mesh_data input = io::read_mesh(in);
  ar3::Tet_mesh_3 mesh(input);
  const ar3::Boundary_layer_report r = ar3::generate_boundary_layers(mesh, opt);
  const ar3::Boundary_layer_measures m = ar3::measure_boundary_layers(mesh, r, opt.law);
  ar3::Mesh_data result = ar3::mark_boundary_layers(mesh, r);  // the layers' vertex references
  ar3::copy_names(input, result);
  const ar3::Validity_report valid = ar3::check_validity(result);
  if (!valid.valid()) throw ar3::Error("boundary layers: the result is not valid (not written): " + valid.summary());
  io::write_mesh(out, result, write_options(a));
  std::cout << in << " -> " << out << ": " << ar3::boundary_layer_summary(r, m, opt.law);
  const ar3::Wall_column_measures w = ar3::measure_wall_columns(mesh, opt.body, opt.law);
  std::cout << "  " << ar3::wall_column_summary(w, opt.law);
  if (a.has("--json")) ar3::write_text_file(a.get("--json"), ar3::boundary_layer_json(in, r, m, w, opt.law, valid.valid()));
  return 0;
}

int run_columns(const Arguments& a) {
  const std::string in = a.positionals[0];
  const ar3::Boundary_layer_law law = boundary_layer_law(a, 10);
  const std::vector<int> body = ar3::parse_patch_ids(a.get("--body"));
  const ar3::Tet_mesh_3 mesh(io::read_mesh(in));
  const ar3::Wall_column_measures w = ar3::measure_wall_columns(mesh, body, law, a.real("--angle", 15.0));
  std::cout << in << ": " << mesh.number_of_vertices() << " vertices, " << mesh.number_of_tets() << " tets; "
            << ar3::wall_column_summary(w, law, a.real("--angle", 15.0));
  if (a.has("--json"))
    ar3::write_text_file(a.get("--json"), "{\n  \"input\": \"" + in + "\",\n  \"vertices\": " +
                                              std::to_string(mesh.number_of_vertices()) + ",\n  \"tets\": " +
                                              std::to_string(mesh.number_of_tets()) + ",\n  \"wall_columns\": " +
                                              ar3::wall_column_json(w) + "\n}\n");
  return 0;
}

int run_interpolate(const Arguments& a) {
  const std::string old_mesh_path = a.positionals[0], old_sol_path = a.positionals[1],
                    new_mesh_path = a.positionals[2];
  if (!a.has("-o")) throw Usage_error{"missing -o NEW.sol"};
  const std::string out = a.get("-o");
  if (!a.has("--overwrite"))
    for (const std::string& in : {old_mesh_path, old_sol_path, new_mesh_path}) io::check_not_same_file(in, out);
  check_output_folder(out);
  const ar3::Mesh_data old_mesh = io::read_mesh(old_mesh_path), new_mesh = io::read_mesh(new_mesh_path);
  const ar3::Solution_data old_sol = io::read_solution(old_sol_path);
  io::check_solution_size(old_sol, old_mesh.points.size(), old_sol_path);
  ar3::Interpolation_stats stats;
  const ar3::Solution_data new_sol = ar3::interpolate_solution(old_mesh, old_sol, new_mesh, stats);
  if (io::detail::lower_extension(out) == ".cgns") io::write_mesh_with_solution(out, new_mesh, new_sol);  // NEW + fields
  else io::write_solution(out, new_sol, write_options(a));
  std::cout << old_sol_path << " -> " << out << ": " << new_sol.fields.size() << " field(s) at " << stats.points
            << " points (" << stats.fallback_calls << " located by the AABB fallback, " << stats.outside
            << " outside the old mesh)\n";
  return 0;
}

int run_adapt(const Arguments& a) {
  const std::string in = a.positionals[0];
  if (!a.has("-o")) throw Usage_error{"missing -o OUT (or -out OUT)"};
  const std::string out = a.get("-o");
  const Metric_source source = metric_source(a);
  const bool quiet = a.has("--quiet"), overwrite = a.has("--overwrite");
  const int cycles = a.integer("--cycles", 1, 1);
  const bool boundary_layer = a.has("--boundary-layer");
  for (const char* o : {"--body", "--h0", "--growth", "--law", "--layers"})
    if (a.has(o) && !boundary_layer) throw Usage_error{std::string(o) + " is an option of --boundary-layer"};
  if (boundary_layer && !source.ugawg_case.empty()) throw Usage_error{"--boundary-layer goes with --metric SOL, not --ugawg"};
  if (boundary_layer && a.has("--hausd")) throw Usage_error{"--boundary-layer and --hausd: give one of them"};
  const ar3::Boundary_layer_law bl_law = boundary_layer ? boundary_layer_law(a, 10) : ar3::Boundary_layer_law{};
  const std::string metric_name =
      !boundary_layer ? source.description()
                      : "the boundary-layer metric" + (source.solution_path.empty() ? "" : " and " + source.solution_path);
  if (cycles > 1 && !source.solution_path.empty())
    throw Usage_error{"--cycles " + std::to_string(cycles) +
                      " needs a metric that can be evaluated at new vertices (--ugawg); a .sol metric is known at the "
                      "input vertices only, so it allows a single cycle"};

  ar3::Adapt_parameters p;
  p.max_passes = a.integer("--max-passes", p.max_passes, 0);
  p.hgrad = a.real("--hgrad", p.hgrad);
  p.hmin = a.real("--hmin", p.hmin);
  p.hmax = a.real("--hmax", p.hmax);
  if (p.hmin < 0.0 || !(p.hmax > 0.0) || p.hmin > p.hmax)
    throw Usage_error{"--hmin and --hmax: need 0 <= hmin <= hmax and hmax > 0, got hmin = " + a.get("--hmin", "0") +
                      ", hmax = " + a.get("--hmax", "inf")};
  p.validate_each_pass = a.has("--validate-each-pass");
  p.profile = a.has("--profile");
  p.threads = a.integer("--threads", 0, 0);  // 0: all cores
  p.parts = a.integer("--parts", 1, 0);      // 1 (default): the serial engine; 0: from the mesh and metric size
  p.keep_boundary = a.has("--nosurf");
  const std::string geometry_path = a.get("--geometry");
  if (a.has("--geometry") && geometry_path.empty()) throw Usage_error{"--geometry needs a file name"};
  if (p.keep_boundary && a.has("--geometry"))
    throw Usage_error{"--nosurf keeps the boundary as it is: --geometry would not be used"};
  // --hausd EPS, or --hausd input: the input surface's own deviation.
  const bool hausd = a.has("--hausd");
  double hausd_eps = 0.0;
  if (hausd && a.get("--hausd") != "input") {
    hausd_eps = a.real("--hausd", 0.0);
    if (!(hausd_eps > 0.0) || !std::isfinite(hausd_eps))
      throw Usage_error{"--hausd: expected a positive number or 'input', got '" + a.get("--hausd") + "'"};
  }
  if (p.keep_boundary && hausd) throw Usage_error{"--nosurf keeps the boundary as it is: --hausd would not be used"};
  // CAD models (doc/cad.md): the curvature metric and the association side file.
  const bool cad_curvature = a.has("--cad-curvature");
  if (cad_curvature && !hausd) throw Usage_error{"--cad-curvature is the curvature of the surface metric: it needs --hausd"};
  if ((cad_curvature || a.has("--cad-association")) && !ar3::is_cad_model_path(geometry_path))
    throw Usage_error{std::string(cad_curvature ? "--cad-curvature" : "--cad-association") +
                      " needs --geometry MODEL (.step, .stp, .iges, .igs or .brep)"};
  const std::string cad_out = a.get("--cad-association");
  if (a.has("--cad-association") && cad_out.empty()) throw Usage_error{"--cad-association needs a file name"};
  // --exact-curvature: the geometry's own curvatures (analytic or CAD) for the surface metric.
  const bool quadric_fit = a.has("--quadric-fit");
  if (quadric_fit && (cad_curvature || a.has("--exact-curvature")))
    throw Usage_error{"--quadric-fit and --exact-curvature (--cad-curvature): give one of them"};
  if (quadric_fit && !hausd) throw Usage_error{"--quadric-fit is the curvature of the surface metric: it needs --hausd"};
  bool exact_curvature = cad_curvature || a.has("--exact-curvature");
  if (exact_curvature && !hausd) throw Usage_error{"--exact-curvature is the curvature of the surface metric: it needs --hausd"};
  if (exact_curvature && geometry_path.empty())
    throw Usage_error{"--exact-curvature needs a --geometry of analytic surfaces (.geometry) or a CAD model"};
  ar3::Classification_options classification;
  classification.ridge_angle_degrees = a.real("--angle", classification.ridge_angle_degrees);
  if (!(classification.ridge_angle_degrees > 0.0 && classification.ridge_angle_degrees < 180.0))
    throw Usage_error{"--angle: expected a dihedral angle in degrees in (0, 180), got " + a.get("--angle")};
  if (hausd && !a.has("--hgrad") && source.solution_path.empty() && source.ugawg_case.empty())
    p.hgrad = 1.3;  // as mmg3d: the surface metric alone needs gradation into the volume

  // Outputs: checked before any work, so a long run is not lost at the end.
  check_mesh_output(out);
  check_output_folder(out);
  std::string solution_out;
  if (!source.solution_path.empty()) {
    const std::string sol_ext = lower_extension(source.solution_path) == ".solb" ? ".solb" : ".sol";
    solution_out = fs::path(out).replace_extension(sol_ext).string();
  }
  const std::string json_out = a.get("--json");
  if (a.has("--json") && json_out.empty()) throw Usage_error{"--json needs a file name (REPORT)"};
  const std::string field_in = a.get("--field"), field_out = a.get("--field-output");
  if (field_in.empty() != field_out.empty())
    throw Usage_error{"--field SOL and --field-output FILE go together (the fields carried and where they go)"};
  if (!field_out.empty()) {
    check_output_folder(field_out);
    for (const std::string& o : {out, solution_out, json_out})
      if (!o.empty() && same_path(field_out, o))
        throw Usage_error{"--field-output " + field_out + ": would overwrite another output of this run"};
  }
  if (!overwrite) {
    std::vector<std::string> inputs = {in};
    if (!source.solution_path.empty()) inputs.push_back(source.solution_path);
    if (!field_in.empty()) inputs.push_back(field_in);
    if (!a.get("--local-parameters").empty()) inputs.push_back(a.get("--local-parameters"));
    for (const std::string& o : {out, solution_out, json_out, field_out})
      if (!o.empty())
        for (const std::string& i : inputs) io::check_not_same_file(i, o);
  }
  if (!json_out.empty()) check_output_folder(json_out);
  if (!json_out.empty() && (same_path(json_out, out) || same_path(json_out, solution_out)))
    throw Usage_error{"--json " + json_out + ": the report would overwrite another output of this run"};
  if (!cad_out.empty()) {
    check_output_folder(cad_out);
    for (const std::string& o : {out, solution_out, json_out, field_out, in, geometry_path})
      if (!o.empty() && same_path(cad_out, o))
        throw Usage_error{"--cad-association " + cad_out + ": would overwrite another file of this run"};
  }

  // --local-parameters FILE: parsed before the mesh is read (a bad file fails fast).
  const std::string local_path = a.get("--local-parameters");
  if (a.has("--local-parameters") && local_path.empty()) throw Usage_error{"--local-parameters needs a file name"};
  if (a.has("--local-parameters") && p.parts != 1)
    throw Usage_error{"--local-parameters and --parts " + a.get("--parts") +
                      ": the local sizes are looked up on the input mesh, which a part is not; give one of them"};
  std::optional<io::Local_parameter_file> local_file;
  if (!local_path.empty()) local_file = io::read_local_parameters(local_path);

  // Input: read and validated before anything else.
  const ar3::Mesh_data input = io::read_mesh(in);
  ar3::throw_if_invalid(input, in);
  // The local parameters' ids in the input; the global bounds move into them
  // when adapt() runs (a patch's hmin/hmax replace --hmin/--hmax there), so adapt() gets none.
  std::optional<ar3::Local_parameters> local;
  if (local_file) {
    local = io::resolve_local_parameters(*local_file, input, in, {p.hmin, p.hmax});
    if (!local->patch_hausdorff().empty() && !hausd)
      throw Usage_error{local_path + ": hausd is given for some patches: it needs --hausd EPS (the surface metric; EPS "
                        "for the other patches)"};
  }
  // A .sol metric is known at the input vertices: new and moved points take it
  // located in the input mesh (not from their changing neighbours).
  std::optional<ar3::Background_metric_field> solution_field;
  if (!source.solution_path.empty())
    solution_field.emplace(input, read_metric_field(source.solution_path, input, source.scale).metrics());
  std::optional<ar3::Geometry_file> geometry;
  if (!geometry_path.empty()) {
    geometry.emplace(geometry_path, input);
    p.geometry = &geometry->projector();
  }
  // The surface metric (eqs. 8-10) of the input boundary, intersected with
  // the volume metric. Without a volume metric the volume sizes are hmax
  // (default: a tenth of the bounding-box diagonal) graded from the surface.
  std::optional<ar3::Background_metric_field> surface_field;
  ar3::Surface_metric_report surface_report;
  double surface_hmin = 0.0;
  if (hausd) {
    // The geometric sizes' default bounds, relative to the model's size
    // (doc/surfaces.md): hmax = diagonal / 10, hmin = diagonal / 1000 (as
    // mmg3d's defaults); --hmin/--hmax override them. They bound the surface
    // metric only: a --metric or --ugawg metric is bounded by --hmin/--hmax alone.
    const double diagonal = ar3::detail::bounding_box_diagonal(input);
    double hmax = p.hmax;
    if (!std::isfinite(hmax)) {
      hmax = 0.1 * diagonal;
      if (source.solution_path.empty() && source.ugawg_case.empty()) p.hmax = hmax;
    }
    surface_hmin = a.has("--hmin") ? p.hmin : std::min(1e-3 * diagonal, hmax);
    const ar3::Surface_metric_parameters sp{.hausdorff = hausd_eps, .hmin = surface_hmin, .hmax = hmax,
                                            .ridge_angle_degrees = classification.ridge_angle_degrees,
                                            .patch_hausdorff = local ? local->patch_hausdorff() : std::map<int, double>{}};
    std::vector<ar3::Metric_3> sm;
    // A geometry that knows its curvatures (analytic surfaces, a CAD model)
    // gives them by default: the metric then follows the geometry, not the
    // facets of the current mesh, and repeating a run is nearly a fixed point.
    bool curvature_known = geometry && geometry->analytic();
#ifdef AR3_HAVE_OCCT
    curvature_known = curvature_known || (geometry && geometry->cad());
#endif
    if (!quadric_fit && curvature_known) exact_curvature = true;
    if (exact_curvature && !geometry->analytic() && !ar3::is_cad_model_path(geometry_path))
      throw Usage_error{"--exact-curvature needs a --geometry of analytic surfaces (.geometry) or a CAD model, not " +
                        geometry_path};
    if (exact_curvature && geometry->analytic())
      sm = ar3::analytic_surface_metric(input, *geometry->analytic(), sp, &surface_report);
#ifdef AR3_HAVE_OCCT
    else if (exact_curvature && geometry->cad())
      sm = ar3::cad_surface_metric(input, *geometry->cad(), sp, &surface_report);
#endif
    else
      sm = ar3::surface_metric(input, sp, &surface_report);
    if (solution_field) {
      for (std::size_t v = 0; v < sm.size(); ++v) sm[v] = ar3::intersection(solution_field->metrics()[v], sm[v]);
      solution_field.emplace(input, std::move(sm));
    } else {
      surface_field.emplace(ar3::Background_metric_field(input, std::move(sm)).located());
    }
    if (geometry) p.hausd = surface_report.hausdorff;  // the engine's geometric split check (adapt.h)
  }
  // The input's boundary triangles, curved by their vertex normals: curved
  // patches without a true geometry are smoothed on that surface (it never
  // drifts to the input facets' error).
  std::optional<ar3::Reference_surface_3> initial_surface;
  std::optional<ar3::Boundary_projector> initial_projector;
  if (!input.triangles.empty() && !p.keep_boundary) {
    initial_surface.emplace(input, in, ar3::Reference_surface_3::Interpolation::curved);
    initial_projector.emplace(*initial_surface);
    p.initial_surface = &*initial_projector;
  }
  ar3::Tet_mesh_3 mesh(input, classification);
  // --boundary-layer: M_bl from the input's body patches, at any point.
  std::optional<ar3::Body_surface> bl_body;
  std::optional<ar3::Distance_map> bl_map;
  std::optional<ar3::Boundary_layer_metric_field> bl_field;
  if (boundary_layer) {
    bl_body.emplace(mesh, ar3::parse_patch_ids(a.get("--body")));
    bl_map.emplace(ar3::distance_map(mesh, *bl_body));
    const double hmax = std::isfinite(p.hmax) ? p.hmax : ar3::detail::bounding_box_diagonal(input);
    bl_field.emplace(*bl_body, *bl_map, bl_law, hmax);
  }

  if (!quiet) {
    std::cout << "adapting " << in << " (" << input.points.size() << " vertices, " << input.tetrahedra.size()
              << " tetrahedra) to " << metric_name << "\n";
    if (bl_field)
      std::cout << "boundary-layer metric (eq. 11) on patches " << a.get("--body") << ": h0 " << bl_law.h0 << ", growth "
                << bl_law.growth << ", " << bl_law.layers << " layers, thickness " << bl_law.thickness() << ", hmax "
                << bl_field->hmax() << (solution_field ? ", intersected with the --metric" : "") << "\n";
    if (hausd)
      std::cout << "surface metric: Hausdorff tolerance " << surface_report.hausdorff
                << " (input surface deviation " << surface_report.input_deviation << "), "
                << surface_report.surface_vertices << " boundary vertices, hmin " << surface_hmin << ", hmax "
                << (std::isfinite(p.hmax) ? p.hmax : 0.1 * ar3::detail::bounding_box_diagonal(input)) << ", hgrad "
                << p.hgrad << "\n";
    if (geometry) std::cout << "geometry: " << geometry->description() << "\n";
#ifdef AR3_HAVE_OCCT
    if (geometry && geometry->cad()) std::cout << geometry->cad()->association_text();
#endif
    if (exact_curvature) std::cout << "surface metric: principal curvatures of the geometry (not the quadric fit)\n";
    if (p.keep_boundary) std::cout << "boundary kept as it is (--nosurf)\n";
    if (local) std::cout << "local parameters (" << local_path << "): " << io::local_parameters_summary(*local, input) << "\n";
  }
  ar3::Cycle_callbacks cb;
  if (!quiet)
    cb.on_pass = [&](int cycle, const ar3::Pass_report& r) {
      std::cout << ar3::pass_line(r, cycles > 1 ? cycle : 0) << std::endl;
    };
  if (p.validate_each_pass)
    cb.validator = [&](int cycle, int pass) {
      ar3::throw_if_invalid(mesh.to_mesh_data(), "mesh after cycle " + std::to_string(cycle) + ", pass " +
                                                     std::to_string(pass) + " (an internal error: please report it)");
    };

  // Solution fields that ride along (--field): linear interpolation at new vertices.
  std::optional<ar3::Solution_data> carried;
  std::vector<ar3::Vertex_field> vertex_fields;
  if (!field_in.empty()) {
    carried = io::read_solution(field_in);
    io::check_solution_size(*carried, input.points.size(), field_in);
    for (const ar3::Field_data& f : carried->fields) {
      for (std::size_t i = 0; i < f.values.size(); ++i)
        if (!std::isfinite(f.values[i]))
          throw ar3::Error(field_in + ": vertex " + std::to_string(i / ar3::field_size(f.kind) + 1) +
                           ": value is not a finite number");
      vertex_fields.push_back({ar3::field_size(f.kind), f.values});
    }
  }
  std::vector<ar3::Vertex_field>* fields = carried ? &vertex_fields : nullptr;

  std::vector<ar3::Metric_3> final_metrics;
  std::vector<ar3::Adapt_report> reports;
  // The size the metric asks for, before any work (its complexity at the
  // input's vertices, sizes bounded as adapt() bounds them): refused above
  // --max-elements; and the growth guard of adapt() at 4 x that.
  const double max_elements = a.real("--max-elements", 5e7);
  if (!(max_elements > 0.0)) throw Usage_error{"--max-elements: expected a positive number, got " + a.get("--max-elements")};
  p.max_vertex_ratio = a.real("--max-vertex-ratio", 4.0);
  if (!(p.max_vertex_ratio >= 0.0)) throw Usage_error{"--max-vertex-ratio: expected a number >= 0 (0: no guard)"};
  // The field is chosen at run time; Any_metric_field_3 instantiates the
  // engine once for all of them (and once more with local parameters).
  auto run_field = [&](const auto& field, int n, const ar3::Adapt_parameters& p) {
    const ar3::Bounded_metric_field bounded(field, p.hmin, p.hmax, p.max_anisotropy);
    std::vector<ar3::Metric_3> m(input.points.size());
    for (ar3::Index v = 0; v < m.size(); ++v)
      m[v] = bounded.vertex_metric(v, ar3::Vector_3(input.points[v][0], input.points[v][1], input.points[v][2]));
    const double complexity = ar3::metric_complexity(input, m);
    const double tets = complexity / 0.11785113019775792;  // the regular unit tet's volume
    if (!quiet) std::cout << "predicted size: ~" << std::llround(tets) << " tets (complexity " << complexity << ")\n";
    if (!(tets <= max_elements)) {
      char text[400];
      std::snprintf(text, sizeof text,
                    "%s: the metric asks for about %.3g tetrahedra (complexity %.3g; about %.3g GB at ~400 bytes per "
                    "tet), more than --max-elements %.3g: coarsen the metric (--hmin, --hmax, --metric-scale) or raise "
                    "--max-elements",
                    in.c_str(), tets, complexity, tets * 400.0 / 1e9, max_elements);
      throw ar3::Error(text);
    }
    if (!quiet) std::cout << ar3::pass_line_header(cycles > 1) << "\n";
    if (const std::size_t layer_tets = ar3::count_boundary_layer_tets(mesh); layer_tets > 0) {
      // Layers marked by `ar3 layers` (doc/boundary_layers.md): kept frozen, the mesh above adapted.
      for (int c = 1; c <= n; ++c) {
        ar3::Frozen_layers_report fr;
        reports.push_back(ar3::adapt_above_boundary_layers(mesh, field, p, c == n ? &final_metrics : nullptr, fields, &fr));
        if (!quiet)
          std::cout << "cycle " << c << ": " << fr.layer_tets << " boundary-layer tets kept, " << fr.interface_faces
                    << " faces between them and the mesh above frozen\n";
      }
    } else {
      reports = ar3::adapt_cycles(mesh, field, p, n, cb, &final_metrics, fields);
    }
  };
  auto run = [&](const ar3::Any_metric_field_3& field, int n) {
    if (!local) return run_field(field, n, p);
    local->hmin = p.hmin, local->hmax = p.hmax;  // as set by now (--hausd gives hmax a default)
    ar3::Adapt_parameters unbounded = p;  // the global bounds are in *local
    unbounded.hmin = 0.0, unbounded.hmax = std::numeric_limits<double>::infinity();
    run_field(ar3::Local_size_field(field, mesh, *local), n, unbounded);
  };
  using Any = ar3::Any_metric_field_3;
  if (bl_field && solution_field) {
    run(Any(ar3::Intersection_metric_field(*bl_field, *solution_field)), 1);
  } else if (bl_field) {
    run(Any(std::cref(*bl_field)), cycles);
  } else if (solution_field) {
    run(Any(*solution_field), 1);  // a copy: its own walk hint
  } else if (!source.ugawg_case.empty() && surface_field) {
    const auto volume = analytic_metric(source);
    run(Any(ar3::Intersection_metric_field(volume, *surface_field)), cycles);
  } else if (!source.ugawg_case.empty()) {
    run(Any(analytic_metric(source)), cycles);
  } else if (surface_field) {
    run(Any(*surface_field), cycles);
  } else {
    run(Any(ar3::Analytic_metric_field([](const ar3::Vector_3&) { return ar3::Metric_3(); })), cycles);
  }
  if (!quiet)
    for (const auto& r : reports)
      for (const auto& x : r.rounds)
        std::cout << "round " << x.round << ": " << x.parts << " parts (" << x.adapted_tets << " tets, " << x.cut_faces
                  << " cut faces) on " << r.threads << " threads: " << x.seconds << " s (extract " << x.extract_seconds
                  << ", adapt " << x.adapt_seconds << " [parts: sum " << x.part_seconds_sum << ", longest "
                  << x.part_seconds_max << "], merge " << x.merge_seconds << ")\n";
  for (std::size_t c = 0; c < reports.size(); ++c)
    if (!reports[c].stopped.empty())
      std::cout << "growth guard (cycle " << c + 1 << "): " << reports[c].stopped << "\n";

  std::vector<ar3::Index> old_to_new;
  ar3::Mesh_data result = mesh.to_mesh_data(&old_to_new);
  ar3::copy_names(input, result);
  std::vector<ar3::Metric_3> metrics(result.points.size());
  for (std::size_t v = 0; v < old_to_new.size() && v < final_metrics.size(); ++v)
    if (old_to_new[v] != ar3::invalid_index) metrics[old_to_new[v]] = final_metrics[v];
  // The library keeps the mesh valid after every operation; a last check
  // makes sure an invalid mesh is never written.
  ar3::throw_if_invalid(result, "adapted mesh (an internal error: please report it; nothing was written)");

  const ar3::Mesh_statistics stats = ar3::compute_statistics(result, metrics);
  if (!solution_out.empty()) io::write_solution(solution_out, ar3::to_solution(metrics));
  if (carried) {
    ar3::Solution_data out_fields;
    out_fields.vertex_count = result.points.size();
    for (std::size_t k = 0; k < carried->fields.size(); ++k) {
      ar3::Field_data f = carried->fields[k];
      const int n = vertex_fields[k].components;
      f.values.assign(result.points.size() * n, 0.0);
      for (std::size_t v = 0; v < old_to_new.size(); ++v)
        if (old_to_new[v] != ar3::invalid_index)
          for (int c = 0; c < n; ++c) f.values[old_to_new[v] * n + c] = vertex_fields[k].values[v * n + c];
      out_fields.fields.push_back(std::move(f));
    }
    io::write_solution(field_out, out_fields);
  }
  write_mesh_for_users(out, result, metrics, source.given() || boundary_layer, write_options(a));
#ifdef AR3_HAVE_OCCT
  if (!cad_out.empty())
    ar3::write_text_file(cad_out, ar3::cad_association_text(ar3::cad_association_records(result, *geometry->cad()),
                                                            geometry_path, result.points.size()));
#endif
  if (!json_out.empty()) {
    std::string json = "{\n  \"input\": " + json_string(in) + ",\n  \"metric\": " + json_string(metric_name) +
                       ",\n  \"output\": " + json_string(out) + ",\n";
    if (!solution_out.empty()) json += "  \"output_metric\": " + json_string(solution_out) + ",\n";
    json += "  \"cycles\": " + ar3::adapt_reports_json(reports, "  ") +
            ",\n  \"statistics\": " + ar3::statistics_json(stats) + "\n}\n";
    ar3::write_text_file(json_out, json);
  }

  double seconds = 0.0;
  ar3::Operation_counts total;
  for (const auto& r : reports) seconds += r.seconds, total += r.total;
  if (geometry) {
    std::cout << "projection onto the geometry: " << total.projections << " vertices moved onto it, "
              << total.projections_refused << " refused (a tet would have been inverted; the point stayed nearer the straight one)\n";
    const auto off = ar3::vertices_off_geometry(result, geometry->projector(),
                                                1e-9 * ar3::detail::bounding_box_diagonal(result));
    if (!off.empty()) {
      std::cout << "  " << off.size() << " boundary vertices left off the geometry (written where they are; a later "
                << "run with the same --geometry puts them back):";
      for (std::size_t k = 0; k < off.size() && k < 10; ++k)
        std::cout << (k ? "," : "") << " vertex " << off[k].vertex + 1 << " (patch " << off[k].patch << ") at "
                  << off[k].distance;
      std::cout << (off.size() > 10 ? ", ...\n" : "\n");
    }
  }
  std::cout << "wrote " << out << (solution_out.empty() ? "" : " and " + solution_out)
            << (json_out.empty() ? "" : " and " + json_out) << " (" << seconds << " s)\n"
            << out << " (metric: " << metric_name << ")\n"
            << ar3::format_statistics(stats) << ar3::format_phase_times(reports);
  return 0;
}

int run_loop(const Arguments& a) {
  const std::string in = a.positionals[0];
  if (!a.has("-o")) throw Usage_error{"missing -o OUT"};
  const std::string out = a.get("-o");
  if (a.has("--complexity") == a.has("--error")) throw Usage_error{"give exactly one of --complexity N or --error E"};
  const ar3::Scalar_field_3 u = analytic_field(a);
  ar3::Adaptive_loop_parameters q;
  q.lp = lp_parameters(a);
  q.cycles = a.integer("--cycles", 5, 1);
  q.uniform = a.has("--uniform");
  const std::string interpolation = a.get("--metric-interpolation", "background");
  if (interpolation != "background" && interpolation != "neighbours")
    throw Usage_error{"--metric-interpolation: expected background or neighbours, got '" + interpolation + "'"};
  q.background_metric = interpolation == "background";
  q.adapt.max_passes = a.integer("--max-passes", q.adapt.max_passes, 0);
  q.adapt.validate_each_pass = a.has("--validate-each-pass");
  const bool quiet = a.has("--quiet");
  const std::string json_out = a.get("--json");
  if (a.has("--json") && json_out.empty()) throw Usage_error{"--json needs a file name (REPORT)"};

  check_mesh_output(out);
  check_output_folder(out);
  const std::string field_out = fs::path(out).replace_extension(".sol").string();
  const std::string metric_out = a.get("--metric-output");
  if (a.has("--metric-output")) check_output_folder(metric_out);
  if (!json_out.empty()) check_output_folder(json_out);
  const std::vector<std::string> outputs = {out, field_out, metric_out, json_out};
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (same_path(outputs[i], outputs[j]))
        throw Usage_error{outputs[j] + ": would overwrite another output of this run"};
  if (!a.has("--overwrite"))
    for (const std::string& o : outputs)
      if (!o.empty()) io::check_not_same_file(in, o);

  const ar3::Mesh_data input = io::read_mesh(in);
  ar3::throw_if_invalid(input, in);
  // Checked before the first cycle: bad parameters fail at once.
  ar3::detail::check_lp_parameters(q.lp);

  if (!quiet)
    std::cout << "adaptive loop on " << in << " (" << input.points.size() << " vertices, " << input.tetrahedra.size()
              << " tetrahedra): field " << u.name << " = " << u.formula << ", "
              << (q.uniform ? std::string("uniform isotropic metric") : "L" + (a.has("--lp") ? a.get("--lp") : std::string("2")) + " metric")
              << ", " << (q.lp.complexity > 0 ? "complexity " + std::to_string(long(q.lp.complexity))
                                             : "error " + a.get("--error"))
              << ", " << q.cycles << " cycles\n"
              << ar3::pass_line_header(true) << "\n";
  ar3::Loop_callbacks cb;
  if (!quiet) {
    cb.on_pass = [](int cycle, const ar3::Pass_report& r) { std::cout << ar3::pass_line(r, cycle) << std::endl; };
    cb.on_cycle_end = [](const ar3::Loop_cycle_report& r) {
      std::cout << ar3::loop_cycle_header() << "\n" << ar3::loop_cycle_line(r) << std::endl;
    };
  }
  if (q.adapt.validate_each_pass)
    cb.validator = [](int cycle, int pass, const ar3::Tet_mesh_3& mesh) {
      ar3::throw_if_invalid(mesh.to_mesh_data(), "mesh after cycle " + std::to_string(cycle) + ", pass " +
                                                     std::to_string(pass) + " (an internal error: please report it)");
    };
  ar3::Loop_result result = ar3::adaptive_loop(input, u, q, cb);
  ar3::copy_names(input, result.mesh);
  ar3::throw_if_invalid(result.mesh, "adapted mesh (an internal error: please report it; nothing was written)");

  ar3::Solution_data field;
  field.vertex_count = result.mesh.points.size();
  field.fields.push_back({u.name, ar3::Field_kind::scalar, result.field});
  io::write_solution(field_out, field);
  if (!metric_out.empty()) io::write_solution(metric_out, ar3::to_solution(result.metric), write_options(a));
  write_mesh_for_users(out, result.mesh, result.metric, true, write_options(a), field.fields);
  if (!json_out.empty()) {
    std::string json = "{\n  \"input\": " + json_string(in) + ",\n  \"field\": " + json_string(u.name) +
                       ",\n  \"formula\": " + json_string(u.formula) + ",\n  \"metric\": " +
                       json_string(q.uniform ? "uniform" : "Lp") + ",\n  \"metric_interpolation\": " +
                       json_string(interpolation) + ",\n  \"p\": " +
                       ar3::internal::progress::json_number(q.lp.p) + ",\n  \"output\": " + json_string(out) +
                       ",\n  \"cycles\": [";
    for (std::size_t i = 0; i < result.cycles.size(); ++i)
      json += std::string(i ? ", " : "") + ar3::loop_cycle_json(result.cycles[i], "  ");
    json += "]\n}\n";
    ar3::write_text_file(json_out, json);
  }
  double seconds = 0.0;
  for (const auto& r : result.cycles)
    seconds += r.seconds_metric + r.seconds_adapt + r.seconds_interpolate + r.seconds_error;
  std::cout << ar3::loop_cycle_header() << "\n";
  for (const auto& r : result.cycles) std::cout << ar3::loop_cycle_line(r) << "\n";
  std::cout << "wrote " << out << " and " << field_out << " (field " << u.name << ")"
            << (metric_out.empty() ? "" : " and " + metric_out) << (json_out.empty() ? "" : " and " + json_out)
            << " (" << seconds << " s)\n"
            << out << " (metric of the last cycle)\n"
            << ar3::format_statistics(result.cycles.back().statistics);
  return 0;
}

int run_distance(const Arguments& a) {
  const std::string path = a.positionals[0];
  if (!a.has("--geometry") || a.get("--geometry").empty()) throw Usage_error{"missing --geometry FILE"};
  const std::string json_out = a.get("--json");
  if (a.has("--json") && json_out.empty()) throw Usage_error{"--json needs a file name"};
  if (!json_out.empty()) check_output_folder(json_out);
  const ar3::Mesh_data mesh = io::read_mesh(path);
  const ar3::Geometry_file geometry(a.get("--geometry"), mesh);
#ifdef AR3_HAVE_OCCT
  if (geometry.cad()) std::cout << geometry.cad()->association_text();
#endif
  const ar3::Surface_distance_report r = ar3::surface_distance(mesh, geometry.projector());
  std::cout << path << ": distance to " << geometry.description() << "\n" << ar3::surface_distance_text(r);
  if (!json_out.empty()) ar3::write_text_file(json_out, ar3::surface_distance_json(r));
  return 0;
}

int run_error(const Arguments& a) {
  const std::string path = a.positionals[0];
  const ar3::Scalar_field_3 u = analytic_field(a);
  const ar3::Mesh_data mesh = io::read_mesh(path);
  const std::vector<double> exact = ar3::evaluate_at_vertices(mesh, u);
  const ar3::Interpolation_error e = ar3::interpolation_error(mesh, exact, u);
  std::string json = "{\"mesh\": " + json_string(path) + ", \"field\": " + json_string(u.name) +
                     ", \"vertices\": " + std::to_string(mesh.points.size()) +
                     ", \"tets\": " + std::to_string(mesh.tetrahedra.size()) +
                     ", \"volume\": " + ar3::internal::progress::json_number(e.volume) +
                     ", \"l2_error\": " + ar3::internal::progress::json_number(e.l2) +
                     ", \"linf_error\": " + ar3::internal::progress::json_number(e.linf);
  std::cout << path << ": field " << u.name << " = " << u.formula << "\n  " << mesh.points.size() << " vertices, "
            << mesh.tetrahedra.size() << " tetrahedra, volume " << e.volume
            << "\n  interpolation error of the mesh: L2 " << e.l2 << ", max " << e.linf << "\n";
  if (a.has("--solution")) {
    const std::string sol_path = a.get("--solution");
    const ar3::Solution_data sol = io::read_solution(sol_path);
    io::check_solution_size(sol, mesh.points.size(), sol_path);
    if (sol.fields.empty() || sol.fields[0].kind != ar3::Field_kind::scalar)
      throw ar3::Error(sol_path + ": the first field must be a scalar field");
    const std::vector<double>& values = sol.fields[0].values;
    double worst = 0.0;
    std::size_t worst_vertex = 0;
    for (std::size_t v = 0; v < values.size(); ++v)
      if (const double d = std::abs(values[v] - exact[v]); !(d <= worst)) worst = d, worst_vertex = v;
    const ar3::Interpolation_error es = ar3::interpolation_error(mesh, values, u);
    std::cout << "  " << sol_path << " against the field: largest vertex difference " << worst << " (vertex "
              << worst_vertex + 1 << "), L2 error " << es.l2 << "\n";
    json += ", \"solution\": " + json_string(sol_path) +
            ", \"solution_vertex_difference\": " + ar3::internal::progress::json_number(worst) +
            ", \"solution_l2_error\": " + ar3::internal::progress::json_number(es.l2);
  }
  if (a.has("--json")) {
    const std::string file = a.get("--json");
    io::check_not_same_file(path, file);
    ar3::write_text_file(file, json + "}\n");
  }
  return 0;
}

// ============================================================================
// The command table
// ============================================================================

/// The analytic fields and their formulas, for --help.
std::string field_list() {
  std::string s = "fields:";
  for (const std::string& name : ar3::analytic_fields::names())
    s += "\n  " + name + std::string(18 - name.size(), ' ') + ar3::analytic_fields::by_name(name).formula;
  return s;
}

std::vector<Command> commands() {
  std::vector<Command> c;
  c.push_back({
      .name = "stats",
      .brief = "UGAWG statistics of a mesh in a metric (text or JSON)",
      .synopsis = "ar3 stats MESH [--metric SOL | --ugawg CASE] [--json [FILE]]",
      .summary = "Prints the UGAWG statistics of MESH in a metric: counts, volume, edge lengths (share in\n"
                 "[1/sqrt2, sqrt2]) and mean-ratio qualities with their histograms. Without a metric the\n"
                 "identity is used (Euclidean lengths).",
      .positionals = {"MESH"},
      .options = {metric_option,
                  ugawg_option,
           metric_scale_option,
                  {{"--json"},
                   Arity::optional_value,
                   "FILE",
                   "print the statistics as JSON instead of text (to FILE if given,\n"
                   "then the text goes to the terminal); FILE is the next argument\n"
                   "unless it begins with '-' or names a mesh or solution file"},
                  help_option},
      .run = run_stats,
  });
  c.push_back({
      .name = "check",
      .brief = "full validity check; exit status 1 if the mesh is invalid",
      .synopsis = "ar3 check MESH [--max-per-kind N]",
      .summary = "Full validity check of MESH: indices, exact orientation of every tetrahedron, duplicates,\n"
                 "conformity, boundary triangles, manifold boundary, volumes. Prints every problem entity by\n"
                 "entity (numbered from 1, as in mesh files) and a summary. Exit status 0 if the mesh is\n"
                 "valid, 1 if not.",
      .positionals = {"MESH"},
      .options = {{{"--max-per-kind"}, Arity::value, "N", "list at most N problems of each kind (default: all)"},
                  help_option},
      .run = run_check,
  });
  c.push_back({
      .name = "convert",
      .brief = "convert between .mesh .meshb .msh .ugrid .su2 .vtu",
      .synopsis = "ar3 convert IN OUT [--metric SOL | --ugawg CASE]",
      .summary = "Converts a mesh by extension: reads and writes .mesh .meshb .msh .ugrid (.b8.ugrid .lb8.ugrid,\n"
                 "with the .mapbc beside it) .su2 .vtu (doc/formats.md).\n"
                 "A .vtu also gets the cell data \"quality\" (UGAWG mean ratio in the metric, identity by\n"
                 "default) and \"subdomain\", and the point data \"metric\" when a metric is given.",
      .positionals = {"IN", "OUT"},
      .options = {metric_option, ugawg_option, metric_scale_option, gmsh_binary_option, vtu_ascii_option, vtu_triangles_option, vtu_tets_only_option, help_option},
      .run = run_convert,
  });
  c.push_back({
      .name = "plot",
      .brief = "SVG histograms of quality and edge length, and a cut of the mesh",
      .synopsis = "ar3 plot MESH [--metric SOL | --ugawg CASE] [--cut x|y|z=VALUE] -o PREFIX",
      .summary = "Writes PREFIX-quality.svg (quality histogram), PREFIX-length.svg (edge length histogram)\n"
                 "and PREFIX-cut.svg (the tetrahedra cut by a plane, colored by quality).",
      .positionals = {"MESH"},
      .options = {metric_option,
                  ugawg_option,
           metric_scale_option,
                  {{"--cut"}, Arity::value, "AXIS=VALUE", "cutting plane of PREFIX-cut.svg (default z=0.5)"},
                  {{"--window"}, Arity::value, "U0,U1,V0,V1", "zoom of the cut: the plane's two other coordinates, in order"},
                  {{"-o", "--output"}, Arity::value, "PREFIX", "prefix of the three .svg files (required)"},
                  help_option},
      .run = run_plot,
  });
  c.push_back({
      .name = "adapt",
      .brief = "adapt a mesh to a metric field (mmg3d-like options)",
      .synopsis = "ar3 adapt IN [--metric SOL | --ugawg CASE] -o OUT [options]\n"
                  "       ar3 adapt -in IN -sol SOL -out OUT [-hmin H] [-hmax H] [-hgrad B]   (mmg3d spellings)",
      .summary = "Adapts the tetrahedral mesh IN to a metric by local operations (split, collapse, swap, smooth)\n"
                 "and writes OUT (.mesh .meshb .msh .ugrid .su2 .vtu). Prints a progress line per pass and the statistics\n"
                 "of the result. The input is validated first. With --metric SOL the metric of the result is\n"
                 "written beside OUT with SOL's extension (out.mesh -> out.sol). Without a metric, the identity\n"
                 "bounded by --hmin/--hmax: --hmax 0.1 asks for a uniform mesh of size 0.1.",
      .positionals = {"IN"},
      .options =
          {{{"-in"}, Arity::value, "IN", "the input mesh (mmg3d spelling of the positional IN)"},
           metric_option,
           ugawg_option,
           metric_scale_option,
           {{"--boundary-layer"},
            Arity::flag,
            "",
            "the boundary-layer metric of eq. 11 (Section 3.4), evaluated exactly at every point by a\n"
            "distance query to the body (--body, --h0, --growth, [--law, --layers]; with --metric SOL:\n"
            "intersected with it): the metric route to boundary layers (doc/boundary_layers.md)"},
           {{"--body"}, Arity::value, "IDS", "with --boundary-layer: the body's patch ids"},
           {{"--h0"}, Arity::value, "H", "with --boundary-layer: the first layer's height"},
           {{"--growth"}, Arity::value, "Q", "with --boundary-layer: the growth of the layer law"},
           {{"--law"}, Arity::value, "LAW", "with --boundary-layer: geometric (default) or exponential"},
           {{"--layers"}, Arity::value, "K", "with --boundary-layer: the number of layers (default 10)"},
           {{"-o", "-out", "--output"}, Arity::value, "OUT", "the adapted mesh (required)"},
           {{"--hgrad", "-hgrad"}, Arity::value, "B", "gradation of the metric, B > 1 (default: none; B <= 1: none)"},
           {{"--hmin", "-hmin"}, Arity::value, "H", "smallest size allowed (default: none)"},
           {{"--hmax", "-hmax"}, Arity::value, "H", "largest size allowed (default: none)"},
           {{"--max-passes"}, Arity::value, "N", "size passes per cycle at most (default 10)"},
           {{"--max-elements"}, Arity::value, "N",
            "refuse, before any work, a metric whose complexity asks for more than N tets\n"
            "(default 5e7, about 20 GB at ~400 bytes per tet)"},
           {{"--max-vertex-ratio"}, Arity::value, "R",
            "growth guard: stop growing when the mesh has more than R x the vertices its metric's\n"
            "complexity predicts (2 per unit; default 4; 0: no guard)"},
           {{"--cycles"},
            Arity::value,
            "N",
            "adapt cycles (default 1); each evaluates the analytic metric at\n"
            "the current vertices, then adapts: the UGAWG protocol (--ugawg only)"},
           {{"--json"}, Arity::value, "REPORT", "write the report of every pass and the final statistics as JSON"},
           {{"--field"}, Arity::value, "SOL", "solution fields at the input vertices to carry along (linear interpolation)"},
           {{"--field-output"}, Arity::value, "FILE", "where the carried fields go (.sol/.solb), at the output vertices"},
           {{"--quiet", "-q"}, Arity::flag, "", "no progress lines (the final statistics are still printed)"},
           {{"--threads"}, Arity::value, "N", "threads for the parts of --parts (default 0: all cores): N changes the time,\n"
                                              "never the mesh (doc/parallel.md)"},
           {{"--parts"}, Arity::value, "K", "parts of the first round (default 1: no parts, the serial engine; 0: from the mesh\n"
                                            "and metric size only; experimental: the worst tet is below the serial one's)"},
           {{"--overwrite"}, Arity::flag, "", "allow an output to be the same file as an input"},
           {{"--validate-each-pass"}, Arity::flag, "", "run the full validity check after every pass (slow)"},
           {{"--profile"}, Arity::flag, "", "time per phase (metric, collapse, split, swap, smooth, gradation, projection, validity), printed and in --json"},
           {{"--geometry"},
            Arity::value,
            "FILE",
            "the true geometry of boundary patches: new and moved boundary points go on it.\n"
            "FILE: the text format (lines 'patch ID plane|sphere|cylinder|cone|torus ...', doc/surfaces.md),\n"
            "or a surface mesh (.stl: patch 1; .mesh/.meshb triangles, refs = patch ids),\n"
            "or a CAD model (.step/.stp, .iges/.igs, .brep; OpenCASCADE): patches matched to faces (doc/cad.md)"},
           {{"--local-parameters"},
            Arity::value,
            "FILE",
            "hmin, hmax and hausd per boundary patch, hmin and hmax per subdomain (as mmg3d's local\n"
            "parameters), by number or by the name the mesh's format carries: lines such as\n"
            "'patch wall hmax=0.01 hausd=0.001', 'subdomain 2 hmin=0.1' (doc/formats.md). A patch's\n"
            "sizes bound the metric at its vertices, a subdomain's in its tets, in place of --hmin/--hmax;\n"
            "a patch's hausd replaces --hausd EPS there (hausd entries need --hausd)"},
           {{"--hausd", "-hausd"},
            Arity::value,
            "EPS",
            "surface metric (eqs. 8-10; the geometry's curvatures, else a quadric fit) for a distance\n"
            "EPS between the mesh and the surface,\n"
            "intersected with the volume metric; 'input': the input surface's own deviation. Without\n"
            "a volume metric, sizes away from the surface are hmax (default: bounding-box diagonal / 10)\n"
            "and --hgrad defaults to 1.3. The surface metric's sizes are at least hmin (default:\n"
            "bounding-box diagonal / 1000; --hmin overrides it) and never fitted across a ridge (--angle)"},
           {{"--exact-curvature"}, Arity::flag, "", "with --hausd and a --geometry of analytic surfaces or a CAD model: the surface\n"
                                                    "metric from the geometry's principal curvatures instead of the quadric fit\n"
                                                    "(the default with such a geometry)"},
           {{"--quadric-fit"}, Arity::flag, "", "with --hausd: the surface metric from the quadric fit of the mesh's own surface\n"
                                                "even when the --geometry gives curvatures"},
           {{"--cad-curvature"}, Arity::flag, "", "with --hausd and a CAD --geometry: the CAD faces' principal curvatures\n"
            "instead of the quadric fit"},
           {{"--cad-association"}, Arity::value, "FILE", "with a CAD --geometry: write per boundary vertex its CAD face (u, v),\n"
            "edge (t) or vertex (format in doc/cad.md)"},
           {{"--angle", "-ar"}, Arity::value, "DEG", "dihedral angle above which a boundary edge is a ridge (default 45)"},
           {{"--nosurf", "-nosurf"}, Arity::flag, "", "keep boundary vertices, edges and faces as they are"},
           gmsh_binary_option,
           vtu_ascii_option,
           vtu_triangles_option, vtu_tets_only_option,
           help_option},
      .epilog = "Outputs are written to a temporary file and renamed, so an interrupted run leaves no partial\n"
                "output under the requested name.",
      .run = run_adapt,
  });
  c.push_back({
      .name = "metric",
      .brief = "the Lp interpolation-error metric of solution fields (eq. 6)",
      .synopsis = "ar3 metric MESH FIELD.sol --lp P (--complexity N | --error E) [--hmin H] [--hmax H] [--hgrad B] -o METRIC.sol",
      .summary = "Recovers the Hessian of every scalar field of FIELD.sol (least squares on the vertex balls),\n"
                 "makes the Lp metric of each (eq. 6), normalized to the complexity N or to the error E (eq. 7),\n"
                 "intersects them, bounds sizes to [hmin, hmax], grades with B > 1, and writes METRIC.sol.",
      .positionals = {"MESH", "FIELD"},
      .options = {{{"--lp"}, Arity::value, "P", "the norm, P >= 1 or inf (default 2)"},
                  {{"--boundary-layer"}, Arity::flag, "", "the boundary-layer metric (eq. 11) of the body patches instead:\nFIELD is then optional (its Lp metric is intersected with it)"},
                  {{"--body"}, Arity::value, "IDS", "with --boundary-layer: the body's patch ids, e.g. 7 or 1,2,7"},
                  {{"--h0"}, Arity::value, "H", "with --boundary-layer: the first layer's height, > 0"},
                  {{"--growth"}, Arity::value, "Q", "with --boundary-layer: the ratio q >= 1 (geometric law h0 q^k)\nor alpha >= 0 (exponential law h0 exp(alpha phi))"},
                  {{"--law"}, Arity::value, "LAW", "with --boundary-layer: geometric (default) or exponential"},
                  {{"--layers"}, Arity::value, "K", "with --boundary-layer: the layer count; the metric is off beyond\nthe K-th layer (default: no limit)"},
                  {{"--background"}, Arity::value, "SOL", "with --boundary-layer: intersect with this metric (.sol)"},
                  {{"--complexity"}, Arity::value, "N", "target complexity (about half the vertex count)"},
                  {{"--error"}, Arity::value, "E", "target interpolation error"},
                  {{"--hmin", "-hmin"}, Arity::value, "H", "smallest size (default: none)"},
                  {{"--hmax", "-hmax"}, Arity::value, "H", "largest size (default: the bounding-box diagonal)"},
                  {{"--hgrad", "-hgrad"}, Arity::value, "B", "gradation B > 1 (default: none)"},
                  {{"-o", "--output"}, Arity::value, "METRIC", "the metric file (.sol/.solb, required)"},
                  {{"--overwrite"}, Arity::flag, "", "allow the output to be an input"},
                  help_option},
      .run = run_metric,
      .optional_positionals = 1,
  });
  c.push_back({
      .name = "layers",
      .brief = "add boundary layers on body patches, layer by layer (Section 4.2)",
      .synopsis = "ar3 layers IN --body IDS --h0 H --growth Q [--layers K] -o OUT",
      .summary = "Builds the distance map to the body patches IDS and, for K layers of heights h0 q^k, inserts\n"
                 "at every body vertex a point at the layer height along the edge closest to grad phi, aligns\n"
                 "it with grad phi and swaps edges to raise the quality in the boundary-layer metric. The\n"
                 "mesh away from the body is kept. Columns stop (and are reported) where layers would collide\n"
                 "or a point cannot be inserted without an invalid tet. Prints the figures of the layers.",
      .positionals = {"IN"},
      .options = {{{"--body"}, Arity::value, "IDS", "the body's patch ids, e.g. 7 or 1,2,7 (required)"},
                  {{"--h0"}, Arity::value, "H", "the first layer's height, > 0 (required)"},
                  {{"--growth"}, Arity::value, "Q", "the ratio q >= 1 (geometric law) or alpha >= 0 (exponential; required)"},
                  {{"--method"}, Arity::value, "M", "prisms (default: the front advances, a sheet of prisms per layer)\n"
                   "or paper (a point per column on the edge going up, then edge removal)"},
                  {{"--law"}, Arity::value, "LAW", "geometric (default) or exponential"},
                  {{"--layers"}, Arity::value, "K", "the number of layers (default 10)"},
                  {{"--hmax"}, Arity::value, "H", "largest size of the boundary-layer metric (default: the bounding-box diagonal)"},
                  {{"-o", "--output"}, Arity::value, "OUT", "the mesh with its layers (required)"},
                  {{"--json"}, Arity::value, "REPORT", "also write the figures as JSON"},
                  {{"--overwrite"}, Arity::flag, "", "allow the output to be the input"},
                  help_option},
      .run = run_layers,
  });
  c.push_back({
      .name = "columns",
      .brief = "measure the wall-aligned cells above body patches (any mesh: either boundary-layer route)",
      .synopsis = "ar3 columns IN --body IDS --h0 H --growth Q [--layers K]",
      .summary = "From every vertex of the body patches IDS, walks up the edges within --angle degrees of\n"
                 "grad phi (the edge closest in angle at each step) below 1.2 times the layers' thickness,\n"
                 "and prints how many such cells the columns have, the first cell's height and the vertices\n"
                 "within the layers' thickness: the figures to compare `ar3 layers` with the metric route.",
      .positionals = {"IN"},
      .options = {{{"--body"}, Arity::value, "IDS", "the body's patch ids (required)"},
                  {{"--h0"}, Arity::value, "H", "the first layer's height (required)"},
                  {{"--growth"}, Arity::value, "Q", "the growth of the layer law (required)"},
                  {{"--law"}, Arity::value, "LAW", "geometric (default) or exponential"},
                  {{"--layers"}, Arity::value, "K", "the number of layers (default 10)"},
                  {{"--angle"}, Arity::value, "DEG", "largest angle of a column edge to grad phi (default 15)"},
                  {{"--json"}, Arity::value, "REPORT", "also write the figures as JSON"},
                  help_option},
      .run = run_columns,
  });
  c.push_back({
      .name = "interpolate",
      .brief = "carry solution fields from an old mesh to a new one",
      .synopsis = "ar3 interpolate OLD.mesh OLD.sol NEW.mesh -o NEW.sol",
      .summary = "Locates every vertex of NEW.mesh in OLD.mesh (walk along the adjacency, AABB tree for points\n"
                 "outside) and interpolates every field of OLD.sol there (linear; tensors Log-Euclidean).",
      .positionals = {"OLD", "SOL", "NEW"},
      .options = {{{"-o", "--output"}, Arity::value, "NEW.sol", "the interpolated fields (.sol/.solb; .cgns: NEW with them as FlowSolution; required)"},
                  {{"--overwrite"}, Arity::flag, "", "allow the output to be an input"},
                  help_option},
      .run = run_interpolate,
  });
  c.push_back({
      .name = "loop",
      .brief = "the adaptive loop (field, Lp metric, adapt, interpolate) for an analytic field",
      .synopsis = "ar3 loop MESH --field NAME (--complexity N | --error E) [--lp P] [--cycles K] -o OUT [options]",
      .summary = "Runs the paper's Section 2.2 cycle K times from MESH with an analytic field NAME in place of\n"
                 "a solver: evaluate the field at the vertices, recover its Hessian, make the Lp metric\n"
                 "(normalized to N or E, bounded, graded), adapt, carry the field to the new mesh (reported:\n"
                 "the largest difference to the exact field), and measure the L2 interpolation error. Prints a\n"
                 "line per pass and per cycle. Writes OUT, the field at its vertices beside it (OUT.sol), and\n"
                 "with a .vtu the field (point data named after it) and \"metric\".",
      .positionals = {"MESH"},
      .options = {{{"--field"}, Arity::value, "NAME", "tanh-plane, spherical-shock, shear-layer or quadratic (required)"},
                  {{"--lp"}, Arity::value, "P", "the norm, P >= 1 or inf (default 2)"},
                  {{"--complexity"}, Arity::value, "N", "target complexity (the vertex count is about 2 N)"},
                  {{"--error"}, Arity::value, "E", "target interpolation error"},
                  {{"--cycles"}, Arity::value, "K", "cycles (default 5)"},
                  {{"--uniform"}, Arity::flag, "", "isotropic metric of complexity N instead of the Lp metric\n(the uniform mesh of the same size)"},
                  {{"--metric-interpolation"},
                   Arity::value,
                   "MODE",
                   "metric at new and moved points: background (located in the\n"
                   "mesh it was computed on, default) or neighbours (Log-Euclidean\n"
                   "between the point's current neighbours)"},
                  {{"--hmin", "-hmin"}, Arity::value, "H", "smallest size (default: none)"},
                  {{"--hmax", "-hmax"}, Arity::value, "H", "largest size (default: the bounding-box diagonal)"},
                  {{"--hgrad", "-hgrad"}, Arity::value, "B", "gradation of the metric, B > 1 (default: none)"},
                  {{"--max-passes"}, Arity::value, "N", "size passes per cycle at most (default 10)"},
                  {{"-o", "--output"}, Arity::value, "OUT", "the last mesh (.mesh .meshb .msh .ugrid .su2 .vtu, required)"},
                  {{"--metric-output"}, Arity::value, "FILE", "also write the last metric (.sol/.solb)"},
                  {{"--json"}, Arity::value, "REPORT", "write every cycle's report (passes, errors, statistics) as JSON"},
                  {{"--quiet", "-q"}, Arity::flag, "", "no progress lines (the cycle table is still printed)"},
                  {{"--overwrite"}, Arity::flag, "", "allow an output to be the input"},
                  {{"--validate-each-pass"}, Arity::flag, "", "run the full validity check after every pass (slow)"},
                  gmsh_binary_option,
                  vtu_ascii_option,
                  vtu_tets_only_option,
                  help_option},
      .epilog = field_list(),
      .run = run_loop,
  });
  c.push_back({
      .name = "distance",
      .brief = "distance of a mesh's boundary to the true geometry, per patch",
      .synopsis = "ar3 distance MESH --geometry FILE [--json FILE]",
      .summary = "For every boundary patch the geometry has, the largest and mean distance of the patch's\n"
                 "vertices, triangle centroids and edge midpoints to the surface (closest-point projection).",
      .positionals = {"MESH"},
      .options = {{{"--geometry"}, Arity::value, "FILE", "the geometry (text format, .stl, a surface .mesh or a CAD model; see ar3 adapt --help)"},
                  {{"--json"}, Arity::value, "FILE", "also write the figures as JSON"},
                  help_option},
      .run = run_distance,
  });
  c.push_back({
      .name = "error",
      .brief = "the L2 interpolation error of a mesh (or of a solution) for an analytic field",
      .synopsis = "ar3 error MESH --field NAME [--solution SOL] [--json FILE]",
      .summary = "Prints the L2 and largest error of the linear interpolant of the analytic field NAME on MESH\n"
                 "(exact integration of degree 7 per tetrahedron). With --solution, also compares the first\n"
                 "field of SOL with the exact field at the vertices, and gives the L2 error of its interpolant.",
      .positionals = {"MESH"},
      .options = {{{"--field"}, Arity::value, "NAME", "tanh-plane, spherical-shock, shear-layer or quadratic (required)"},
                  {{"--solution"}, Arity::value, "SOL", "vertex values to compare (.sol/.solb, first field scalar)"},
                  {{"--json"}, Arity::value, "FILE", "also write the figures as JSON"},
                  help_option},
      .epilog = field_list(),
      .run = run_error,
  });
  return c;
}

std::string main_help(const std::vector<Command>& cmds) {
  std::string s =
      "usage: ar3 COMMAND [ARGS] [OPTIONS]\n\n"
      "Anisotropic remeshing of tetrahedral meshes (Anisotropic_remeshing_3).\n\ncommands:\n";
  for (const Command& c : cmds) {
    s += "  " + c.name + std::string(c.name.size() < 13 ? 13 - c.name.size() : 1, ' ') + c.brief + "\n";
  }
  s += "\nRun 'ar3 COMMAND --help' for the options of a command. Reference: doc/ar3.md\n";
  return s;
}

}  // namespace

#ifdef AR3_HAVE_OCCT
// Under LeakSanitizer: OpenCASCADE's STEP and IGES readers keep static tables
// they never free (allocated through Standard_MMgrRaw); not leaks of ours.
extern "C" const char* __lsan_default_suppressions() { return "leak:Standard_MMgrRaw\nleak:IFSelect_Editor\n"; }
#endif

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  // SIGINT/SIGTERM/SIGHUP: remove the temporary outputs being written, then die by the signal.
  io::install_signal_cleanup("ar3");
  const std::vector<Command> cmds = commands();
  if (argc < 2) {
    std::cerr << main_help(cmds);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    std::cout << main_help(cmds);
    return 0;
  }
  const Command* cmd = nullptr;
  for (const Command& c : cmds)
    if (c.name == name) cmd = &c;
  if (!cmd) {
    std::cerr << "ar3: unknown command '" << name << "'\nTry 'ar3 --help' for the list of commands.\n";
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg == "--help" || arg == "-h") {
      std::cout << help_text(*cmd);
      return 0;
    }
  }
  try {
    return cmd->run(parse(*cmd, argc, argv, 2));
  } catch (const Usage_error& e) {
    std::cerr << "ar3 " << cmd->name << ": " << e.message << "\nTry 'ar3 " << cmd->name << " --help'.\n";
    return 2;
  } catch (const std::exception& e) {  // ar3::Error and anything else (bad_alloc...)
    std::cout.flush();
    std::string message = e.what();
    while (!message.empty() && message.back() == '\n') message.pop_back();
    std::cerr << "ar3: error: " << message << "\n";
    return 1;
  }
}
