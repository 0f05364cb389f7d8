// Example: the adaptive loop of the paper's Section 2.2 through the library
// API, on three flow-like analytic fields (no solver needed):
//
//   adaptive_loop IN.mesh OUTPUT_DIR [COMPLEXITY [CYCLES]]
//
// For each of tanh-plane (a steep shock on the oblique plane x+y+z = 1.5),
// spherical-shock (a shock on the sphere of radius 0.35 around the centre) and
// shear-layer (a wavy mixing layer z = 0.5 + 0.1 sin 2πx): CYCLES times
// (default 5) field → Hessian → L2 metric of complexity COMPLEXITY (default
// 2000) → adapt → carry the field. Writes, in OUTPUT_DIR, NAME.mesh, NAME.vtu
// (field, metric, quality), NAME-field-cut.svg (a cut coloured by the field,
// the mesh's edges drawn) and NAME-quality-cut.svg (the same cut coloured by
// quality). Exits non-zero unless every mesh is valid and the L2 error of the
// last cycle is below that of the first.
#include <Anisotropic_remeshing_3/adaptive_loop.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/io/vtu.h>
#include <Anisotropic_remeshing_3/plot.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

namespace ar3 = Anisotropic_remeshing_3;

int main(int argc, char** argv) {
  if (argc < 3 || argc > 5) {
    std::cerr << "usage: " << argv[0] << " IN.mesh OUTPUT_DIR [COMPLEXITY [CYCLES]]\n";
    return 2;
  }
  const std::string out = argv[2];
  const double complexity = argc > 3 ? std::atof(argv[3]) : 2000.0;
  const int cycles = argc > 4 ? std::atoi(argv[4]) : 5;
  try {
    const ar3::Mesh_data input = ar3::io::read_mesh(argv[1]);
    ar3::throw_if_invalid(input, argv[1]);
    std::filesystem::create_directories(out);
    bool all_good = true;

    struct Case {
      ar3::Scalar_field_3 field;
      ar3::Cut_axis axis;  // a plane across the structure
    };
    const Case cases[] = {{ar3::analytic_fields::tanh_plane(), ar3::Cut_axis::z},
                          {ar3::analytic_fields::spherical_shock(), ar3::Cut_axis::z},
                          {ar3::analytic_fields::shear_layer(), ar3::Cut_axis::y}};
    for (const Case& c : cases) {
      ar3::Adaptive_loop_parameters q;
      q.lp.p = 2;
      q.lp.complexity = complexity;
      q.cycles = cycles;
      std::cout << "\n" << c.field.name << " = " << c.field.formula << "\n" << ar3::loop_cycle_header() << "\n";
      ar3::Loop_callbacks cb;
      cb.on_cycle_end = [](const ar3::Loop_cycle_report& r) { std::cout << ar3::loop_cycle_line(r) << std::endl; };
      const ar3::Loop_result r = ar3::adaptive_loop(input, c.field, q, cb);
      ar3::throw_if_invalid(r.mesh, c.field.name + ": adapted mesh");

      const std::string base = out + "/" + c.field.name;
      ar3::io::write_mesh(base + ".mesh", r.mesh);
      ar3::io::Vtu_fields vtu;
      vtu.point_fields.push_back({c.field.name, ar3::Field_kind::scalar, r.field});
      ar3::Field_data metric = ar3::to_solution(r.metric).fields.front();
      metric.name = "metric";
      vtu.point_fields.push_back(std::move(metric));
      const std::vector<double> quality = ar3::ugawg_tet_qualities(r.mesh, r.metric);
      vtu.cell_fields.push_back({"quality", quality});
      ar3::io::write_vtu(base + ".vtu", r.mesh, vtu);

      // The cut coloured by the field (mean of a tet's vertex values).
      std::vector<double> tet_field(r.mesh.tetrahedra.size());
      double lo = 1e300, hi = -1e300;
      for (std::size_t k = 0; k < tet_field.size(); ++k) {
        double s = 0.0;
        for (ar3::Index v : r.mesh.tetrahedra[k]) s += 0.25 * r.field[v];
        tet_field[k] = s;
        lo = std::min(lo, s), hi = std::max(hi, s);
      }
      ar3::Cut_options cut;
      cut.axis = c.axis;
      cut.value = 0.5;
      cut.title = c.field.name + ", N = " + std::to_string(long(complexity));
      cut.scale_name = c.field.name;
      cut.negative_is_inverted = false;
      cut.quality_min = lo;
      cut.quality_max = hi;
      ar3::write_text_file(base + "-field-cut.svg", ar3::cut_svg(r.mesh, tet_field, cut));
      ar3::Cut_options qcut;
      qcut.axis = c.axis;
      qcut.value = 0.5;
      qcut.title = cut.title;
      ar3::write_text_file(base + "-quality-cut.svg", ar3::cut_svg(r.mesh, quality, qcut));

      const bool improved = r.cycles.back().l2_error < r.cycles.front().l2_error;
      std::cout << "wrote " << base << ".mesh, .vtu, -field-cut.svg, -quality-cut.svg; L2 error "
                << r.cycles.front().l2_error << " (cycle 1) -> " << r.cycles.back().l2_error << " (cycle "
                << r.cycles.size() << ")" << (improved ? "" : "  NOT IMPROVED") << "\n";
      all_good = all_good && improved;
    }
    return all_good ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << argv[0] << ": error: " << e.what() << "\n";
    return 1;
  }
}
