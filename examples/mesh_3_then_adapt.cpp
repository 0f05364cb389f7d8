// Example: CGAL Mesh_3 meshes an implicit domain (a torus), then the library
// adapts the complex's triangulation in place to an anisotropic analytic
// metric, and the result is written as .mesh and .vtu.
//
//   mesh_3_then_adapt OUT_PREFIX
//
// writes OUT_PREFIX.mesh and OUT_PREFIX.vtu, prints the statistics, and exits
// non-zero unless the result passes every check: the library's validity check
// of the domain, the exact orientation of every finite cell of the whole
// triangulation (tr.is_valid() + orientation), the subdomain indices (1 inside,
// 0 outside), every boundary facet in the complex, and an improved share of
// unit edges.
//
// The metric: sizes 0.02 across the horizontal plane z = 0 growing to 0.2
// away from it, 0.2 along it (anisotropy ratio up to 10).
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/backends/CGAL_triangulation_3.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/io/vtu.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

namespace ar3 = Anisotropic_remeshing_3;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh_domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Mesh_domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Mesh_criteria = CGAL::Mesh_criteria_3<Tr>;

// A torus around the z axis (radii 1 and 0.4): negative inside. Not convex,
// so the triangulation keeps cells of index 0 in its hole, which follow the
// boundary as it changes.
static K::FT torus_function(const K::Point_3& p) {
  const double x = p.x(), y = p.y(), z = p.z();
  const double d = std::sqrt(x * x + y * y) - 1.0;
  return d * d + z * z - 0.16;
}

static ar3::Metric_3 layer_metric(const ar3::Vector_3& p) {
  const double hz = std::min(0.02 + 0.5 * std::abs(p[2]), 0.2);
  return ar3::Metric_3::from_sizes(ar3::Matrix_3::Identity(), ar3::Vector_3(0.2, 0.2, hz));
}

static int failures = 0;
static void check(bool ok, const std::string& what) {
  std::cout << (ok ? "ok:     " : "FAILED: ") << what << '\n';
  if (!ok) ++failures;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " OUT_PREFIX\n";
    return 2;
  }
  const std::string prefix = argv[1];
  try {
    // 1. Mesh_3: an isotropic mesh of the torus, modest criteria (a second or two).
    Mesh_domain domain = Mesh_domain::create_implicit_mesh_domain(
        torus_function, K::Sphere_3(CGAL::ORIGIN, K::FT(4)), CGAL::parameters::relative_error_bound = 1e-6);
    namespace params = CGAL::parameters;
    Mesh_criteria criteria(params::facet_angle = 25, params::facet_size = 0.15, params::facet_distance = 0.01,
                           params::cell_radius_edge_ratio = 3, params::cell_size = 0.15);
    C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
    const std::size_t cells_before = c3t3.number_of_cells_in_complex();
    std::cout << "Mesh_3: " << c3t3.triangulation().number_of_vertices() << " vertices, " << cells_before
              << " cells in complex, " << c3t3.number_of_facets_in_complex() << " facets in complex\n";

    // 2. Adapt in place: the adaptor reads the complex and changes its triangulation.
    ar3::Analytic_metric_field field(layer_metric);
    std::vector<ar3::Metric_3> metrics;
    double unit_before = 0.0, unit_after = 0.0;
    {
      ar3::Mesh_complex_3_mesh<C3t3> mesh(c3t3);
      const ar3::Mesh_data input = mesh.to_mesh_data();
      unit_before = ar3::compute_statistics(input, ar3::metrics_at_vertices(field, input)).unit_share;
      std::cout << ar3::pass_line_header(true) << '\n';
      ar3::Cycle_callbacks cb;
      cb.on_pass = [](int cycle, const ar3::Pass_report& r) { std::cout << ar3::pass_line(r, cycle) << '\n'; };
      ar3::adapt_cycles(mesh, field, {.max_passes = 8}, 2, cb, &metrics);
    }  // the adaptor is gone; the result is in c3t3

    // 3. Checks on the triangulation itself.
    const Tr& tr = c3t3.triangulation();
    std::string why;
    const bool valid_tr = ar3::is_valid_triangulation(tr, &why);
    check(valid_tr, "valid CGAL triangulation (Triangulation_3::is_valid), every finite cell positive " + why);
    std::size_t inside = 0, outside = 0, other = 0;
    for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
      const int s = int(c->subdomain_index());
      (s == 1 ? inside : s == 0 ? outside : other)++;
    }
    check(other == 0, "subdomain indices are 0 or 1 (" + std::to_string(inside) + " inside, " +
                          std::to_string(outside) + " outside the torus)");
    std::size_t boundary = 0, boundary_in_complex = 0;
    for (auto f = tr.finite_facets_begin(); f != tr.finite_facets_end(); ++f) {
      const auto c = f->first, n = c->neighbor(f->second);
      const int sc = int(c->subdomain_index()), sn = tr.is_infinite(n) ? 0 : int(n->subdomain_index());
      if (sc == sn) continue;
      ++boundary;
      if (c3t3.is_in_complex(*f)) ++boundary_in_complex;
    }
    check(boundary > 0 && boundary == boundary_in_complex, "every boundary facet is in the complex (" +
                                                               std::to_string(boundary) + ")");
    check(c3t3.number_of_cells_in_complex() == inside, "the complex counts its cells");

    // 4. The domain as plain records (read from the C3t3), checked and written.
    const ar3::Mesh_data result = ar3::triangulation_to_mesh_data(tr);
    const ar3::Validity_report report = ar3::check_validity(result);
    check(report.valid(), "library validity check: " + report.summary().substr(0, report.summary().find('\n')));
    const ar3::Mesh_statistics stats = ar3::compute_statistics(result, ar3::metrics_at_vertices(field, result));
    std::cout << ar3::format_statistics(stats);
    unit_after = stats.unit_share;
    char line[128];
    std::snprintf(line, sizeof line, "unit edges %.1f %% -> %.1f %%", 100 * unit_before, 100 * unit_after);
    check(unit_after > 0.9 && unit_after > unit_before, line);

    ar3::io::write_mesh(prefix + ".mesh", result);
    ar3::io::Vtu_fields fields;
    fields.cell_fields.push_back({"quality", ar3::ugawg_tet_qualities(result, ar3::metrics_at_vertices(field, result))});
    fields.int_cell_fields.push_back({"subdomain", result.tetrahedron_refs});
    ar3::io::write_vtu(prefix + ".vtu", result, fields);
    std::cout << "wrote " << prefix << ".mesh and " << prefix << ".vtu\n";
  } catch (const ar3::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
