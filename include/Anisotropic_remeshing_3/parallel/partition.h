// Anisotropic_remeshing_3 — parts as data: a sub-mesh (a Tet_mesh_3 of its
// own) made of a set of tets of a mesh, and the merge of such parts back into
// one mesh. Independent of threads: the partitioned driver adapts parts on
// threads (parallel/partitioned_adapt.h), MPI would adapt them on ranks, and
// the boundary layers above frozen layers; all through these two functions.
//
//   extract_part(mesh, part_of_tet, k, tets_of_k, metrics, fields)
//     the tets of part k with their vertices, boundary faces (patch ids),
//     ridges (with refs), corners, vertex classes, metrics and vertex fields;
//     faces shared with another part become faces of the reserved patch
//     `part_interface_patch` (the cut), which the engine keeps frozen
//     (Adapt_parameters::frozen_patches). The cut's vertices are recorded by
//     position and source id: frozen vertices come back bit-identical, so a
//     part may be renumbered (adapt() compacts it) and still be merged.
//   merge_parts(parts, source)
//     one mesh again: cut vertices matched to their source vertex, cut faces
//     dropped (real patch faces on a cut restored once), every other vertex
//     appended part after part in the part's order (deterministic), ridges
//     and classes as the parts have them (those of the cut's own making
//     dropped), metrics and fields carried.
//
// A part's real boundary is classified exactly as in the source mesh (the
// source's ridges, corners and classes are imposed), so extract + merge
// without adapting gives back the same mesh (test/parallel_partition_test.cpp).
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_PARTITION_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_PARTITION_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/Tet_mesh_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/operators/remeshing_context.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The patch id of the faces a part shares with other parts (reserved: an
/// input patch with this id is refused by the partitioned driver).
inline constexpr int part_interface_patch = INT_MAX - 1;

/// One part: a mesh of its own, its link to the source mesh, its vertex data.
struct Mesh_part {
  Tet_mesh_3 mesh;
  std::vector<Index> source_vertex;  ///< at extraction: local vertex -> source vertex
  std::vector<Metric_3> metrics;     ///< per local vertex (after adapt(): its final metrics)
  std::vector<Vertex_field> fields;  ///< per local vertex
  /// The cut's vertices: (position, source vertex), sorted by position.
  std::vector<std::pair<std::array<double, 3>, Index>> cut_points;
  /// Faces of a real patch on the cut (source ids, patch): kept by the part of lower id only.
  std::vector<std::pair<Face_key, int>> cut_patch_faces;
  std::size_t cut_faces = 0;
  bool adapt = true;  ///< false: a part kept as it is (e.g. the rest of the mesh in later rounds)
};

/// The tets of each part, in increasing tet order.
inline std::vector<std::vector<Index>> tets_of_parts(const Tet_mesh_3& mesh, std::span<const int> part_of_tet,
                                                     int parts) {
  std::vector<std::vector<Index>> out(std::size_t(std::max(parts, 0)));
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      const int k = part_of_tet[t];
      if (k < 0 || k >= parts)
        throw Error("partition: tet " + std::to_string(t + 1) + " has part " + std::to_string(k) + ", expected [0, " +
                    std::to_string(parts) + ")");
      out[std::size_t(k)].push_back(t);
    }
  return out;
}

namespace partition_detail {
inline std::array<double, 3> key_of(const Vector_3& p) { return {p[0], p[1], p[2]}; }
}  // namespace partition_detail

/// Part k of `mesh`: the tets `tets` (those with part_of_tet == k).
/// `metrics` and `fields` are per source vertex (fields may be null).
inline Mesh_part extract_part(const Tet_mesh_3& mesh, std::span<const int> part_of_tet, int k,
                              std::span<const Index> tets, std::span<const Metric_3> metrics,
                              const std::vector<Vertex_field>* fields = nullptr) {
  Mesh_part part;
  std::vector<Index>& g = part.source_vertex;
  g.reserve(tets.size());
  for (Index t : tets)
    for (Index v : mesh.tet_vertices(t)) g.push_back(v);
  std::sort(g.begin(), g.end());
  g.erase(std::unique(g.begin(), g.end()), g.end());
  auto local = [&](Index v) { return Index(std::lower_bound(g.begin(), g.end(), v) - g.begin()); };
  Mesh_data d;
  d.points.reserve(g.size());
  d.point_refs.reserve(g.size());
  for (Index v : g) {
    const Vector_3& p = mesh.point(v);
    d.points.push_back({p[0], p[1], p[2]});
    d.point_refs.push_back(mesh.vertex_ref(v));
  }
  d.tetrahedra.reserve(tets.size());
  d.tetrahedron_refs.reserve(tets.size());
  std::vector<std::uint8_t> on_cut(g.size(), 0);
  for (Index t : tets) {
    const auto& tv = mesh.tet_vertices(t);
    d.tetrahedra.push_back({local(tv[0]), local(tv[1]), local(tv[2]), local(tv[3])});
    d.tetrahedron_refs.push_back(mesh.subdomain(t));
    for (int i = 0; i < 4; ++i) {
      const Index n = mesh.neighbor(t, i);
      const int patch = mesh.face_patch(t, i);
      const auto& f = tet_face_vertices[i];
      const Index a = tv[f[0]], b = tv[f[1]], c = tv[f[2]];
      const bool cut = n != invalid_index && part_of_tet[n] != k;
      if (cut) {
        d.triangles.push_back({local(a), local(b), local(c)});
        d.triangle_refs.push_back(part_interface_patch);
        for (Index v : {a, b, c}) on_cut[local(v)] = 1;
        ++part.cut_faces;
        if (patch != no_patch && k < part_of_tet[n]) part.cut_patch_faces.push_back({face_key(a, b, c), patch});
      } else if (patch != no_patch && (n == invalid_index || t < n)) {
        if (patch == part_interface_patch)
          throw Error("partition: patch id " + std::to_string(part_interface_patch) +
                      " is reserved for part interfaces; renumber this boundary patch");
        d.triangles.push_back({local(a), local(b), local(c)});
        d.triangle_refs.push_back(patch);
      }
    }
  }
  // The source's ridges along the part's boundary faces, with their refs.
  std::vector<std::uint64_t> ridge_keys;
  for (const auto& tri : d.triangles)
    for (int e = 0; e < 3; ++e) {
      const Index a = g[tri[e]], b = g[tri[(e + 1) % 3]];
      if (mesh.is_feature_edge(a, b)) ridge_keys.push_back(edge_key(tri[e], tri[(e + 1) % 3]));
    }
  std::sort(ridge_keys.begin(), ridge_keys.end());
  ridge_keys.erase(std::unique(ridge_keys.begin(), ridge_keys.end()), ridge_keys.end());
  for (std::uint64_t key : ridge_keys) {
    const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
    d.ridges.push_back(Index(d.edges.size()));
    d.edges.push_back({a, b});
    d.edge_refs.push_back(mesh.feature_edge_ref(g[a], g[b]));
  }
  for (Index v = 0; v < g.size(); ++v)
    if (mesh.vertex_class(g[v]) == Vertex_class::corner) d.corners.push_back(v);
  part.mesh.assign(d);
  // Ridges the cut made (its border with real patches, its own folds) stay
  // only between cut vertices (frozen); every other vertex gets its source class.
  std::vector<std::uint64_t> drop;
  for (const auto& [key, ref] : part.mesh.feature_edges()) {
    const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
    if (!mesh.is_feature_edge(g[a], g[b]) && !(on_cut[a] && on_cut[b])) drop.push_back(key);
  }
  for (std::uint64_t key : drop) part.mesh.remove_feature_edge(Index(key >> 32), Index(key & 0xffffffffu));
  for (Index v = 0; v < g.size(); ++v) {
    const Vertex_class c = mesh.vertex_class(g[v]);
    if (!on_cut[v]) part.mesh.set_vertex_class(v, c);
    else if (int(c) > int(part.mesh.vertex_class(v))) part.mesh.set_vertex_class(v, c);
  }
  for (Index v = 0; v < g.size(); ++v)
    if (on_cut[v]) part.cut_points.push_back({d.points[v], g[v]});
  std::sort(part.cut_points.begin(), part.cut_points.end());
  part.metrics.resize(g.size());
  for (Index v = 0; v < g.size(); ++v) part.metrics[v] = metrics[g[v]];
  if (fields)
    for (const Vertex_field& f : *fields) {
      Vertex_field lf{f.components, std::vector<double>(g.size() * std::size_t(f.components))};
      for (Index v = 0; v < g.size(); ++v)
        std::copy_n(f.values.begin() + std::size_t(g[v]) * f.components, f.components,
                    lf.values.begin() + std::size_t(v) * f.components);
      part.fields.push_back(std::move(lf));
    }
  return part;
}

/// What merge_parts() gives besides the mesh.
struct Merged_parts {
  std::vector<Metric_3> metrics;     ///< per vertex of the merged mesh
  std::vector<Vertex_field> fields;  ///< per vertex of the merged mesh
  std::vector<Face_key> cut_faces;   ///< the parts' cut faces, in merged vertex ids, sorted
  std::size_t cut_vertices = 0;      ///< merged vertices [0, cut_vertices) are the cut's
};

/// One mesh of the parts (each adapted or not, its metrics and fields per
/// its current vertices). `source` is the mesh the parts were extracted from,
/// or what stands for it (the distributed round 1, parallel/mpi_round1.h):
/// point(s), vertex_ref(s), vertex_class(s) and is_feature_edge(s, t) of the
/// cut's source vertices. A source with a member `own_classes = true` leaves
/// the cut vertices' classes and the feature edges between them to the merged
/// mesh's own classification (classify_boundary).
template <class Source = Tet_mesh_3>
Tet_mesh_3 merge_parts(const std::vector<Mesh_part>& parts, const Source& source, Merged_parts& out) {
  constexpr bool own_classes = requires { requires Source::own_classes; };
  using partition_detail::key_of;
  std::vector<Index> cut;
  for (const Mesh_part& p : parts)
    for (const auto& cp : p.cut_points) cut.push_back(cp.second);
  std::sort(cut.begin(), cut.end());
  cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
  auto cut_id = [&](Index s) { return Index(std::lower_bound(cut.begin(), cut.end(), s) - cut.begin()); };
  Mesh_data d;
  std::vector<Vertex_class> cls;
  std::vector<Metric_3>& metrics = out.metrics;
  metrics.assign(cut.size(), Metric_3());
  std::vector<Vertex_field>& fields = out.fields;
  fields.clear();
  if (!parts.empty())
    for (const Vertex_field& f : parts.front().fields)
      fields.push_back({f.components, std::vector<double>(cut.size() * std::size_t(f.components), 0.0)});
  for (Index s : cut) {
    const Vector_3& p = source.point(s);
    d.points.push_back({p[0], p[1], p[2]});
    d.point_refs.push_back(source.vertex_ref(s));
    cls.push_back(source.vertex_class(s));
  }
  std::map<std::uint64_t, int> ridges;
  out.cut_faces.clear();
  std::vector<Index> to_merged;
  std::vector<std::uint64_t> cut_edges;  // the edges of this part's cut faces (merged ids)
  for (const Mesh_part& part : parts) {
    cut_edges.clear();
    const Tet_mesh_3& m = part.mesh;
    to_merged.assign(m.vertex_capacity(), invalid_index);
    for (Index v = 0; v < m.vertex_capacity(); ++v) {
      if (!m.is_vertex_alive(v)) continue;
      const auto key = key_of(m.point(v));
      auto it = std::lower_bound(part.cut_points.begin(), part.cut_points.end(), key,
                                 [](const auto& cp, const std::array<double, 3>& k) { return cp.first < k; });
      Index id;
      if (it != part.cut_points.end() && it->first == key) {
        id = cut_id(it->second);
      } else {
        id = Index(d.points.size());
        d.points.push_back(key);
        d.point_refs.push_back(m.vertex_ref(v));
        cls.push_back(m.vertex_class(v));
        metrics.emplace_back();
        for (Vertex_field& f : fields) f.values.resize(f.values.size() + std::size_t(f.components), 0.0);
      }
      to_merged[v] = id;
      if (v < part.metrics.size()) metrics[id] = part.metrics[v];
      for (std::size_t k = 0; k < fields.size() && k < part.fields.size(); ++k) {
        const int n = fields[k].components;
        if (std::size_t(v + 1) * n <= part.fields[k].values.size())
          std::copy_n(part.fields[k].values.begin() + std::size_t(v) * n, n, fields[k].values.begin() + std::size_t(id) * n);
      }
    }
    for (Index t = 0; t < m.tet_capacity(); ++t) {
      if (!m.is_tet_alive(t)) continue;
      const auto& tv = m.tet_vertices(t);
      d.tetrahedra.push_back({to_merged[tv[0]], to_merged[tv[1]], to_merged[tv[2]], to_merged[tv[3]]});
      d.tetrahedron_refs.push_back(m.subdomain(t));
      for (int i = 0; i < 4; ++i) {
        const int patch = m.face_patch(t, i);
        if (patch == no_patch) continue;
        const auto& f = tet_face_vertices[i];
        const Index a = to_merged[tv[f[0]]], b = to_merged[tv[f[1]]], c = to_merged[tv[f[2]]];
        if (patch == part_interface_patch) {
          out.cut_faces.push_back(face_key(a, b, c));
          cut_edges.insert(cut_edges.end(), {edge_key(a, b), edge_key(b, c), edge_key(c, a)});
          continue;
        }
        const Index n = m.neighbor(t, i);
        if (n != invalid_index && n < t) continue;  // a face inside the part: once
        d.triangles.push_back({a, b, c});
        d.triangle_refs.push_back(patch);
      }
    }
    std::sort(cut_edges.begin(), cut_edges.end());
    for (const auto& [key, ref] : m.feature_edges()) {
      const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
      if (a >= to_merged.size() || b >= to_merged.size() || to_merged[a] == invalid_index ||
          to_merged[b] == invalid_index)
        continue;
      const Index ma = to_merged[a], mb = to_merged[b];
      // The cut's own ridges (its borders with the real patches, its folds)
      // lie on its faces, which the part kept as they were. A ridge between
      // two cut vertices off the cut's faces is the part's: a collapse of the
      // ridge vertex between them made it (a frozen vertex may be a
      // collapse's target), and it stays.
      if (ma < cut.size() && mb < cut.size() && !source.is_feature_edge(cut[ma], cut[mb]) &&
          std::binary_search(cut_edges.begin(), cut_edges.end(), edge_key(ma, mb)))
        continue;
      ridges.emplace(edge_key(ma, mb), ref);
    }
    for (const auto& [key, patch] : part.cut_patch_faces) {
      d.triangles.push_back({cut_id(key[0]), cut_id(key[1]), cut_id(key[2])});
      d.triangle_refs.push_back(patch);
    }
  }
  for (const auto& [key, ref] : ridges) {
    d.ridges.push_back(Index(d.edges.size()));
    d.edges.push_back({Index(key >> 32), Index(key & 0xffffffffu)});
    d.edge_refs.push_back(ref);
  }
  for (Index v = 0; v < cls.size(); ++v)
    if (cls[v] == Vertex_class::corner) d.corners.push_back(v);
  Tet_mesh_3 merged(d);
  std::vector<std::uint64_t> drop;
  for (const auto& [key, ref] : merged.feature_edges())
    if (!ridges.count(key) && !(own_classes && Index(key >> 32) < cut.size() && Index(key & 0xffffffffu) < cut.size()))
      drop.push_back(key);
  for (std::uint64_t key : drop) merged.remove_feature_edge(Index(key >> 32), Index(key & 0xffffffffu));
  for (Index v = own_classes ? Index(cut.size()) : 0; v < cls.size(); ++v) merged.set_vertex_class(v, cls[v]);
  std::sort(out.cut_faces.begin(), out.cut_faces.end());
  out.cut_faces.erase(std::unique(out.cut_faces.begin(), out.cut_faces.end()), out.cut_faces.end());
  out.cut_vertices = cut.size();
  return merged;
}

/// Round 1: slabs across the longest axis of the bounding box, cut at the
/// quantiles of `weight` (per tet, e.g. the predicted output) of the tet
/// centroids' coordinate. Deterministic: ties by tet index.
inline std::vector<int> slab_partition(const Tet_mesh_3& mesh, std::span<const double> weight, int parts) {
  std::vector<int> part(mesh.tet_capacity(), -1);
  Vector_3 lo = Vector_3::Constant(1e300), hi = Vector_3::Constant(-1e300);
  for (Index v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_vertex_alive(v)) lo = lo.cwiseMin(mesh.point(v)), hi = hi.cwiseMax(mesh.point(v));
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  std::vector<std::pair<double, Index>> order;
  double total = 0.0;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      const auto& tv = mesh.tet_vertices(t);
      double c = 0.0;
      for (Index v : tv) c += mesh.point(v)[axis];
      order.push_back({c, t});
      total += weight[t];
    }
  std::sort(order.begin(), order.end());
  double sum = 0.0;
  for (const auto& [c, t] : order) {
    const double mid = sum + 0.5 * weight[t];
    sum += weight[t];
    part[t] = std::clamp(int(std::floor(double(parts) * mid / (total > 0.0 ? total : 1.0))), 0, parts - 1);
  }
  return part;
}

/// Round 1 for more than two parts: recursive coordinate bisection of the
/// tet centroids. A set of tets for k parts is cut across the longest side of
/// its centroids' box, at the point where the `weight` (per tet, e.g. the
/// predicted output) before it is floor(k/2)/k of the set's (a tet goes to the
/// side holding its weight's midpoint); each side gets floor(k/2) and
/// ceil(k/2) parts, numbered depth first. Each part's weight is within
/// ceil(log2 k) × the largest tet weight of total/k (test). Unlike slabs, the
/// parts of k > 2 stay thick in every direction (cuts across all three
/// axes), so a cut is at most a few parts' faces, not k − 1 planes across the
/// whole mesh. Deterministic: from the mesh and the weights only, ties by tet
/// index.
inline std::vector<int> rcb_partition(const Tet_mesh_3& mesh, std::span<const double> weight, int parts) {
  std::vector<int> part(mesh.tet_capacity(), -1);
  std::vector<Vector_3> centroid(mesh.tet_capacity(), Vector_3::Zero());
  std::vector<Index> all;
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t)) {
      for (Index v : mesh.tet_vertices(t)) centroid[t] += 0.25 * mesh.point(v);
      all.push_back(t);
    }
  struct Range {
    std::vector<Index> tets;
    int first, count;
  };
  std::vector<Range> todo;
  todo.push_back({std::move(all), 0, std::max(parts, 1)});
  std::vector<std::pair<double, Index>> key;
  while (!todo.empty()) {
    Range r = std::move(todo.back());
    todo.pop_back();
    if (r.count == 1 || r.tets.size() < 2) {
      for (Index t : r.tets) part[t] = r.first;
      continue;
    }
    Vector_3 lo = Vector_3::Constant(1e300), hi = Vector_3::Constant(-1e300);
    for (Index t : r.tets) lo = lo.cwiseMin(centroid[t]), hi = hi.cwiseMax(centroid[t]);
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    key.clear();
    double total = 0.0;
    for (Index t : r.tets) key.push_back({centroid[t][axis], t}), total += weight[t];
    std::sort(key.begin(), key.end());
    const int left_count = r.count / 2;
    const double target = total * double(left_count) / double(r.count);
    Range left{{}, r.first, left_count}, right{{}, r.first + left_count, r.count - left_count};
    double sum = 0.0;
    for (const auto& [c, t] : key) {
      const double mid = sum + 0.5 * weight[t];
      sum += weight[t];
      (mid < target ? left : right).tets.push_back(t);
    }
    if (left.tets.empty()) left.tets.push_back(right.tets.front()), right.tets.erase(right.tets.begin());
    if (right.tets.empty()) right.tets.push_back(left.tets.back()), left.tets.pop_back();
    todo.push_back(std::move(right));
    todo.push_back(std::move(left));
  }
  return part;
}

/// The round-1 partition of the drivers (threads and MPI alike): slabs for
/// two parts (one cut plane), recursive coordinate bisection for more.
inline std::vector<int> first_partition(const Tet_mesh_3& mesh, std::span<const double> weight, int parts) {
  return parts <= 2 ? slab_partition(mesh, weight, parts) : rcb_partition(mesh, weight, parts);
}

/// Grows the tet set `in` (`in[t] != 0`, indexed by tet) by `layers` layers
/// through faces: each layer adds the neighbours, not yet in, of the last
/// layer's tets, starting from `front` (the tets of `in` to grow from). The
/// bands of band_partition() and of the distributed round 2
/// (parallel/mpi_round2.h).
inline void grow_by_face_layers(const Tet_mesh_3& mesh, std::vector<std::uint8_t>& in, std::vector<Index> front,
                                int layers) {
  for (int l = 0; l < layers; ++l) {
    std::vector<Index> next;
    for (Index t : front)
      for (int i = 0; i < 4; ++i) {
        const Index n = mesh.neighbor(t, i);
        if (n != invalid_index && !in[n]) in[n] = 1, next.push_back(n);
      }
    front = std::move(next);
  }
}

/// Later rounds: the balls of the seed vertices (`seed[v] != 0`, so those
/// vertices are inside, free to move), grown by `layers` layers of tets
/// through faces, split into connected parts (through faces), numbered by
/// their smallest tet; every other tet goes to one more part, kept as it is
/// (the last). Returns the part count (bands + 1).
inline int band_partition(const Tet_mesh_3& mesh, std::span<const std::uint8_t> seed, int layers, std::vector<int>& part) {
  const std::size_t nt = mesh.tet_capacity();
  std::vector<std::uint8_t> in(nt, 0);
  for (Index t = 0; t < nt; ++t)
    if (mesh.is_tet_alive(t))
      for (Index v : mesh.tet_vertices(t))
        if (v < seed.size() && seed[v]) {
          in[t] = 1;
          break;
        }
  std::vector<Index> front;
  for (Index t = 0; t < nt; ++t)
    if (in[t]) front.push_back(t);
  grow_by_face_layers(mesh, in, std::move(front), layers);
  part.assign(nt, -1);
  int bands = 0;
  std::vector<Index> stack;
  for (Index s = 0; s < nt; ++s) {
    if (!in[s] || part[s] >= 0) continue;
    part[s] = bands;
    stack.assign(1, s);
    while (!stack.empty()) {
      const Index t = stack.back();
      stack.pop_back();
      for (int i = 0; i < 4; ++i) {
        const Index n = mesh.neighbor(t, i);
        if (n != invalid_index && in[n] && part[n] < 0) part[n] = bands, stack.push_back(n);
      }
    }
    ++bands;
  }
  for (Index t = 0; t < nt; ++t)
    if (mesh.is_tet_alive(t) && part[t] < 0) part[t] = bands;
  return bands + 1;
}

/// The same, seeded by the vertices of the last round's cut faces.
inline int band_partition(const Tet_mesh_3& mesh, std::span<const Face_key> cut_faces, int layers,
                          std::vector<int>& part) {
  std::vector<std::uint8_t> seed(mesh.vertex_capacity(), 0);
  for (const Face_key& f : cut_faces)
    for (Index v : f)
      if (v < seed.size()) seed[v] = 1;
  return band_partition(mesh, std::span<const std::uint8_t>(seed), layers, part);
}

/// Splits each of the parts [0, adapted) with more than `max_tets` tets in
/// two, again and again, across the longest side of the box of its tets'
/// centroids at their median (ties by tet index): bands on several threads.
/// Parts [adapted, parts) are renumbered after the new ones, in order.
/// Returns the new part count. Deterministic: from the mesh only.
inline int split_large_parts(const Tet_mesh_3& mesh, std::vector<int>& part, int parts, int adapted,
                             std::size_t max_tets) {
  if (max_tets == 0) return parts;
  std::vector<std::vector<Index>> groups(std::size_t(std::max(adapted, 0)));
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t) && part[t] >= 0 && part[t] < adapted) groups[std::size_t(part[t])].push_back(t);
  auto centroid = [&](Index t) {
    Vector_3 c = Vector_3::Zero();
    for (Index v : mesh.tet_vertices(t)) c += mesh.point(v);
    return Vector_3(0.25 * c);
  };
  std::vector<std::vector<Index>> out;
  std::vector<std::vector<Index>> todo(groups.rbegin(), groups.rend());  // a stack: the first group first
  while (!todo.empty()) {
    std::vector<Index> g = std::move(todo.back());
    todo.pop_back();
    if (g.size() <= max_tets) {
      out.push_back(std::move(g));
      continue;
    }
    Vector_3 lo = Vector_3::Constant(1e300), hi = Vector_3::Constant(-1e300);
    std::vector<std::pair<double, Index>> key;
    key.reserve(g.size());
    for (Index t : g) {
      const Vector_3 c = centroid(t);
      lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    for (Index t : g) key.push_back({centroid(t)[axis], t});
    std::sort(key.begin(), key.end());
    std::vector<Index> first, second;
    for (std::size_t i = 0; i < key.size(); ++i) (2 * i < key.size() ? first : second).push_back(key[i].second);
    std::sort(first.begin(), first.end());
    std::sort(second.begin(), second.end());
    todo.push_back(std::move(second));
    todo.push_back(std::move(first));
  }
  const int pieces = int(out.size());
  for (Index t = 0; t < mesh.tet_capacity(); ++t)
    if (mesh.is_tet_alive(t) && part[t] >= adapted) part[t] = pieces + (part[t] - adapted);
  for (int k = 0; k < pieces; ++k)
    for (Index t : out[std::size_t(k)]) part[t] = k;
  return pieces + (parts - adapted);
}

/// The message every rank of a distributed run stops with when the pieces'
/// checks failed: names the first failing rank (`first`, of `ranks`), what
/// failed there (`what`) and how many ranks failed (`failed`). Used by
/// combined_verdict() and by its MPI form (mpi::allreduce_verdict in
/// parallel/mpi_adapt.h), so both give the same text.
inline std::string verdict_message(int first, int ranks, int failed, const std::string& what) {
  return "the piece of rank " + std::to_string(first) + " of " + std::to_string(ranks) + " is invalid (" +
         std::to_string(failed) + (failed == 1 ? " rank" : " ranks") + " failed the check; nothing was written): " + what;
}

/// The ranks' verdicts on their pieces combined (entry r: rank r's, empty when
/// its piece is valid, else what failed): empty when every piece is valid,
/// else verdict_message() of the lowest failing rank. What the MPI reduction
/// computes (a minimum of the failing ranks and a sum of the failures).
inline std::string combined_verdict(std::span<const std::string> verdicts) {
  int first = -1, failed = 0;
  for (std::size_t r = 0; r < verdicts.size(); ++r)
    if (!verdicts[r].empty()) {
      if (first < 0) first = int(r);
      ++failed;
    }
  return first < 0 ? std::string() : verdict_message(first, int(verdicts.size()), failed, verdicts[std::size_t(first)]);
}

}  // namespace Anisotropic_remeshing_3

#endif
