// Example: adapting a mesh kept in a solver's arrays (Solver_mesh).   user_mesh IN.mesh OUT.mesh
// Its adaptor models Remeshable_mesh_3 (doc/concepts.md) and is storage only: coordinates and
// connectivity in the solver's arrays; adjacency, patches, classes and ridges in the library's
// side tables (Mesh_side_tables_3, filled by classify_boundary); balls and shells by the
// library's walks (ball_of, shell_of). Exits non-zero unless the adapted mesh is valid, keeps
// the volume and the six sides of the cube, and has more than 90 % of unit edges.
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/boundary_classification.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/mesh_tables.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <array>
#include <cmath>
#include <iostream>
#include <set>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;
using ar3::Index;
using ar3::invalid_index;

struct Solver_mesh {  // what the solver owns
  std::vector<double> xyz;   // 3 per vertex
  std::vector<int> tets;     // 4 per tet, 0-based, positively oriented; -1 first: removed
  std::vector<int> tet_ref;  // subdomain per tet
  std::vector<int> tris;     // 3 per boundary triangle
  std::vector<int> tri_ref;  // patch per boundary triangle
};

static ar3::Mesh_data records(const Solver_mesh& m) {
  ar3::Mesh_data d;
  for (std::size_t v = 0; v * 3 < m.xyz.size(); ++v) d.points.push_back({m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]});
  for (std::size_t t = 0; t * 4 < m.tets.size(); ++t)
    d.tetrahedra.push_back({Index(m.tets[4 * t]), Index(m.tets[4 * t + 1]), Index(m.tets[4 * t + 2]), Index(m.tets[4 * t + 3])});
  for (std::size_t f = 0; f * 3 < m.tris.size(); ++f)
    d.triangles.push_back({Index(m.tris[3 * f]), Index(m.tris[3 * f + 1]), Index(m.tris[3 * f + 2])});
  d.point_refs.assign(d.points.size(), 0), d.tetrahedron_refs = m.tet_ref, d.triangle_refs = m.tri_ref;
  return d;
}

// The adaptor: a model of ar3::Remeshable_mesh_3 over Solver_mesh, storage only.
class Solver_mesh_adaptor : public ar3::Mesh_side_tables_3 {
 public:
  explicit Solver_mesh_adaptor(Solver_mesh& m) : Mesh_side_tables_3(ar3::classify_boundary(records(m))), m_(m) {}

  // The side tables answer the rest (classes, adjacency, patches, ridges).
  ar3::Vector_3 point(Index v) const { return {m_.xyz[3 * v], m_.xyz[3 * v + 1], m_.xyz[3 * v + 2]}; }
  void set_point(Index v, const ar3::Vector_3& p) { m_.xyz[3 * v] = p[0], m_.xyz[3 * v + 1] = p[1], m_.xyz[3 * v + 2] = p[2]; }
  Index add_vertex(const ar3::Vector_3& p, ar3::Vertex_class c) {
    const Index v = claim_vertex(c);
    if (3 * std::size_t(v) == m_.xyz.size()) m_.xyz.resize(m_.xyz.size() + 3);
    set_point(v, p);
    return v;
  }
  bool is_tet_alive(Index t) const { return m_.tets[4 * t] >= 0; }
  std::array<Index, 4> tet_vertices(Index t) const {
    return {Index(m_.tets[4 * t]), Index(m_.tets[4 * t + 1]), Index(m_.tets[4 * t + 2]), Index(m_.tets[4 * t + 3])};
  }
  int subdomain(Index t) const { return m_.tet_ref[t]; }
  Index add_tet(const std::array<Index, 4>& v, int subdomain) {
    const Index t = claim_tet();
    if (4 * std::size_t(t) == m_.tets.size()) m_.tets.resize(m_.tets.size() + 4), m_.tet_ref.push_back(0);
    for (int k = 0; k < 4; ++k) m_.tets[4 * t + k] = int(v[k]);
    m_.tet_ref[t] = subdomain;
    return t;
  }
  void remove_tet(Index t) { m_.tets[4 * t] = -1, release_tet(t); }
  int local_index(Index t, Index v) const {
    for (int i = 0; i < 4; ++i)
      if (Index(m_.tets[4 * t + i]) == v) return i;
    return -1;
  }
  void ball(Index v, std::vector<Index>& out) const { ar3::ball_of(*this, v, out); }
  void shell(Index a, Index b, std::vector<Index>& out, Index hint) const { ar3::shell_of(*this, a, b, out, hint, scratch_); }

  /// Packs the solver's arrays, renumbers the side tables alike and rewrites
  /// the boundary triangles (the faces with a patch, each once).
  std::vector<Index> compact() {
    std::vector<Index> vmap(vertex_capacity(), invalid_index), tmap(tet_capacity(), invalid_index);
    Index nv = 0, nt = 0;
    for (Index v = 0; v < vmap.size(); ++v)
      if (is_vertex_alive(v)) set_point(nv, point(v)), vmap[v] = nv++;
    for (Index t = 0; t < tmap.size(); ++t)
      if (is_tet_alive(t)) {
        for (int k = 0; k < 4; ++k) m_.tets[4 * nt + k] = int(vmap[m_.tets[4 * t + k]]);
        m_.tet_ref[nt] = m_.tet_ref[t], tmap[t] = nt++;
      }
    m_.xyz.resize(3 * nv), m_.tets.resize(4 * nt), m_.tet_ref.resize(nt);
    renumber(vmap, tmap);
    m_.tris.clear(), m_.tri_ref.clear();
    for (Index t = 0; t < nt; ++t)
      for (int i = 0; i < 4; ++i)
        if (face_patch(t, i) != ar3::no_patch && (neighbor(t, i) == invalid_index || neighbor(t, i) > t)) {
          for (int k : ar3::tet_face_vertices[i]) m_.tris.push_back(m_.tets[4 * t + k]);
          m_.tri_ref.push_back(face_patch(t, i));
        }
    return vmap;
  }

 private:
  Solver_mesh& m_;
  mutable std::vector<Index> scratch_;
};

static_assert(ar3::Remeshable_mesh_3<Solver_mesh_adaptor>);

int main(int argc, char** argv) {
  if (argc != 3) return std::cerr << "usage: " << argv[0] << " IN.mesh OUT.mesh\n", 2;
  try {
    // The solver's mesh (here read from a file; a solver would have it already).
    Solver_mesh sm;
    const ar3::Mesh_data in = ar3::io::read_mesh(argv[1]);
    for (const auto& p : in.points) sm.xyz.insert(sm.xyz.end(), p.begin(), p.end());
    for (const auto& t : in.tetrahedra) sm.tets.insert(sm.tets.end(), t.begin(), t.end());
    for (const auto& f : in.triangles) sm.tris.insert(sm.tris.end(), f.begin(), f.end());
    sm.tet_ref = in.tetrahedron_refs, sm.tri_ref = in.triangle_refs;
    // A metric: fine across z = 0.5, coarse along it.
    ar3::Analytic_metric_field field([](const ar3::Vector_3& p) {
      const double hz = 0.02 + 0.4 * std::abs(p[2] - 0.5);
      return ar3::Metric_3::from_sizes(ar3::Matrix_3::Identity(), ar3::Vector_3(0.15, 0.15, std::min(hz, 0.15)));
    });
    {
      Solver_mesh_adaptor mesh(sm);
      std::cout << ar3::pass_line_header(true) << '\n';
      ar3::Cycle_callbacks cb;
      cb.on_pass = [](int c, const ar3::Pass_report& r) { std::cout << ar3::pass_line(r, c) << '\n'; };
      ar3::adapt_cycles(mesh, field, {.max_passes = 8}, 2, cb);
    }
    const ar3::Mesh_data out = records(sm);  // the solver's arrays hold the adapted mesh
    const ar3::Validity_report report = ar3::check_validity(out);
    std::cout << report.summary() << '\n';
    const ar3::Mesh_statistics stats = ar3::compute_statistics(out, ar3::metrics_at_vertices(field, out));
    std::cout << ar3::format_statistics(stats);
    int failures = 0;
    auto check = [&](bool ok, const char* what) { std::cout << (ok ? "ok:     " : "FAILED: ") << what << '\n', failures += !ok; };
    check(report.valid(), "valid mesh (library validity check)");
    check(std::abs(report.total_volume - 1.0) < 1e-12, "volume of the cube kept");
    check(std::set<int>(sm.tri_ref.begin(), sm.tri_ref.end()).size() == 6, "six boundary patches");
    check(stats.unit_share > 0.9, "more than 90 % of unit edges");
    ar3::io::write_mesh(argv[2], out);
    return failures == 0 ? 0 : 1;
  } catch (const ar3::Error& e) {
    return std::cerr << "error: " << e.what() << "\n", 1;
  }
}
