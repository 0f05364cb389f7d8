// Test meshes and measures shared by the operator, driver and stress tests:
// grid builders (cubes of 6 tets, boxes of several subdomains, moved points),
// the validity oracle and the boundary measures (patch areas, planes, volumes).
#ifndef AR3_TEST_TEST_MESHES_H
#define AR3_TEST_TEST_MESHES_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/predicates.h>
#include <Anisotropic_remeshing_3/validity.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

// ---- test meshes and measures ----------------------------------------------------
//
// Meshes are built here so every expected answer is known exactly: the unit
// cube cut in n³ cubes of 6 Kuhn tets each (optionally in slabs of
// subdomains along x, optionally with the points moved by a fixed-seed RNG
// inside their plane or line, so corners stay, surface points stay on their
// side and ridge points on their edge), and the shell of n tets around an
// interior edge (two apexes on the z axis and a ring polygon).
namespace ar3_test {

using namespace Anisotropic_remeshing_3;

/// Side ids of the unit cube; interfaces between slabs get 7, 8, ...
enum Cube_side : int { x_min = 1, x_max = 2, y_min = 3, y_max = 4, z_min = 5, z_max = 6 };
inline constexpr int first_interface_id = 7;

struct Grid_options {
  int n = 3;            ///< cubes per axis
  int subdomains = 1;   ///< slabs along x (interfaces on grid planes)
  double jitter = 0.0;  ///< points moved by up to jitter·(1/n) per free coordinate
  unsigned seed = 1;
  bool ridge_refs = false;  ///< write the 12 cube edges as Edges + Ridges, ref 1..12
};

/// Slab (subdomain id − 1) of the cubes with x index i.
inline int slab_of(int i, const Grid_options& o) { return (i * o.subdomains) / o.n; }

/// x of the interfaces between slabs (grid planes, exact multiples of 1/n).
inline std::vector<double> interface_planes(const Grid_options& o) {
  std::vector<double> x;
  for (int i = 1; i < o.n; ++i)
    if (slab_of(i, o) != slab_of(i - 1, o)) x.push_back(double(i) / o.n);
  return x;
}

inline double det6(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c,
                   const std::array<double, 3>& d) {
  return orientation_determinant(a, b, c, d);
}

inline Mesh_data make_grid(const Grid_options& o) {
  const int n = o.n, np = n + 1;
  auto index = [np](int i, int j, int k) { return Index(i + np * (j + np * k)); };
  Mesh_data data;
  const std::vector<double> planes = interface_planes(o);
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        std::array<int, 3> ijk = {i, j, k};
        std::array<double, 3> p;
        for (int c = 0; c < 3; ++c) {
          p[c] = double(ijk[c]) / n;
          const double r = u(rng);  // drawn always, so the sequence does not depend on the branch
          const bool fixed =
              ijk[c] == 0 || ijk[c] == n || (c == 0 && std::find(planes.begin(), planes.end(), p[c]) != planes.end());
          if (!fixed && o.jitter > 0.0) p[c] += o.jitter * r / n;
        }
        data.points.push_back(p);
        data.point_refs.push_back(0);
      }
  std::array<int, 3> axes = {0, 1, 2};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        std::sort(axes.begin(), axes.end());
        do {  // the monotone path from the cube's low corner to its high corner
          std::array<int, 3> corner = {i, j, k};
          std::array<Index, 4> tet;
          tet[0] = index(i, j, k);
          for (int s = 0; s < 3; ++s) {
            ++corner[axes[s]];
            tet[s + 1] = index(corner[0], corner[1], corner[2]);
          }
          // Orientation from the unmoved grid (the jitter must not flip a tet; the oracle checks).
          auto grid_point = [np, n](Index v) {
            return std::array<double, 3>{double(v % np) / n, double((v / np) % np) / n, double(v / (np * np)) / n};
          };
          if (det6(grid_point(tet[0]), grid_point(tet[1]), grid_point(tet[2]), grid_point(tet[3])) < 0)
            std::swap(tet[2], tet[3]);
          data.tetrahedra.push_back(tet);
          data.tetrahedron_refs.push_back(1 + slab_of(i, o));
        } while (std::next_permutation(axes.begin(), axes.end()));
      }
  // Boundary triangles (side ids) and interface triangles (7, 8, ...).
  std::map<Face_key, std::vector<std::pair<std::size_t, int>>> faces;
  for (std::size_t t = 0; t < data.tetrahedra.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      const auto& tv = data.tetrahedra[t];
      const auto& l = tet_face_vertices[f];
      faces[face_key(tv[l[0]], tv[l[1]], tv[l[2]])].push_back({t, f});
    }
  auto grid_coord = [&](Index v, int c) { return int((v / (c == 0 ? 1 : c == 1 ? np : np * np)) % np); };
  for (const auto& [key, sides] : faces) {
    const auto [t, f] = sides.front();
    const auto& tv = data.tetrahedra[t];
    const auto& l = tet_face_vertices[f];
    const std::array<Index, 3> tri = {tv[l[0]], tv[l[1]], tv[l[2]]};
    if (sides.size() == 1) {
      int side = 0;
      for (int c = 0; c < 3 && !side; ++c)
        for (int value : {0, n})
          if (grid_coord(tri[0], c) == value && grid_coord(tri[1], c) == value && grid_coord(tri[2], c) == value)
            side = 1 + 2 * c + (value == n ? 1 : 0);
      data.triangles.push_back(tri);
      data.triangle_refs.push_back(side);
    } else if (data.tetrahedron_refs[t] != data.tetrahedron_refs[sides.back().first]) {
      const int gi = grid_coord(tri[0], 0);
      const auto it = std::find(planes.begin(), planes.end(), double(gi) / n);
      data.triangles.push_back(tri);
      data.triangle_refs.push_back(first_interface_id + int(it - planes.begin()));
    }
  }
  if (o.ridge_refs) {
    // The 12 cube edges, each its own feature line.
    int ref = 0;
    for (int c = 0; c < 3; ++c)
      for (int e1 : {0, n})
        for (int e2 : {0, n}) {
          ++ref;
          for (int s = 0; s < n; ++s) {
            std::array<int, 3> p = {0, 0, 0}, q = {0, 0, 0};
            p[c] = s, q[c] = s + 1;
            p[(c + 1) % 3] = q[(c + 1) % 3] = e1;
            p[(c + 2) % 3] = q[(c + 2) % 3] = e2;
            data.ridges.push_back(Index(data.edges.size()));
            data.edges.push_back({index(p[0], p[1], p[2]), index(q[0], q[1], q[2])});
            data.edge_refs.push_back(ref);
          }
        }
  }
  return data;
}

/// The shell of n tets around the interior edge (a, b), a = (0, 0, −height),
/// b = (0, 0, height), ring r_i = (cos 2πi/n, sin 2πi/n, 0), each ring point
/// moved by up to `perturb` (radius, angle in units of π/n, z) with a fixed seed.
/// Vertex 0 is a, 1 is b, 2 + i is r_i. No triangles: patches are flood filled.
inline Mesh_data make_shell(int n, double height = 1.0, double perturb = 0.0, unsigned seed = 1) {
  Mesh_data data;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  data.points.push_back({0.0, 0.0, -height});
  data.points.push_back({0.0, 0.0, height});
  for (int i = 0; i < n; ++i) {
    const double r = 1.0 + perturb * u(rng);
    const double t = (2.0 * i + perturb * u(rng)) * std::numbers::pi / n;
    const double z = perturb * u(rng) * height;
    data.points.push_back({r * std::cos(t), r * std::sin(t), z});
  }
  for (int i = 0; i < n; ++i) {
    std::array<Index, 4> tet = {0, 1, Index(2 + i), Index(2 + (i + 1) % n)};
    if (det6(data.points[tet[0]], data.points[tet[1]], data.points[tet[2]], data.points[tet[3]]) < 0)
      std::swap(tet[2], tet[3]);
    data.tetrahedra.push_back(tet);
    data.tetrahedron_refs.push_back(1);
  }
  data.point_refs.assign(data.points.size(), 0);
  return data;
}

// ---- measures ------------------------------------------------------------------

inline Vector_3 vec(const std::array<double, 3>& p) { return {p[0], p[1], p[2]}; }

/// Total area of the boundary triangles of each patch id.
inline std::map<int, double> patch_areas(const Mesh_data& d) {
  std::map<int, double> a;
  for (std::size_t f = 0; f < d.triangles.size(); ++f) {
    const auto& t = d.triangles[f];
    const Vector_3 p0 = vec(d.points[t[0]]);
    a[d.triangle_refs[f]] += 0.5 * (vec(d.points[t[1]]) - p0).cross(vec(d.points[t[2]]) - p0).norm();
  }
  return a;
}

/// Patch ids as a set.
inline std::set<int> patch_ids(const Mesh_data& d) { return {d.triangle_refs.begin(), d.triangle_refs.end()}; }

/// Total length of the feature edges of each ref.
inline std::map<int, double> feature_lengths(const Tet_mesh_3& m) {
  std::map<int, double> l;
  for (const auto& [key, ref] : m.feature_edges())
    l[ref] += (m.point(Index(key >> 32)) - m.point(Index(key & 0xffffffffu))).norm();
  return l;
}

inline double relative_difference(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}

/// The check_validity() oracle, with its summary as the failure message.
inline ::testing::AssertionResult valid_by_oracle(const Mesh_data& d) {
  const Validity_report r = check_validity(d);
  if (r.valid() && r.positive_tets == d.tetrahedra.size()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << r.summary();
}

/// The mesh's own records agree with themselves: adjacency matches the faces,
/// both sides of a face carry the same patch, every outer face and interface
/// has a patch, incident tets are alive and hold their vertex, feature edges
/// join live ridge/corner vertices along boundary edges, interior vertices
/// touch no patch face and surface/ridge/corner vertices do, ridge vertices
/// have exactly two feature edges.
inline ::testing::AssertionResult consistent(const Tet_mesh_3& m) {
  std::map<Face_key, std::vector<std::pair<Index, int>>> faces;
  std::vector<std::uint8_t> used(m.vertex_capacity(), 0), on_patch(m.vertex_capacity(), 0);
  std::set<std::uint64_t> edges, boundary_edges;
  for (Index t = 0; t < m.tet_capacity(); ++t) {
    if (!m.is_tet_alive(t)) continue;
    const auto tv = m.tet_vertices(t);
    for (Index v : tv) {
      if (v >= m.vertex_capacity() || !m.is_vertex_alive(v))
        return ::testing::AssertionFailure() << "tet " << t << " uses dead vertex " << v;
      used[v] = 1;
    }
    for (const auto& ev : tet_edge_vertices) edges.insert(edge_key(tv[ev[0]], tv[ev[1]]));
    for (int i = 0; i < 4; ++i) {
      const auto& f = tet_face_vertices[i];
      faces[face_key(tv[f[0]], tv[f[1]], tv[f[2]])].push_back({t, i});
      if (m.face_patch(t, i) != no_patch) {
        for (int k = 0; k < 3; ++k) {
          on_patch[tv[f[k]]] = 1;
          boundary_edges.insert(edge_key(tv[f[k]], tv[f[(k + 1) % 3]]));
        }
      }
    }
  }
  for (const auto& [key, list] : faces) {
    if (list.size() > 2) return ::testing::AssertionFailure() << "face in " << list.size() << " tets";
    const auto [t, i] = list[0];
    if (list.size() == 1) {
      if (m.neighbor(t, i) != invalid_index)
        return ::testing::AssertionFailure() << "outer face of tet " << t << " has a neighbour";
      if (m.face_patch(t, i) == no_patch)
        return ::testing::AssertionFailure() << "outer face of tet " << t << " has no patch";
      continue;
    }
    const auto [u, j] = list[1];
    if (m.neighbor(t, i) != u || m.neighbor(u, j) != t)
      return ::testing::AssertionFailure() << "tets " << t << " and " << u << " share a face but are not linked";
    if (m.face_patch(t, i) != m.face_patch(u, j))
      return ::testing::AssertionFailure() << "tets " << t << " and " << u << " disagree on a face patch";
    if (m.subdomain(t) != m.subdomain(u) && m.face_patch(t, i) == no_patch)
      return ::testing::AssertionFailure() << "interface face between " << t << " and " << u << " has no patch";
  }
  for (Index v = 0; v < m.vertex_capacity(); ++v) {
    if (!m.is_vertex_alive(v)) continue;
    if (!used[v]) return ::testing::AssertionFailure() << "live vertex " << v << " in no tet";
    const Index it = m.incident_tet(v);
    if (it == invalid_index || it >= m.tet_capacity() || !m.is_tet_alive(it) || m.local_index(it, v) < 0)
      return ::testing::AssertionFailure() << "vertex " << v << ": bad incident tet";
    const bool interior = m.vertex_class(v) == Vertex_class::interior;
    if (interior == bool(on_patch[v]))
      return ::testing::AssertionFailure() << "vertex " << v << " class " << int(m.vertex_class(v))
                                           << (on_patch[v] ? " is on a patch" : " is on no patch");
  }
  std::map<Index, int> feature_degree;
  for (const auto& [key, ref] : m.feature_edges()) {
    const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
    if (!m.is_vertex_alive(a) || !m.is_vertex_alive(b))
      return ::testing::AssertionFailure() << "feature edge (" << a << ", " << b << ") at a dead vertex";
    if (!boundary_edges.count(key))
      return ::testing::AssertionFailure() << "feature edge (" << a << ", " << b << ") is not a boundary edge";
    for (Index v : {a, b}) {
      ++feature_degree[v];
      if (int(m.vertex_class(v)) < int(Vertex_class::ridge))
        return ::testing::AssertionFailure() << "feature edge end " << v << " is not a ridge or corner vertex";
    }
  }
  for (Index v = 0; v < m.vertex_capacity(); ++v)
    if (m.is_vertex_alive(v) && m.vertex_class(v) == Vertex_class::ridge && feature_degree[v] != 2)
      return ::testing::AssertionFailure() << "ridge vertex " << v << " has " << feature_degree[v] << " feature edges";
  return ::testing::AssertionSuccess();
}

/// Same records, same order (an operation that was refused left the mesh alone).
inline bool same_mesh(const Mesh_data& x, const Mesh_data& y) {
  return x.points == y.points && x.point_refs == y.point_refs && x.tetrahedra == y.tetrahedra &&
         x.tetrahedron_refs == y.tetrahedron_refs && x.triangles == y.triangles && x.triangle_refs == y.triangle_refs &&
         x.edges == y.edges && x.edge_refs == y.edge_refs && x.corners == y.corners;
}

/// Everything the operators must keep: the patch ids, the area of every
/// (planar) patch and the volume of every subdomain, to 1e-12 relative.
struct Invariants {
  std::set<int> ids;
  std::map<int, double> areas, volumes;
  static Invariants of(const Mesh_data& d) {
    return {patch_ids(d), patch_areas(d), check_validity(d).volume_by_subdomain};
  }
};

inline ::testing::AssertionResult kept(const Invariants& before, const Mesh_data& after, double tol = 1e-12) {
  const Invariants now = Invariants::of(after);
  if (now.ids != before.ids) return ::testing::AssertionFailure() << "patch ids changed";
  for (const auto& [id, a] : before.areas)
    if (relative_difference(a, now.areas.at(id)) > tol)
      return ::testing::AssertionFailure() << "patch " << id << " area " << a << " -> " << now.areas.at(id);
  if (now.volumes.size() != before.volumes.size()) return ::testing::AssertionFailure() << "subdomains changed";
  for (const auto& [s, v] : before.volumes)
    if (!now.volumes.count(s) || relative_difference(v, now.volumes.at(s)) > tol)
      return ::testing::AssertionFailure()
             << "subdomain " << s << " volume " << v << " -> " << (now.volumes.count(s) ? now.volumes.at(s) : 0.0);
  return ::testing::AssertionSuccess();
}

/// The plane of a patch of make_grid: (axis, value), value exact.
inline std::pair<int, double> patch_plane(int id, const Grid_options& o) {
  if (id >= first_interface_id) return {0, interface_planes(o).at(std::size_t(id - first_interface_id))};
  return {(id - 1) / 2, double((id - 1) % 2)};
}

/// Every vertex of a boundary or interface triangle lies exactly on its patch's plane.
inline ::testing::AssertionResult on_patch_planes(const Mesh_data& d, const Grid_options& o) {
  for (std::size_t f = 0; f < d.triangles.size(); ++f) {
    const auto [axis, value] = patch_plane(d.triangle_refs[f], o);
    for (Index v : d.triangles[f])
      if (d.points[v][axis] != value)
        return ::testing::AssertionFailure()
               << "vertex " << v << " of a triangle of patch " << d.triangle_refs[f] << " has coordinate " << axis
               << " = " << d.points[v][axis] << ", not " << value;
  }
  return ::testing::AssertionSuccess();
}

/// The edges of the live tets, as (a, b) with a < b.
inline std::vector<std::pair<Index, Index>> mesh_edges(const Tet_mesh_3& m) {
  std::set<std::uint64_t> keys;
  for (Index t = 0; t < m.tet_capacity(); ++t)
    if (m.is_tet_alive(t)) {
      const auto tv = m.tet_vertices(t);
      for (const auto& ev : tet_edge_vertices) keys.insert(edge_key(tv[ev[0]], tv[ev[1]]));
    }
  std::vector<std::pair<Index, Index>> e;
  for (std::uint64_t k : keys) e.push_back({Index(k >> 32), Index(k & 0xffffffffu)});
  return e;
}

/// True when a face of the shell of (a, b) that contains both is a patch face.
inline bool is_boundary_edge(const Tet_mesh_3& m, Index a, Index b) {
  std::vector<Index> shell;
  m.shell(a, b, shell);
  for (Index t : shell) {
    const auto tv = m.tet_vertices(t);
    for (int i = 0; i < 4; ++i)
      if (tv[i] != a && tv[i] != b && m.face_patch(t, i) != no_patch) return true;
  }
  return false;
}

/// A smooth anisotropic test field: sizes and a rotation varying with position.
inline Metric_3 varying_metric(const Vector_3& p) {
  const double t = 0.7 * p[0] + 0.4 * p[1] * p[2], s = 0.5 * p[2] - 0.3 * p[1];
  const Matrix_3 R =
      (Eigen::AngleAxisd(t, Vector_3::UnitZ()) * Eigen::AngleAxisd(s, Vector_3::UnitX())).toRotationMatrix();
  return Metric_3::from_sizes(R, Vector_3(0.12 + 0.2 * p[0], 0.3 - 0.1 * p[1], 0.05 + 0.1 * p[2] * p[2]));
}

}  // namespace ar3_test


// ---- appended for the soak and degenerate-input tests (issue 8) -----------------
namespace ar3_test {

/// A validator for Adapt_parameters::validator that checks the mesh after
/// every pass (with Adapt_parameters::validate_each_pass): the validity
/// oracle (every tet positive by the exact predicate, conformity, manifold
/// boundary...) and the invariants (patch ids, every patch's area, every
/// subdomain's volume to `tolerance` relative). Problems are not thrown but
/// collected in `problems` ("pass N: what"), so a run reports all of them.
inline std::function<void(int)> checking_validator(const Tet_mesh_3& mesh, const Invariants& invariants,
                                                   std::vector<std::string>& problems, double tolerance = 1e-12) {
  return [&mesh, &invariants, &problems, tolerance](int pass) {
    const Mesh_data d = mesh.to_mesh_data();
    if (auto r = valid_by_oracle(d); !r) problems.push_back("pass " + std::to_string(pass) + ": " + r.message());
    if (auto r = kept(invariants, d, tolerance); !r)
      problems.push_back("pass " + std::to_string(pass) + ": " + r.message());
  };
}

/// Mesh_data with every coordinate multiplied by `s`.
inline Mesh_data scaled_mesh(Mesh_data d, double s) {
  for (auto& p : d.points)
    for (double& x : p) x *= s;
  return d;
}

}  // namespace ar3_test

#endif
