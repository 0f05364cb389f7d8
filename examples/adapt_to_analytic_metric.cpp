// Example: adapt a mesh to an analytic anisotropic metric with the library
// API, the way a solver that links the headers would.
//
//   adapt_to_analytic_metric IN.mesh OUT.mesh
//
// The metric: a size of 0.02 across a spherical shell of radius 0.35 around
// the cube's centre, 0.15 along it and away from it.
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace ar3 = Anisotropic_remeshing_3;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: " << argv[0] << " IN.mesh OUT.mesh\n";
    return 2;
  }
  try {
    const ar3::Mesh_data input = ar3::io::read_mesh(argv[1]);
    ar3::throw_if_invalid(input, argv[1]);
    ar3::Tet_mesh_3 mesh(input);

    // Radial size small near the shell r = 0.35, tangential sizes coarse.
    auto shell_metric = [](const ar3::Vector_3& p) {
      const ar3::Vector_3 d = p - ar3::Vector_3(0.5, 0.5, 0.5);
      const double r = d.norm();
      const double h_radial = 0.02 + 0.5 * std::abs(r - 0.35);
      const ar3::Vector_3 n = r > 1e-12 ? ar3::Vector_3(d / r) : ar3::Vector_3(0, 0, 1);
      // An orthonormal frame (n, t1, t2).
      const ar3::Vector_3 a = std::abs(n[0]) < 0.9 ? ar3::Vector_3(1, 0, 0) : ar3::Vector_3(0, 1, 0);
      const ar3::Vector_3 t1 = n.cross(a).normalized(), t2 = n.cross(t1);
      ar3::Matrix_3 frame;
      frame << n, t1, t2;
      return ar3::Metric_3::from_sizes(frame, ar3::Vector_3(std::min(h_radial, 0.15), 0.15, 0.15));
    };
    ar3::Analytic_metric_field field(shell_metric);

    ar3::Adapt_parameters parameters{.max_passes = 8, .keep_metrics = true};
    parameters.on_pass = [](const ar3::Pass_report& r) {
      std::printf("pass %2d: %zu splits, %zu collapses, %zu swaps, %zu moves; worst %.3f mean %.3f; unit %.1f %%\n",
                  r.pass, r.counts.splits, r.counts.collapses, r.counts.swaps(), r.counts.moves, r.worst_quality,
                  r.mean_quality, 100.0 * r.unit_share);
    };
    std::vector<ar3::Metric_3> metrics;
    for (int cycle = 0; cycle < 2; ++cycle) metrics = ar3::adapt(mesh, field, parameters).metrics;

    const ar3::Mesh_data result = mesh.to_mesh_data();
    std::cout << ar3::format_statistics(ar3::compute_statistics(result, metrics));
    ar3::io::write_mesh(argv[2], result);
    return 0;
  } catch (const ar3::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
