// The unit cube cut into n³ cubes of 6 Kuhn tets, interior points jittered:
// the mesh of the Hessian-recovery, Lp-metric and interpolation tests (no
// boundary triangles: readers and the metric code need none).
#ifndef AR3_TEST_JITTERED_CUBE_MESH_H
#define AR3_TEST_JITTERED_CUBE_MESH_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <array>
#include <random>
#include <stdexcept>
#include <utility>

namespace ar3_test {

using namespace Anisotropic_remeshing_3;

// [0,1]^3 cut into n^3 cubes, each into 6 Kuhn tets (all around the main
// diagonal); interior points moved by up to `jitter`·h per coordinate.
inline Mesh_data cube_mesh(int n, double jitter, unsigned seed = 1) {
  Mesh_data m;
  const double h = 1.0 / n;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto id = [n](int i, int j, int k) { return Index((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        std::array<double, 3> p{i * h, j * h, k * h};
        const bool interior = i > 0 && i < n && j > 0 && j < n && k > 0 && k < n;
        if (interior)
          for (double& c : p) c += jitter * h * unit(rng);
        m.points.push_back(p);
        m.point_refs.push_back(0);
      }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& perm : perms) {
          int c[3] = {i, j, k};
          std::array<Index, 4> t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[perm[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          // Orientation from the unjittered grid (odd permutations are negative);
          // a jitter too large to keep every tet positive is a bug of the test.
          const int inversions = (perm[0] > perm[1]) + (perm[0] > perm[2]) + (perm[1] > perm[2]);
          if (inversions % 2) std::swap(t[2], t[3]);
          auto P = [&](Index v) { return Vector_3(m.points[v][0], m.points[v][1], m.points[v][2]); };
          if (!(tet_volume(P(t[0]), P(t[1]), P(t[2]), P(t[3])) > 0)) throw std::logic_error("cube_mesh: inverted tet");
          m.tetrahedra.push_back(t);
          m.tetrahedron_refs.push_back(1);
        }
  return m;
}


}  // namespace ar3_test

#endif
