// Example: adapting a mesh that lives in a solver's own arrays.
//
//   user_mesh IN.mesh OUT.mesh
//
// A solver keeps its mesh as plain arrays (`Solver_mesh` below: coordinates,
// 4 vertex numbers and a subdomain reference per tet, boundary triangles with
// a reference). To adapt it with the library, the solver writes a small
// adaptor that models the concept Remeshable_mesh_3 (concepts.h,
// doc/concepts.md) over those arrays: coordinates and connectivity are read
// and written in the solver's arrays directly; what the arrays do not hold
// (face adjacency, patch ids per face, vertex classes, ridges) is kept in side
// tables next to them. After adapt(), the solver's arrays hold the adapted
// mesh (compact() packs them and rewrites the boundary triangles).
//
// The program exits non-zero unless the result passes the library's validity
// check (exact orientation, conformity, boundary triangles) with the volume,
// the six sides of the cube and more than 90 % of unit edges.
#include <Anisotropic_remeshing_3/adapt.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <unordered_map>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;
using ar3::Index;
using ar3::invalid_index;

// ---- what the solver owns ------------------------------------------------------
struct Solver_mesh {
  std::vector<double> xyz;    // 3 per vertex
  std::vector<int> tets;      // 4 per tet, 0-based, positively oriented
  std::vector<int> tet_ref;   // subdomain per tet
  std::vector<int> tris;      // 3 per boundary triangle
  std::vector<int> tri_ref;   // patch per boundary triangle
};

// ---- the adaptor: a model of ar3::Remeshable_mesh_3 over Solver_mesh ------------
class Solver_mesh_adaptor {
 public:
  explicit Solver_mesh_adaptor(Solver_mesh& m) : m_(m) {
    // Let the library classify the boundary (patches, ridges, corners) once,
    // through its plain records; the side tables are filled from it.
    ar3::Mesh_data d;
    for (std::size_t v = 0; v * 3 < m.xyz.size(); ++v) d.points.push_back({m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]});
    for (std::size_t t = 0; t * 4 < m.tets.size(); ++t)
      d.tetrahedra.push_back({Index(m.tets[4 * t]), Index(m.tets[4 * t + 1]), Index(m.tets[4 * t + 2]), Index(m.tets[4 * t + 3])});
    d.tetrahedron_refs = m.tet_ref;
    for (std::size_t f = 0; f * 3 < m.tris.size(); ++f)
      d.triangles.push_back({Index(m.tris[3 * f]), Index(m.tris[3 * f + 1]), Index(m.tris[3 * f + 2])});
    d.triangle_refs = m.tri_ref;
    const ar3::Tet_mesh_3 classified(d);
    const std::size_t nv = d.points.size(), nt = d.tetrahedra.size();
    cls_.resize(nv), vtet_.resize(nv), valive_.assign(nv, 1);
    for (Index v = 0; v < nv; ++v) cls_[v] = classified.vertex_class(v), vtet_[v] = classified.incident_tet(v);
    nbr_.resize(nt), patch_.resize(nt);
    for (Index t = 0; t < nt; ++t)
      for (int i = 0; i < 4; ++i) nbr_[t][i] = classified.neighbor(t, i), patch_[t][i] = classified.face_patch(t, i);
    features_ = classified.feature_edges();
  }

  // vertices: coordinates in the solver's array
  std::size_t vertex_capacity() const { return cls_.size(); }
  std::size_t number_of_vertices() const { return cls_.size() - free_v_.size(); }
  bool is_vertex_alive(Index v) const { return valive_[v] != 0; }
  ar3::Vector_3 point(Index v) const { return {m_.xyz[3 * v], m_.xyz[3 * v + 1], m_.xyz[3 * v + 2]}; }
  void set_point(Index v, const ar3::Vector_3& p) {
    for (int k = 0; k < 3; ++k) m_.xyz[3 * v + k] = p[k];
  }
  ar3::Vertex_class vertex_class(Index v) const { return cls_[v]; }
  Index incident_tet(Index v) const { return vtet_[v]; }
  void set_incident_tet(Index v, Index t) { vtet_[v] = t; }
  Index add_vertex(const ar3::Vector_3& p, ar3::Vertex_class c) {
    Index v;
    if (!free_v_.empty()) {
      v = free_v_.back(), free_v_.pop_back();
    } else {
      v = Index(cls_.size());
      m_.xyz.resize(m_.xyz.size() + 3), cls_.push_back(c), vtet_.push_back(invalid_index), valive_.push_back(1);
    }
    set_point(v, p), cls_[v] = c, vtet_[v] = invalid_index, valive_[v] = 1;
    return v;
  }
  void remove_vertex(Index v) { valive_[v] = 0, vtet_[v] = invalid_index, free_v_.push_back(v); }

  // tets: connectivity and subdomain in the solver's arrays (-1: removed)
  std::size_t tet_capacity() const { return nbr_.size(); }
  std::size_t number_of_tets() const { return nbr_.size() - free_t_.size(); }
  bool is_tet_alive(Index t) const { return m_.tets[4 * t] >= 0; }
  std::array<Index, 4> tet_vertices(Index t) const {
    const int* p = &m_.tets[4 * t];
    return {Index(p[0]), Index(p[1]), Index(p[2]), Index(p[3])};
  }
  Index neighbor(Index t, int i) const { return nbr_[t][i]; }
  void set_neighbor(Index t, int i, Index n) { nbr_[t][i] = n; }
  int face_patch(Index t, int i) const { return patch_[t][i]; }
  void set_face_patch(Index t, int i, int p) { patch_[t][i] = p; }
  int subdomain(Index t) const { return m_.tet_ref[t]; }
  Index add_tet(const std::array<Index, 4>& v, int subdomain) {
    Index t;
    if (!free_t_.empty()) {
      t = free_t_.back(), free_t_.pop_back();
    } else {
      t = Index(nbr_.size());
      m_.tets.resize(m_.tets.size() + 4), m_.tet_ref.push_back(0), nbr_.emplace_back(), patch_.emplace_back();
    }
    for (int k = 0; k < 4; ++k) m_.tets[4 * t + k] = int(v[k]);
    m_.tet_ref[t] = subdomain;
    nbr_[t] = {invalid_index, invalid_index, invalid_index, invalid_index};
    patch_[t] = {ar3::no_patch, ar3::no_patch, ar3::no_patch, ar3::no_patch};
    return t;
  }
  void remove_tet(Index t) { m_.tets[4 * t] = -1, free_t_.push_back(t); }
  int local_index(Index t, Index v) const {
    for (int i = 0; i < 4; ++i)
      if (Index(m_.tets[4 * t + i]) == v) return i;
    return -1;
  }
  int neighbor_index(Index t, Index n) const {
    for (int i = 0; i < 4; ++i)
      if (nbr_[t][i] == n) return i;
    return -1;
  }

  // features (ridges) in a side table
  static std::uint64_t key(Index a, Index b) { return a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a); }
  bool is_feature_edge(Index a, Index b) const { return features_.count(key(a, b)) != 0; }
  int feature_edge_ref(Index a, Index b) const {
    auto it = features_.find(key(a, b));
    return it == features_.end() ? 0 : it->second;
  }
  void add_feature_edge(Index a, Index b, int ref) { features_[key(a, b)] = ref; }
  void remove_feature_edge(Index a, Index b) { features_.erase(key(a, b)); }

  // neighbourhoods: the simplest correct ones (a walk, and a filter of it)
  void ball(Index v, std::vector<Index>& out) const {
    out.clear();
    if (vtet_[v] == invalid_index) return;
    out.push_back(vtet_[v]);
    for (std::size_t k = 0; k < out.size(); ++k)
      for (int i = 0; i < 4; ++i) {
        const Index n = nbr_[out[k]][i];
        if (n != invalid_index && local_index(n, v) >= 0 && std::find(out.begin(), out.end(), n) == out.end())
          out.push_back(n);
      }
  }
  void shell(Index a, Index b, std::vector<Index>& out, Index /*hint*/ = invalid_index) const {
    ball(a, scratch_);
    out.clear();
    for (Index t : scratch_)
      if (local_index(t, b) >= 0) out.push_back(t);
  }

  /// Packs the solver's arrays (drops removed entries) and rewrites its
  /// boundary triangles from the face patches. Returns the old-to-new vertex map.
  std::vector<Index> compact() {
    std::vector<Index> vmap(cls_.size(), invalid_index), tmap(nbr_.size(), invalid_index);
    Index nv = 0, nt = 0;
    for (Index v = 0; v < cls_.size(); ++v)
      if (valive_[v]) {
        vmap[v] = nv;
        for (int k = 0; k < 3; ++k) m_.xyz[3 * nv + k] = m_.xyz[3 * v + k];
        cls_[nv] = cls_[v], vtet_[nv] = vtet_[v], ++nv;
      }
    for (Index t = 0; t < nbr_.size(); ++t)
      if (is_tet_alive(t)) tmap[t] = nt++;
    for (Index t = 0; t < nbr_.size(); ++t) {
      const Index u = tmap[t];
      if (u == invalid_index) continue;
      for (int k = 0; k < 4; ++k) {
        m_.tets[4 * u + k] = int(vmap[m_.tets[4 * t + k]]);
        nbr_[u][k] = nbr_[t][k] == invalid_index ? invalid_index : tmap[nbr_[t][k]];
      }
      m_.tet_ref[u] = m_.tet_ref[t], patch_[u] = patch_[t];
    }
    for (Index v = 0; v < nv; ++v) vtet_[v] = vtet_[v] == invalid_index ? invalid_index : tmap[vtet_[v]];
    m_.xyz.resize(3 * nv), cls_.resize(nv), vtet_.resize(nv), valive_.assign(nv, 1), free_v_.clear();
    m_.tets.resize(4 * nt), m_.tet_ref.resize(nt), nbr_.resize(nt), patch_.resize(nt), free_t_.clear();
    std::unordered_map<std::uint64_t, int> features;
    for (auto [k, ref] : features_) {
      const Index a = vmap[k >> 32], b = vmap[k & 0xffffffffu];
      if (a != invalid_index && b != invalid_index) features[key(a, b)] = ref;
    }
    features_ = std::move(features);
    m_.tris.clear(), m_.tri_ref.clear();
    for (Index t = 0; t < nt; ++t)
      for (int i = 0; i < 4; ++i) {
        if (patch_[t][i] == ar3::no_patch || (nbr_[t][i] != invalid_index && nbr_[t][i] < t)) continue;
        for (int k : ar3::tet_face_vertices[i]) m_.tris.push_back(m_.tets[4 * t + k]);
        m_.tri_ref.push_back(patch_[t][i]);
      }
    return vmap;
  }

 private:
  Solver_mesh& m_;
  std::vector<ar3::Vertex_class> cls_;
  std::vector<Index> vtet_;
  std::vector<std::uint8_t> valive_;
  std::vector<Index> free_v_, free_t_;
  std::vector<std::array<Index, 4>> nbr_;
  std::vector<std::array<int, 4>> patch_;
  std::unordered_map<std::uint64_t, int> features_;
  mutable std::vector<Index> scratch_;
};

static_assert(ar3::Remeshable_mesh_3<Solver_mesh_adaptor>);

// ---- the solver's side ----------------------------------------------------------
static ar3::Mesh_data records(const Solver_mesh& m) {
  ar3::Mesh_data d;
  for (std::size_t v = 0; v * 3 < m.xyz.size(); ++v) d.points.push_back({m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]});
  d.point_refs.assign(d.points.size(), 0);
  for (std::size_t t = 0; t * 4 < m.tets.size(); ++t)
    d.tetrahedra.push_back({Index(m.tets[4 * t]), Index(m.tets[4 * t + 1]), Index(m.tets[4 * t + 2]), Index(m.tets[4 * t + 3])});
  d.tetrahedron_refs = m.tet_ref;
  for (std::size_t f = 0; f * 3 < m.tris.size(); ++f)
    d.triangles.push_back({Index(m.tris[3 * f]), Index(m.tris[3 * f + 1]), Index(m.tris[3 * f + 2])});
  d.triangle_refs = m.tri_ref;
  return d;
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: " << argv[0] << " IN.mesh OUT.mesh\n";
    return 2;
  }
  try {
    // The solver's mesh (here read from a file; a solver would have it already).
    Solver_mesh sm;
    const ar3::Mesh_data in = ar3::io::read_mesh(argv[1]);
    for (const auto& p : in.points) sm.xyz.insert(sm.xyz.end(), p.begin(), p.end());
    for (const auto& t : in.tetrahedra) sm.tets.insert(sm.tets.end(), t.begin(), t.end());
    sm.tet_ref = in.tetrahedron_refs;
    for (const auto& f : in.triangles) sm.tris.insert(sm.tris.end(), f.begin(), f.end());
    sm.tri_ref = in.triangle_refs;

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
    // The solver's arrays now hold the adapted mesh.
    const ar3::Mesh_data out = records(sm);
    const ar3::Validity_report report = ar3::check_validity(out);
    std::cout << report.summary() << '\n';
    const ar3::Mesh_statistics stats = ar3::compute_statistics(out, ar3::metrics_at_vertices(field, out));
    std::cout << ar3::format_statistics(stats);
    const std::set<int> patches(sm.tri_ref.begin(), sm.tri_ref.end());
    int failures = 0;
    auto check = [&](bool ok, const char* what) {
      std::cout << (ok ? "ok:     " : "FAILED: ") << what << '\n';
      failures += !ok;
    };
    check(report.valid(), "valid mesh (library validity check)");
    check(std::abs(report.total_volume - 1.0) < 1e-12, "volume of the cube kept");
    check(patches.size() == 6, "six boundary patches");
    check(stats.unit_share > 0.9, "more than 90 % of unit edges");
    ar3::io::write_mesh(argv[2], out);
    return failures == 0 ? 0 : 1;
  } catch (const ar3::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
