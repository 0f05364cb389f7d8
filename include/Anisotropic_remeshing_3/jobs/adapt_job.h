// Anisotropic_remeshing_3 — the adaptation job of `ar3 adapt`: a mesh file,
// a metric from wherever the request says (a .sol, a UGAWG case, the surface
// metric of --hausd, the boundary-layer metric, local parameters, or their
// intersections), the true geometry, carried solution fields; checked before
// any work, then adapted, validated and written.
//
//   Adapt_job job{.input = "in.mesh", .output = "out.vtu"};
//   job.metric.ugawg_case = "linear";
//   job.cycles = 6;
//   const Adapt_job_result r = run_adapt_job(job, std::cout);   // progress lines on std::cout
//   std::cout << adapt_job_summary(job, r);
//
// make_metric_field() is the one place where a request becomes a field: every
// combination is an Any_metric_field_3, so the engine is instantiated once,
// and the field owns what it is made of (the background meshes, the body and
// its distance map), so it can be kept, copied or returned on its own.
#ifndef ANISOTROPIC_REMESHING_3_JOBS_ADAPT_JOB_H
#define ANISOTROPIC_REMESHING_3_JOBS_ADAPT_JOB_H

#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/boundary_layers.h>
#include <Anisotropic_remeshing_3/jobs/geometry_source.h>
#include <Anisotropic_remeshing_3/geometry/surface_distance.h>
#include <Anisotropic_remeshing_3/io/local_parameters.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/jobs/metric_source.h>
#include <Anisotropic_remeshing_3/metric_fields/any_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/boundary_layer_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/geometric_surface_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/intersection_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/local_parameters.h>
#include <Anisotropic_remeshing_3/metric_fields/lp_metric.h>
#include <Anisotropic_remeshing_3/metric_fields/surface_metric.h>
#ifdef AR3_HAVE_OCCT
#include <Anisotropic_remeshing_3/metric_fields/cad_surface_metric.h>
#endif
#include <Anisotropic_remeshing_3/parallel/partition.h>
#include <Anisotropic_remeshing_3/plot.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// What `ar3 adapt` is asked (doc/ar3.md): plain values, every default the documented one.
struct Adapt_job {
  std::string input{}, output{};  ///< the mesh files (output by extension)
  Metric_source metric{};         ///< --metric / --ugawg / --metric-scale
  int cycles = 1;                 ///< --cycles (an analytic metric only)
  /// --hmin/--hmax/--hgrad/--max-passes/--threads/--parts/--nosurf/...; the
  /// growth guard at 4 × the predicted vertices, as ar3's default.
  Adapt_parameters params{.max_vertex_ratio = 4.0};
  bool hmin_given = false;      ///< --hmin was given (else --hausd bounds its sizes by the model's size)
  bool hgrad_given = false;     ///< --hgrad was given (else --hausd alone grades at 1.3)
  bool boundary_layer = false;  ///< --boundary-layer: M_bl of eq. 11 on the patches `body`
  std::string body{};           ///< --body IDS
  Boundary_layer_law layer_law{};
  std::string geometry{};                   ///< --geometry FILE
  std::optional<double> hausd{};            ///< --hausd EPS (0: 'input', the input surface's own deviation)
  bool exact_curvature = false;             ///< --exact-curvature
  bool cad_curvature = false;               ///< --cad-curvature
  bool quadric_fit = false;                 ///< --quadric-fit
  bool surface_field = false;               ///< --surface-field: the surface metric evaluated at each point
  std::string cad_association{};            ///< --cad-association FILE (written)
  Classification_options classification{};  ///< --angle
  std::string local_parameters{};           ///< --local-parameters FILE
  std::string field{}, field_output{};      ///< --field SOL --field-output FILE
  std::string report{};                     ///< --json REPORT: checked against the other files; written by the caller
  double max_elements = 5e7;                ///< --max-elements
  bool quiet = false, overwrite = false;
  io::Write_options write{};
};

/// What an adapt job made (its files are written by then).
struct Adapt_job_result {
  Mesh_data mesh{};                 ///< the result, as written
  std::vector<Metric_3> metrics{};  ///< the metric at its vertices
  Mesh_statistics statistics{};
  std::vector<Adapt_report> reports{};  ///< one per cycle
  std::string metric_name{};            ///< what the metric was, in words
  std::string solution_output{};        ///< the metric written beside the mesh (with --metric), or empty
  double seconds = 0.0;                 ///< of the cycles
  Operation_counts total{};
  std::string geometry_text{};  ///< projections onto the geometry and vertices left off it
};

namespace jobs {

/// The metric file written beside the output (out.mesh -> out.sol/.solb), with a .sol metric.
inline std::string solution_output(const Adapt_job& job) {
  if (job.metric.solution_path.empty()) return {};
  const std::string ext = text_format::lower_extension(job.metric.solution_path) == ".solb" ? ".solb" : ".sol";
  return std::filesystem::path(job.output).replace_extension(ext).string();
}

inline std::string metric_name(const Adapt_job& job) {
  if (!job.boundary_layer) return job.metric.description();
  return "the boundary-layer metric" + (job.metric.solution_path.empty() ? "" : " and " + job.metric.solution_path);
}

}  // namespace jobs

/// Throws Request_error when the values do not go together; gives the
/// defaults that depend on others (--hausd alone: hgrad 1.3). Files are not read.
inline void check_adapt_job(Adapt_job& job) {
  using E = Request_error;
  check_metric_source(job.metric);
  Adapt_parameters& p = job.params;
  if (job.input.empty()) throw E("missing IN");
  if (job.output.empty()) throw E("missing -o OUT (or -out OUT)");
  if (job.cycles < 1) throw E("option --cycles: must be >= 1, got " + std::to_string(job.cycles));
  if (job.boundary_layer && !job.metric.ugawg_case.empty())
    throw E("--boundary-layer goes with --metric SOL, not --ugawg");
  if (job.boundary_layer && job.hausd) throw E("--boundary-layer and --hausd: give one of them");
  if (job.boundary_layer) job.layer_law.check();
  if (job.cycles > 1 && !job.metric.solution_path.empty())
    throw E("--cycles " + std::to_string(job.cycles) +
            " needs a metric that can be evaluated at new vertices (--ugawg); a .sol metric is known at the input "
            "vertices only, so it allows a single cycle");
  if (p.hmin < 0.0 || !(p.hmax > 0.0) || p.hmin > p.hmax)
    throw E("--hmin and --hmax: need 0 <= hmin <= hmax and hmax > 0, got hmin = " + text_format::json_number(p.hmin) +
            ", hmax = " + (std::isfinite(p.hmax) ? text_format::json_number(p.hmax) : std::string("inf")));
  if (p.keep_boundary && !job.geometry.empty())
    throw E("--nosurf keeps the boundary as it is: --geometry would not be used");
  if (job.hausd && !(*job.hausd >= 0.0 && std::isfinite(*job.hausd)))
    throw E("--hausd: expected a positive number or 'input'");
  if (p.keep_boundary && job.hausd) throw E("--nosurf keeps the boundary as it is: --hausd would not be used");
  if (job.cad_curvature && !job.hausd)
    throw E("--cad-curvature is the curvature of the surface metric: it needs --hausd");
  if ((job.cad_curvature || !job.cad_association.empty()) && !is_cad_model_path(job.geometry))
    throw E(std::string(job.cad_curvature ? "--cad-curvature" : "--cad-association") +
            " needs --geometry MODEL (.step, .stp, .iges, .igs or .brep)");
  if (job.quadric_fit && (job.cad_curvature || job.exact_curvature))
    throw E("--quadric-fit and --exact-curvature (--cad-curvature): give one of them");
  if (job.quadric_fit && !job.hausd) throw E("--quadric-fit is the curvature of the surface metric: it needs --hausd");
  if (job.surface_field && (!job.hausd || job.geometry.empty() || job.quadric_fit || job.metric.given()))
    throw E(
        "--surface-field evaluates the surface metric of --hausd from the --geometry's curvatures: it needs "
        "--hausd and a --geometry of analytic surfaces or a CAD model, and no --quadric-fit, --metric or --ugawg");
  if (job.cad_curvature) job.exact_curvature = true;
  if (job.exact_curvature && !job.hausd)
    throw E("--exact-curvature is the curvature of the surface metric: it needs --hausd");
  if (job.exact_curvature && job.geometry.empty())
    throw E("--exact-curvature needs a --geometry of analytic surfaces (.geometry) or a CAD model");
  const double angle = job.classification.ridge_angle_degrees;
  if (!(angle > 0.0 && angle < 180.0))
    throw E("--angle: expected a dihedral angle in degrees in (0, 180), got " + text_format::json_number(angle));
  if (job.hausd && !job.hgrad_given && !job.metric.given())
    p.hgrad = 1.3;  // as mmg3d: the surface metric alone is graded into the volume
  if (!(job.max_elements > 0.0)) throw E("--max-elements: expected a positive number");
  if (!(p.max_vertex_ratio >= 0.0)) throw E("--max-vertex-ratio: expected a number >= 0 (0: no guard)");
  if (!job.local_parameters.empty() && p.parts != 1)
    throw E("--local-parameters and --parts " + std::to_string(p.parts) +
            ": the local sizes are looked up on the input mesh, which a part is not; give one of them");

  // Outputs: checked before any work, so a long run is not lost at the end.
  jobs::check_mesh_output(job.output);
  jobs::check_output_folder(job.output);
  const std::string solution_out = jobs::solution_output(job);
  if (job.field.empty() != job.field_output.empty())
    throw E("--field SOL and --field-output FILE go together (the fields carried and where they go)");
  if (!job.field_output.empty()) {
    jobs::check_output_folder(job.field_output);
    for (const std::string& o : {job.output, solution_out, job.report})
      if (jobs::same_path(job.field_output, o))
        throw E("--field-output " + job.field_output + ": would overwrite another output of this run");
  }
  if (!job.overwrite) {
    std::vector<std::string> inputs = {job.input, job.metric.solution_path, job.field, job.local_parameters};
    for (const std::string& o : {job.output, solution_out, job.report, job.field_output})
      if (!o.empty())
        for (const std::string& i : inputs)
          if (!i.empty()) io::check_not_same_file(i, o);
  }
  if (!job.report.empty()) jobs::check_output_folder(job.report);
  if (jobs::same_path(job.report, job.output) || jobs::same_path(job.report, solution_out))
    throw E("--json " + job.report + ": the report would overwrite another output of this run");
  if (!job.cad_association.empty()) {
    jobs::check_output_folder(job.cad_association);
    for (const std::string& o : {job.output, solution_out, job.report, job.field_output, job.input, job.geometry})
      if (jobs::same_path(job.cad_association, o))
        throw E("--cad-association " + job.cad_association + ": would overwrite another file of this run");
  }
}

/// The metric field of a job, built once the input is read: the request's
/// metric (a .sol located in the input, a UGAWG case, the identity), the
/// surface metric of --hausd, the boundary-layer metric, and their
/// intersections. `cycles` says how many cycles the field allows (a .sol: 1).
/// Self-contained: it refers to nothing make_metric_field() was given.
struct Job_metric_field {
  Any_metric_field_3 field;
  int cycles = 1;
  std::string description{};  ///< the lines the job prints about its metric, before adapting
};

namespace jobs {

/// The surface metric evaluated at each point from the geometry's curvatures
/// (metric_fields/geometric_surface_metric_field.h), ε = `epsilon` (the
/// resolved --hausd); nullopt when the geometry does not describe every patch
/// of `input` (the vertex-based metric is used then).
inline std::optional<Any_metric_field_3> geometric_surface_field(const Geometry_file& geometry, const Mesh_data& input,
                                                                 Geometric_surface_metric_parameters p,
                                                                 double epsilon) {
  p.surface.hausdorff = epsilon;
  if (!(epsilon > 0.0)) return std::nullopt;
  auto describes_all = [&](const auto& g) {
    for (int ref : input.triangle_refs)
      if (!g.has_patch(ref)) return false;
    return true;
  };
  if (const auto a = geometry.shared_analytic(); a && describes_all(*a))
    return Any_metric_field_3(Geometric_surface_metric_field<Analytic_geometry_3>(a, input, p));
#ifdef AR3_HAVE_OCCT
  if (const auto c = geometry.shared_cad(); c && describes_all(*c))
    return Any_metric_field_3(Geometric_surface_metric_field<Cad_geometry_3>(c, input, p));
#endif
  return std::nullopt;
}

}  // namespace jobs

/// The field `job` asks for on `input` (its mesh `mesh`, its geometry `geometry`
/// if any, its local parameters `local` for the per-patch hausd): the one
/// function where the command line's request becomes a field. The result
/// holds everything it needs (nothing refers to the arguments once it is
/// made). `job.params.hmax` gets the surface metric's default (a tenth of the
/// diagonal) when only --hausd sets the sizes; `job.params.hausd` the surface
/// tolerance when a geometry is given. Local size bounds are not in the field:
/// they need the mesh being adapted (run_adapt_job wraps the field in a
/// Local_size_field on it).
inline Job_metric_field make_metric_field(Adapt_job& job, const Mesh_data& input, const Tet_mesh_3& mesh,
                                          const Geometry_file* geometry, const Local_parameters* local) {
  Adapt_parameters& p = job.params;
  std::ostringstream text;
  struct {
    std::optional<Background_metric_field> solution, surface;
    std::optional<Boundary_layer_metric_field> boundary_layer;
    std::optional<Any_metric_field_3> geometric;
  } parts;
  // A .sol metric is known at the input vertices: new and moved points take it
  // located in the input mesh (not from their changing neighbours).
  if (!job.metric.solution_path.empty())
    parts.solution.emplace(input, read_metric_field(job.metric.solution_path, input, job.metric.scale).metrics());
  // The surface metric (eqs. 8-10) of the input boundary, intersected with
  // the volume metric. Without a volume metric the volume sizes are hmax
  // (default: a tenth of the bounding-box diagonal) graded from the surface.
  if (job.hausd) {
    // The geometric sizes' default bounds, relative to the model's size
    // (doc/surfaces.md): hmax = diagonal / 10, hmin = diagonal / 1000 (as
    // mmg3d's defaults); --hmin/--hmax override them. They bound the surface
    // metric only: a --metric or --ugawg metric is bounded by --hmin/--hmax alone.
    const double diagonal = detail::bounding_box_diagonal(input);
    double hmax = p.hmax;
    if (!std::isfinite(hmax)) {
      hmax = 0.1 * diagonal;
      if (!job.metric.given()) p.hmax = hmax;
    }
    const double surface_hmin = job.hmin_given ? p.hmin : std::min(1e-3 * diagonal, hmax);
    const Surface_metric_parameters sp{.hausdorff = *job.hausd,
                                       .hmin = surface_hmin,
                                       .hmax = hmax,
                                       .ridge_angle_degrees = job.classification.ridge_angle_degrees,
                                       .patch_hausdorff = local ? local->patch_hausdorff() : std::map<int, double>{}};
    // A geometry that knows its curvatures (analytic surfaces, a CAD model)
    // gives them by default: the metric then follows the geometry, not the
    // facets of the current mesh, and repeating a run is nearly a fixed point.
    bool curvature_known = geometry && geometry->analytic();
#ifdef AR3_HAVE_OCCT
    curvature_known = curvature_known || (geometry && geometry->cad());
#endif
    if (!job.quadric_fit && curvature_known) job.exact_curvature = true;
    if (job.exact_curvature && !geometry->analytic() && !is_cad_model_path(job.geometry))
      throw Request_error("--exact-curvature needs a --geometry of analytic surfaces (.geometry) or a CAD model, not " +
                          job.geometry);
    Surface_metric_report report;
    std::vector<Metric_3> sm;
    if (job.exact_curvature && geometry->analytic())
      sm = analytic_surface_metric(input, *geometry->analytic(), sp, &report);
#ifdef AR3_HAVE_OCCT
    else if (job.exact_curvature && geometry->cad())
      sm = cad_surface_metric(input, *geometry->cad(), sp, &report);
#endif
    else
      sm = surface_metric(input, sp, &report);
    // --surface-field (the geometry's curvatures alone, no --metric, --ugawg):
    // the metric at the point itself, graded over the distance to the surface,
    // so it does not depend on the mesh being adapted; the engine's edge
    // gradation is then off. Not the default: doc/cad.md, "One field for every cycle".
    std::optional<Any_metric_field_3> geometric =
        job.surface_field && job.exact_curvature && !job.metric.given() && p.hgrad > 1.0
            ? jobs::geometric_surface_field(*geometry, input, {sp, p.hgrad, p.gradation_law}, report.hausdorff)
            : std::nullopt;
    if (parts.solution) {
      for (std::size_t v = 0; v < sm.size(); ++v) sm[v] = intersection(parts.solution->metrics()[v], sm[v]);
      parts.solution.emplace(input, std::move(sm));
    } else if (geometric) {
      parts.geometric = std::move(geometric);
    } else {
      parts.surface.emplace(input, std::move(sm));
    }
    if (geometry) p.hausd = report.hausdorff;  // the engine's geometric split check (adapt.h)
    text << "surface metric: Hausdorff tolerance " << report.hausdorff << " (input surface deviation "
         << report.input_deviation << "), " << report.surface_vertices << " boundary vertices, hmin " << surface_hmin
         << ", hmax " << (std::isfinite(p.hmax) ? p.hmax : 0.1 * diagonal) << ", hgrad " << p.hgrad << "\n";
    if (job.exact_curvature) text << "surface metric: principal curvatures of the geometry (not the quadric fit)\n";
    if (parts.geometric) {
      text << "surface metric: evaluated at each point from the geometry, graded over the distance to the surface at "
           << p.hgrad << " (not along the mesh's edges)\n";
      p.hgrad = 0.0;
    }
  }
  // --boundary-layer: M_bl from the input's body patches, at any point.
  if (job.boundary_layer) {
    auto body = std::make_shared<const Body_surface>(mesh, parse_patch_ids(job.body));
    auto distance = std::make_shared<const Distance_map>(distance_map(mesh, *body));
    const double hmax = std::isfinite(p.hmax) ? p.hmax : detail::bounding_box_diagonal(input);
    parts.boundary_layer.emplace(std::move(body), std::move(distance), job.layer_law, hmax);
    const Boundary_layer_law& law = job.layer_law;
    text << "boundary-layer metric (eq. 11) on patches " << job.body << ": h0 " << law.h0 << ", growth " << law.growth
         << ", " << law.layers << " layers, thickness " << law.thickness() << ", hmax " << parts.boundary_layer->hmax()
         << (parts.solution ? ", intersected with the --metric" : "") << "\n";
  }
  using Any = Any_metric_field_3;
  const int cycles = job.cycles;
  auto made = [&](Any field, int n) { return Job_metric_field{std::move(field), n, text.str()}; };
  if (parts.boundary_layer && parts.solution)
    return made(Any(Intersection_metric_field(std::move(*parts.boundary_layer), std::move(*parts.solution))), 1);
  if (parts.boundary_layer) return made(Any(std::move(*parts.boundary_layer)), cycles);
  if (parts.solution) return made(Any(std::move(*parts.solution)), 1);
  if (!job.metric.ugawg_case.empty() && parts.surface)
    return made(Any(Intersection_metric_field(analytic_metric(job.metric), std::move(*parts.surface))), cycles);
  if (!job.metric.ugawg_case.empty()) return made(Any(analytic_metric(job.metric)), cycles);
  if (parts.surface) return made(Any(std::move(*parts.surface)), cycles);
  if (parts.geometric) return made(std::move(*parts.geometric), cycles);
  return made(Any(Analytic_metric_field([](const Vector_3&) { return Metric_3(); })), cycles);
}

namespace jobs {

/// Refuses a metric whose complexity asks for more than `max_elements` tets (before any work).
template <class Field>
double predicted_tets(const Field& field, const Mesh_data& input, const Adapt_parameters& p, double max_elements) {
  const Bounded_metric_field bounded{Metric_field_ref(field), p.hmin, p.hmax, p.max_anisotropy};
  std::vector<Metric_3> m(input.points.size());
  for (Index v = 0; v < m.size(); ++v)
    m[v] = metric_at_vertex(bounded, v, Vector_3(input.points[v][0], input.points[v][1], input.points[v][2]));
  const double complexity = metric_complexity(input, m);
  const double tets = complexity / 0.11785113019775792;  // the regular unit tet's volume
  if (!(tets <= max_elements)) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "the metric asks for about %.3g tetrahedra (complexity %.3g; about %.3g GB at ~400 bytes per tet), "
                  "more than --max-elements %.3g: coarsen the metric (--hmin, --hmax, --metric-scale) or raise "
                  "--max-elements",
                  tets, complexity, tets * 400.0 / 1e9, max_elements);
    throw Error(text);
  }
  return tets;
}

/// Fields at the input's vertices that ride along (--field), checked finite.
inline std::vector<Vertex_field> carried_fields(const Solution_data& sol, const std::string& path) {
  std::vector<Vertex_field> fields{};
  for (const Field_data& f : sol.fields) {
    for (std::size_t i = 0; i < f.values.size(); ++i)
      if (!std::isfinite(f.values[i]))
        throw Error(path + ": vertex " + std::to_string(i / field_size(f.kind) + 1) + ": value is not a finite number");
    fields.push_back({field_size(f.kind), f.values});
  }
  return fields;
}

/// The carried fields at the result's vertices (renumbered by `old_to_new`).
inline Solution_data renumbered_fields(const Solution_data& carried, const std::vector<Vertex_field>& fields,
                                       const std::vector<Index>& old_to_new, std::size_t vertex_count) {
  Solution_data out;
  out.vertex_count = vertex_count;
  for (std::size_t k = 0; k < carried.fields.size(); ++k) {
    Field_data f = carried.fields[k];
    const int n = fields[k].components;
    f.values.assign(vertex_count * n, 0.0);
    for (std::size_t v = 0; v < old_to_new.size(); ++v)
      if (old_to_new[v] != invalid_index)
        for (int c = 0; c < n; ++c) f.values[old_to_new[v] * n + c] = fields[k].values[v * n + c];
    out.fields.push_back(std::move(f));
  }
  return out;
}

}  // namespace jobs

/// Runs `job` (checked first by check_adapt_job): reads, validates, adapts
/// (progress lines on `log` unless job.quiet), checks the result, writes the
/// mesh, the metric beside it (with --metric), the carried fields and the CAD
/// association. The --json report is the caller's (adapt_job_json in ar3).
inline Adapt_job_result run_adapt_job(Adapt_job job, std::ostream& log) {
  check_adapt_job(job);
  Adapt_parameters& p = job.params;
  Adapt_job_result result;
  result.metric_name = jobs::metric_name(job);
  result.solution_output = jobs::solution_output(job);
  // --local-parameters FILE: parsed before the mesh is read (a bad file fails fast).
  std::optional<io::Local_parameter_file> local_file;
  if (!job.local_parameters.empty()) local_file = io::read_local_parameters(job.local_parameters);
  // Input: read and validated before anything else.
  const Mesh_data input = io::read_mesh(job.input);
  throw_if_invalid(input, job.input);
  // The local parameters' ids in the input; the global bounds move into them
  // when adapt() runs (a patch's hmin/hmax replace --hmin/--hmax there), so adapt() gets none.
  std::optional<Local_parameters> local{};
  if (local_file) {
    local = io::resolve_local_parameters(*local_file, input, job.input, {p.hmin, p.hmax});
    if (!local->patch_hausdorff().empty() && !job.hausd)
      throw Request_error(job.local_parameters +
                          ": hausd is given for some patches: it needs --hausd EPS (the surface "
                          "metric; EPS for the other patches)");
  }
  std::optional<Geometry_file> geometry{};
  if (!job.geometry.empty()) {
    geometry.emplace(job.geometry, input);
    p.geometry = &geometry->projector();
  }
  // The input's boundary triangles, curved by their vertex normals: curved
  // patches without a true geometry are smoothed on that surface (it never
  // drifts to the input facets' error).
  std::optional<Reference_surface_3> initial_surface;
  std::optional<Boundary_projector> initial_projector{};
  if (!input.triangles.empty() && !p.keep_boundary) {
    initial_surface.emplace(input, job.input, Reference_surface_3::Interpolation::curved);
    initial_projector.emplace(*initial_surface);
    p.initial_surface = &*initial_projector;
  }
  Tet_mesh_3 mesh(input, job.classification);
  const Job_metric_field metric =
      make_metric_field(job, input, mesh, geometry ? &*geometry : nullptr, local ? &*local : nullptr);

  const bool quiet = job.quiet;
  if (!quiet) {
    log << "adapting " << job.input << " (" << input.points.size() << " vertices, " << input.tetrahedra.size()
        << " tetrahedra) to " << result.metric_name << "\n"
        << metric.description;
    if (geometry) log << "geometry: " << geometry->description() << "\n";
#ifdef AR3_HAVE_OCCT
    if (geometry && geometry->cad()) log << geometry->cad()->association_text();
#endif
    if (p.keep_boundary) log << "boundary kept as it is (--nosurf)\n";
    if (local)
      log << "local parameters (" << job.local_parameters << "): " << io::local_parameters_summary(*local, input)
          << "\n";
  }
  const int cycles = metric.cycles;
  Cycle_callbacks cb;
  if (!quiet)
    cb.on_pass = [&](int cycle, const Pass_report& r) { log << pass_line(r, cycles > 1 ? cycle : 0) << std::endl; };
  if (p.validate_each_pass)
    cb.validator = [&](int cycle, int pass) {
      throw_if_invalid(mesh.to_mesh_data(), "mesh after cycle " + std::to_string(cycle) + ", pass " +
                                                std::to_string(pass) + " (an internal error: please report it)");
    };
  // Solution fields that ride along (--field): linear interpolation at new vertices.
  std::optional<Solution_data> carried{};
  std::vector<Vertex_field> vertex_fields{};
  if (!job.field.empty()) {
    carried = io::read_solution(job.field);
    io::check_solution_size(*carried, input.points.size(), job.field);
    vertex_fields = jobs::carried_fields(*carried, job.field);
  }
  std::vector<Vertex_field>* fields = carried ? &vertex_fields : nullptr;

  std::vector<Metric_3> final_metrics{};
  auto run = [&](const auto& field, const Adapt_parameters& q) {
    // The size the metric asks for, before any work (its complexity at the
    // input's vertices, sizes bounded as adapt() bounds them): refused above
    // max_elements; and the growth guard of adapt() at max_vertex_ratio x that.
    try {
      const double tets = jobs::predicted_tets(field, input, q, job.max_elements);
      if (!quiet) log << "predicted size: ~" << std::llround(tets) << " tets\n" << pass_line_header(cycles > 1) << "\n";
    } catch (const Error& e) {
      throw Error(job.input + ": " + e.what());
    }
    if (const std::size_t layer_tets = count_boundary_layer_tets(mesh); layer_tets > 0) {
      // Layers marked by `ar3 layers` (doc/boundary_layers.md): kept frozen, the mesh above adapted.
      for (int c = 1; c <= cycles; ++c) {
        Frozen_layers_report fr;
        Adapt_parameters qc = q;
        qc.keep_metrics = c == cycles;
        if (fields) qc.vertex_fields = vertex_fields;
        Adapt_result r = adapt_above_boundary_layers(mesh, field, qc, &fr);
        if (c == cycles) final_metrics = std::move(r.metrics);
        if (fields) vertex_fields = std::move(r.vertex_fields);
        result.reports.push_back(std::move(r));
        if (!quiet)
          log << "cycle " << c << ": " << fr.layer_tets << " boundary-layer tets kept, " << fr.interface_faces
              << " faces between them and the mesh above frozen\n";
      }
    } else {
      result.reports = adapt_cycles(mesh, field, q, cycles, cb, &final_metrics, fields);
    }
  };
  if (!local) {
    run(metric.field, p);
  } else {
    local->hmin = p.hmin, local->hmax = p.hmax;  // as set by now (--hausd gives hmax a default)
    Adapt_parameters unbounded = p;              // the global bounds are in *local
    unbounded.hmin = 0.0, unbounded.hmax = std::numeric_limits<double>::infinity();
    run(Local_size_field(metric.field, mesh, *local), unbounded);
  }
  if (!quiet)
    for (const auto& r : result.reports)
      for (const auto& x : r.rounds)
        log << "round " << x.round << ": " << x.parts << " parts (" << x.adapted_tets << " tets, " << x.cut_faces
            << " cut faces) on " << r.threads << " threads: " << x.seconds << " s (extract " << x.extract_seconds
            << ", adapt " << x.adapt_seconds << " [parts: sum " << x.part_seconds_sum << ", longest "
            << x.part_seconds_max << "], merge " << x.merge_seconds << ")\n";
  for (std::size_t c = 0; c < result.reports.size(); ++c)
    if (!result.reports[c].stopped.empty())
      log << "growth guard (cycle " << c + 1 << "): " << result.reports[c].stopped << "\n";

  std::vector<Index> old_to_new{};
  result.mesh = mesh.to_mesh_data(&old_to_new);
  copy_names(input, result.mesh);
  result.metrics.assign(result.mesh.points.size(), Metric_3());
  for (std::size_t v = 0; v < old_to_new.size() && v < final_metrics.size(); ++v)
    if (old_to_new[v] != invalid_index) result.metrics[old_to_new[v]] = final_metrics[v];
  // The library keeps the mesh valid after every operation; a last check
  // makes sure an invalid mesh is never written.
  throw_if_invalid(result.mesh, "adapted mesh (an internal error: please report it; nothing was written)");
  result.statistics = compute_statistics(result.mesh, result.metrics);
  if (!result.solution_output.empty()) io::write_solution(result.solution_output, to_solution(result.metrics));
  if (carried)
    io::write_solution(job.field_output,
                       jobs::renumbered_fields(*carried, vertex_fields, old_to_new, result.mesh.points.size()));
  jobs::write_mesh_for_users(job.output, result.mesh, result.metrics, job.metric.given() || job.boundary_layer,
                             job.write);
#ifdef AR3_HAVE_OCCT
  if (!job.cad_association.empty())
    write_text_file(job.cad_association, cad_association_text(cad_association_records(result.mesh, *geometry->cad()),
                                                              job.geometry, result.mesh.points.size()));
#endif
  for (const auto& r : result.reports) result.seconds += r.seconds, result.total += r.total;
  if (geometry) {
    std::ostringstream g;
    g << "projection onto the geometry: " << result.total.projections << " vertices moved onto it, "
      << result.total.projections_refused
      << " refused (a tet would have been inverted; the point stayed nearer the straight one)\n";
    const auto off =
        vertices_off_geometry(result.mesh, geometry->projector(), 1e-9 * detail::bounding_box_diagonal(result.mesh));
    if (!off.empty()) {
      g << "  " << off.size() << " boundary vertices left off the geometry (written where they are; a later "
        << "run with the same --geometry puts them back):";
      for (std::size_t k = 0; k < off.size() && k < 10; ++k)
        g << (k ? "," : "") << " vertex " << off[k].vertex + 1 << " (patch " << off[k].patch << ") at "
          << off[k].distance;
      g << (off.size() > 10 ? ", ...\n" : "\n");
    }
    result.geometry_text = g.str();
  }
  return result;
}

/// The closing lines of `ar3 adapt`: the projections, the files written, the
/// statistics of the result and the time per phase (with --profile).
inline std::string adapt_job_summary(const Adapt_job& job, const Adapt_job_result& r) {
  std::ostringstream s;
  s << r.geometry_text << "wrote " << job.output << (r.solution_output.empty() ? "" : " and " + r.solution_output)
    << (job.report.empty() ? "" : " and " + job.report) << " (" << r.seconds << " s)\n"
    << job.output << " (metric: " << r.metric_name << ")\n"
    << format_statistics(r.statistics) << format_phase_times(r.reports);
  return s.str();
}

}  // namespace Anisotropic_remeshing_3

#endif
