// Anisotropic_remeshing_3 — the CGAL backend over a Mesh_3 complex:
// Mesh_complex_3_mesh, Triangulation_3_mesh plus the complex's features.
#ifndef ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_MESH_COMPLEX_3_MESH_H
#define ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_MESH_COMPLEX_3_MESH_H

#include <Anisotropic_remeshing_3/backends/CGAL_triangulation_3_mesh.h>
#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/boundary_classification.h>
#include <Anisotropic_remeshing_3/mesh_tables.h>
#include <Anisotropic_remeshing_3/concepts.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/mesh_vocabulary.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_3.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The same over the triangulation of a Mesh_3 complex
/// (CGAL::Mesh_complex_3_in_triangulation_3): its edges in complex are the
/// initial ridges and its corners the initial corners; ridges found by the
/// classification are added to the complex; every later change of a ridge
/// is mirrored in the complex, and compact() recounts the cells and facets
/// in complex (rescan_after_load_of_triangulation).
template <class C3T3>
class Mesh_complex_3_mesh : public Triangulation_3_mesh<typename C3T3::Triangulation> {
  using Base = Triangulation_3_mesh<typename C3T3::Triangulation>;

 public:
  using typename Base::Feature_edge;
  using typename Base::Vertex_handle;
  using Curve_index = typename C3T3::Curve_index;

  explicit Mesh_complex_3_mesh(C3T3& c3t3, const Classification_options& options = {})
      : Mesh_complex_3_mesh(c3t3, read_features(c3t3), read_corners(c3t3), options) {}

  C3T3& complex() { return c3t3_; }

  void add_feature_edge(Index a, Index b, int ref) {
    Base::add_feature_edge(a, b, ref);
    const Vertex_handle va = this->vertex_handle(a), vb = this->vertex_handle(b);
    if (c3t3_.is_in_complex(va, vb)) c3t3_.remove_from_complex(va, vb);
    c3t3_.add_to_complex(va, vb, Curve_index(ref));
  }
  void remove_feature_edge(Index a, Index b) {
    Base::remove_feature_edge(a, b);
    const Vertex_handle va = this->vertex_handle(a), vb = this->vertex_handle(b);
    if (c3t3_.is_in_complex(va, vb)) c3t3_.remove_from_complex(va, vb);
  }
  std::vector<Index> compact() {
    std::vector<Index> map = Base::compact();
    c3t3_.rescan_after_load_of_triangulation();
    return map;
  }

 private:
  Mesh_complex_3_mesh(C3T3& c3t3, std::vector<Feature_edge> features, std::vector<Vertex_handle> corners,
                      const Classification_options& options)
      : Base(c3t3.triangulation(), features, corners, options), c3t3_(c3t3) {
    // The complex's edges become exactly the ridges kept.
    for (const Feature_edge& e : features)
      if (c3t3_.is_in_complex(e.a, e.b)) c3t3_.remove_from_complex(e.a, e.b);
    for (const auto& [key, ref] : this->feature_edges())
      c3t3_.add_to_complex(this->vertex_handle(Index(key >> 32)), this->vertex_handle(Index(key & 0xffffffffu)),
                           Curve_index(ref));
    this->write_attributes();
    c3t3_.rescan_after_load_of_triangulation();
  }
  static std::vector<Feature_edge> read_features(const C3T3& c3t3) {
    std::vector<Feature_edge> f;
    for (auto e = c3t3.edges_in_complex_begin(); e != c3t3.edges_in_complex_end(); ++e)
      f.push_back({e->first->vertex(e->second), e->first->vertex(e->third), int(c3t3.curve_index(*e))});
    return f;
  }
  static std::vector<Vertex_handle> read_corners(const C3T3& c3t3) {
    std::vector<Vertex_handle> c;
    for (auto v = c3t3.vertices_in_complex_begin(); v != c3t3.vertices_in_complex_end(); ++v) c.push_back(v);
    return c;
  }

  C3T3& c3t3_;
};

}  // namespace Anisotropic_remeshing_3

#endif
