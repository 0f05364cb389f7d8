// Example: boundary layers on a body, layer by layer (doc/boundary_layers.md).
//
//   boundary_layers IN.mesh BODY_PATCH OUT.mesh [H0 GROWTH LAYERS]
//
// Reads a tetrahedral mesh, adds LAYERS layers (default 10) of heights
// H0·GROWTH^k (default 1e-5 and 1.2) on the boundary patch BODY_PATCH
// (generate_boundary_layers: the distance map to the body, its L2-projected
// gradient, the boundary-layer metric of eq. 11 for the swaps), prints what
// was added and where columns stopped, measures the layers, and writes OUT
// (.mesh, .meshb, .msh or .vtu for ParaView).
//
// The program exits non-zero unless the result passes the validity check
// (every tet positive by exact predicates, conforming, the boundary kept),
// every input tet without a body vertex is kept, and every column edge lies
// within 15° of ∇Φ.
#include <Anisotropic_remeshing_3/boundary_layers.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string>

namespace ar3 = Anisotropic_remeshing_3;

namespace {
std::set<std::array<ar3::Index, 4>> sorted_tets(const ar3::Tet_mesh_3& mesh) {
  std::set<std::array<ar3::Index, 4>> s;
  for (ar3::Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      auto v = mesh.tet_vertices(t);
      std::sort(v.begin(), v.end());
      s.insert(v);
    }
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 7) {
    std::cerr << "usage: " << argv[0] << " IN.mesh BODY_PATCH OUT.mesh [H0 GROWTH LAYERS]\n";
    return 2;
  }
  try {
    ar3::Tet_mesh_3 mesh(ar3::io::read_mesh(argv[1]));
    ar3::Boundary_layer_options options;
    options.body = {std::stoi(argv[2])};
    options.law = {ar3::Boundary_layer_law::Kind::geometric, argc == 7 ? std::stod(argv[4]) : 1e-5,
                   argc == 7 ? std::stod(argv[5]) : 1.2, argc == 7 ? std::stoi(argv[6]) : 10};
    const auto before = sorted_tets(mesh);
    const ar3::Boundary_layer_report report = ar3::generate_boundary_layers(mesh, options);
    const ar3::Boundary_layer_measures measures = ar3::measure_boundary_layers(mesh, report, options.law);
    std::cout << argv[1] << ": " << ar3::boundary_layer_summary(report, measures, options.law);

    // Every input tet without a body vertex is still there: only the balls of
    // the body vertices and of the new points were remeshed.
    std::vector<char> on_body(mesh.vertex_capacity(), 0);
    for (const auto& [root, column] : report.column_vertices) on_body[root] = 1;
    const auto after = sorted_tets(mesh);
    std::size_t away = 0, kept = 0;
    for (const auto& t : before) {
      if (on_body[t[0]] || on_body[t[1]] || on_body[t[2]] || on_body[t[3]]) continue;
      ++away;
      kept += after.count(t);
    }
    std::cout << "input tets without a body vertex: " << kept << " of " << away << " kept\n";

    const ar3::Mesh_data result = mesh.to_mesh_data();
    const ar3::Validity_report validity = ar3::check_validity(result);
    std::cout << validity.summary() << "\n";
    ar3::io::write_mesh(argv[3], result);
    std::cout << "wrote " << argv[3] << "\n";
    const bool ok = validity.valid() && kept == away && measures.column_edges_aligned == measures.column_edges &&
                    measures.column_edges > 0;
    return ok ? EXIT_SUCCESS : EXIT_FAILURE;
  } catch (const std::exception& e) {
    std::cerr << argv[0] << ": " << e.what() << "\n";
    return EXIT_FAILURE;
  }
}
