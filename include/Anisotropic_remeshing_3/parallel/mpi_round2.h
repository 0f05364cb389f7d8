// Anisotropic_remeshing_3 — round 2 with round 1's parts kept on their ranks,
// and the gathered output streamed to rank 0 (doc/parallel.md, "Distributed
// round 2"): after round1_on_ranks() (parallel/mpi_round1.h) no rank merges
// the whole mesh.
//
//   - global vertex numbers: round 1's cut vertices keep the input's (0-based
//     file ids, < V); every other vertex of part k gets V + (the new vertices
//     of the parts before k) + its rank in the part: the counts per part are
//     summed over the ranks (an exclusive prefix by part, 64-bit), so the
//     numbers do not depend on P;
//   - the band: in each part, the tets holding a round-1 cut vertex grown by
//     Partition_parameters::band_layers layers through faces (the same tets
//     as band_partition() on the merged mesh: a path into the other part
//     crosses the cut at a face whose tets are both in the first layer);
//   - each part's band tets (vertex numbers, coordinates, refs, classes,
//     metrics; its faces to the rest of the part as the frozen patch) go to
//     rank 0, part after part, where they make one mesh by vertex number
//     (round 1's cut inside it, free), adapted as one part (not bisected:
//     no round 3);
//   - the output: each rank streams the rest of its parts (the tets not in
//     the band) to rank 0 in part order, which lays them end to end as a
//     Mesh_data (vertices by first use), then the adapted band (its frozen
//     vertices matched by position to their numbers).
// Only one cycle (the next cycle's round 1 would need the partition of a
// distributed mesh); rank 0 holds the band and the gathered Mesh_data (no
// Tet_mesh_3 of the whole mesh). With `per_rank` (--per-rank) there is no
// gather: the rests stay on their ranks, numbered as the gathered file
// numbers them, and rank 0 sends each rank the adapted band's tets of its
// parts (per_rank_output); no rank holds the whole mesh.
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_MPI_ROUND2_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_MPI_ROUND2_H

#include <Anisotropic_remeshing_3/parallel/mpi_round1.h>

#include <map>

namespace Anisotropic_remeshing_3::mpi {

/// What the distributed round 2 did (rank 0).
struct Distributed_round2_report {
  Round_report round1, round2;            ///< the rounds' figures
  std::vector<double> band_tets_per_rank;  ///< band tets each rank sent
  std::vector<double> rest_tets_per_rank;  ///< tets each rank kept (and streamed to the output)
  std::vector<double> memory_mb;           ///< per rank: the running peak after the band was adapted
  double band_seconds = 0.0, gather_seconds = 0.0;
};

/// The gathered output on rank 0: the mesh and its vertex metrics; or, with
/// `per_rank`, each rank's own piece (no gather: "--per-rank" in
/// doc/parallel.md), its vertex metrics and the global vertex count.
struct Gathered_output {
  Mesh_data mesh;
  std::vector<Metric_3> metrics;
  Rank_piece piece;                   ///< per_rank: this rank's piece (global numbers 1-based)
  std::uint64_t global_vertices = 0;  ///< per_rank: vertices of the whole mesh
};

namespace mpi_round2_detail {

inline std::array<double, 9> to9(const Metric_3& m) {
  std::array<double, 9> a;
  const Matrix_3 x = m.matrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[std::size_t(3 * i + j)] = x(i, j);
  return a;
}
inline Metric_3 from9(const std::array<double, 9>& a) {
  Matrix_3 x;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) x(i, j) = a[std::size_t(3 * i + j)];
  return Metric_3::from_matrix(x);
}

/// Vertices, tets, triangles and feature edges by global vertex number.
struct Piece {
  std::vector<std::uint64_t> gid;
  std::vector<std::array<double, 3>> x;
  std::vector<int> ref;
  std::vector<std::uint8_t> cls;
  std::vector<std::array<double, 9>> metric;
  std::vector<std::array<std::uint64_t, 4>> tets;
  std::vector<int> tet_refs;
  std::vector<std::array<std::uint64_t, 3>> triangles;
  std::vector<int> triangle_refs;
  std::vector<std::array<std::uint64_t, 2>> features;
  std::vector<int> feature_refs;
  void put(Byte_writer& w) const {
    w.put_vector(gid), w.put_vector(x), w.put_vector(ref), w.put_vector(cls), w.put_vector(metric);
    w.put_vector(tets), w.put_vector(tet_refs), w.put_vector(triangles), w.put_vector(triangle_refs);
    w.put_vector(features), w.put_vector(feature_refs);
  }
  void get(Byte_reader& r) {
    gid = r.get_vector<std::uint64_t>(), x = r.get_vector<std::array<double, 3>>(), ref = r.get_vector<int>();
    cls = r.get_vector<std::uint8_t>(), metric = r.get_vector<std::array<double, 9>>();
    tets = r.get_vector<std::array<std::uint64_t, 4>>(), tet_refs = r.get_vector<int>();
    triangles = r.get_vector<std::array<std::uint64_t, 3>>(), triangle_refs = r.get_vector<int>();
    features = r.get_vector<std::array<std::uint64_t, 2>>(), feature_refs = r.get_vector<int>();
  }
};

/// The tets of `m` with `in[t] == want` as a Piece; `vertex_ok(v)` says which
/// vertices' records to add (all of those tets' by default). Faces of a
/// selected tet towards a tet not selected become `cut_patch` triangles when
/// cut_patch != no_patch; real patch faces are kept once (at the lower tet,
/// or at the selected side when the other is not selected and cut_patch ==
/// no_patch); faces of the patch part_interface_patch are left out.
template <class Keep_feature>
Piece piece_of(const Tet_mesh_3& m, const Mesh_part& part, const std::vector<std::uint64_t>& gid,
               const std::vector<std::uint8_t>& in, std::uint8_t want, int cut_patch, Keep_feature&& keep_feature) {
  Piece p;
  std::vector<std::uint8_t> used(m.vertex_capacity(), 0);
  for (Index t = 0; t < m.tet_capacity(); ++t) {
    if (!m.is_tet_alive(t) || in[t] != want) continue;
    const auto& tv = m.tet_vertices(t);
    p.tets.push_back({gid[tv[0]], gid[tv[1]], gid[tv[2]], gid[tv[3]]}), p.tet_refs.push_back(m.subdomain(t));
    for (Index v : tv) used[v] = 1;
    for (int i = 0; i < 4; ++i) {
      const Index n = m.neighbor(t, i);
      const int patch = m.face_patch(t, i);
      const auto& f = tet_face_vertices[std::size_t(i)];
      const std::array<std::uint64_t, 3> g{gid[tv[f[0]]], gid[tv[f[1]]], gid[tv[f[2]]]};
      const bool across = n != invalid_index && in[n] != want;
      if (across && cut_patch != no_patch) {
        p.triangles.push_back(g), p.triangle_refs.push_back(cut_patch);
      } else if (patch != no_patch && patch != part_interface_patch && (n == invalid_index || across || t < n)) {
        p.triangles.push_back(g), p.triangle_refs.push_back(patch);
      }
    }
  }
  for (Index v = 0; v < m.vertex_capacity(); ++v)
    if (used[v]) {
      const Vector_3& x = m.point(v);
      p.gid.push_back(gid[v]), p.x.push_back({x[0], x[1], x[2]}), p.ref.push_back(m.vertex_ref(v));
      p.cls.push_back(std::uint8_t(m.vertex_class(v)));
      p.metric.push_back(to9(v < part.metrics.size() ? part.metrics[v] : Metric_3()));
    }
  for (const auto& [key, ref] : m.feature_edges()) {
    const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
    if (a < used.size() && b < used.size() && used[a] && used[b] && keep_feature(gid[a], gid[b]))
      p.features.push_back({gid[a], gid[b]}), p.feature_refs.push_back(ref);
  }
  return p;
}

/// The rest `p` of part k renumbered from part numbers to output numbers
/// (offset + its entry: p.gid is increasing).
inline void renumber_rest(Piece& p, std::uint64_t offset) {
  const std::vector<std::uint64_t> g = p.gid;
  auto to = [&](std::uint64_t x) { return offset + std::uint64_t(std::lower_bound(g.begin(), g.end(), x) - g.begin()); };
  for (std::size_t i = 0; i < p.gid.size(); ++i) p.gid[i] = offset + i;
  for (auto& t : p.tets)
    for (auto& v : t) v = to(v);
  for (auto& t : p.triangles)
    for (auto& v : t) v = to(v);
  for (auto& e : p.features)
    for (auto& v : e) v = to(v);
}

/// The number of round 2's frozen vertex at position `key` (`frozen`:
/// position, number; sorted), if there is one.
inline std::optional<std::uint64_t> frozen_at(const std::vector<std::pair<std::array<double, 3>, std::uint64_t>>& frozen,
                                              const std::array<double, 3>& key) {
  const auto it = std::lower_bound(frozen.begin(), frozen.end(), key,
                                   [](const auto& f, const std::array<double, 3>& k) { return f.first < k; });
  if (it == frozen.end() || it->first != key) return std::nullopt;
  return it->second;
}

/// Appends the tets, triangles and feature edges of `p` to `o`, its vertex
/// numbers mapped by `at` (every one of them must be there).
inline void append_piece(Mesh_data& o, const Piece& p, const std::unordered_map<std::uint64_t, Index>& at,
                         std::map<std::uint64_t, int>& features) {
  for (std::size_t i = 0; i < p.tets.size(); ++i)
    o.tetrahedra.push_back({at.at(p.tets[i][0]), at.at(p.tets[i][1]), at.at(p.tets[i][2]), at.at(p.tets[i][3])}),
        o.tetrahedron_refs.push_back(p.tet_refs[i]);
  for (std::size_t i = 0; i < p.triangles.size(); ++i)
    o.triangles.push_back({at.at(p.triangles[i][0]), at.at(p.triangles[i][1]), at.at(p.triangles[i][2])}),
        o.triangle_refs.push_back(p.triangle_refs[i]);
  for (std::size_t i = 0; i < p.features.size(); ++i)
    features.emplace(edge_key(at.at(p.features[i][0]), at.at(p.features[i][1])), p.feature_refs[i]);
}

/// Feature edges (by their edge keys in `o`'s numbering) as ridges of `o`.
inline void write_features(Mesh_data& o, const std::map<std::uint64_t, int>& features) {
  for (const auto& [key, ref] : features) {
    o.ridges.push_back(Index(o.edges.size()));
    o.edges.push_back({Index(key >> 32), Index(key & 0xffffffffu)});
    o.edge_refs.push_back(ref);
  }
}

/// The output's feature edges (write_features) and its corners (the vertices
/// of class corner): the one place both outputs (gathered, per rank) write them.
inline void write_features_and_corners(Mesh_data& o, const std::map<std::uint64_t, int>& features,
                                       const std::vector<Vertex_class>& cls) {
  write_features(o, features);
  for (Index v = 0; v < cls.size(); ++v)
    if (cls[v] == Vertex_class::corner) o.corners.push_back(v);
}

/// --per-rank without a gather: rank 0 numbers the adapted band's vertices
/// (frozen: their rest's number; new: after the rests, in order), gives each
/// band tet the part of the frozen faces it reaches first (a breadth-first
/// walk through faces from the tets on the band's frozen faces, in tet
/// order: a rule of the band alone, so not of P; a tet reaching none: part
/// 0) and sends each rank the band tets of its parts, with the faces to
/// other ranks as part_interface_patch triangles (also the rests' faces to
/// band tets on other ranks). Each rank lays its rests and its band tets end
/// to end by output number.
inline void per_rank_output(MPI_Comm comm, Round1_parts& r1, std::vector<Piece>& rests, const std::vector<std::uint64_t>& offset,
                            std::uint64_t rest_total, const std::vector<std::uint64_t>& base, std::optional<Mesh_part>& band_part,
                            const std::vector<std::pair<std::array<double, 3>, std::uint64_t>>& frozen,
                            const std::unordered_map<std::uint64_t, std::uint64_t>& final_of, Gathered_output& out) {
  const int rank = rank_of(comm), ranks = size_of(comm);
  for (std::size_t q = 0; q < rests.size(); ++q) renumber_rest(rests[q], offset[std::size_t(r1.k[q])]);
  for (Mesh_part& b : r1.built) b = Mesh_part();
  Piece mine;                // the band tets of this rank's parts
  Piece extra;               // interface triangles of the rests (to band tets of other ranks)
  std::uint64_t global = 0;
  if (rank == 0) {
    const Tet_mesh_3& m = band_part->mesh;
    const std::size_t nv = m.vertex_capacity(), nt = m.tet_capacity();
    std::vector<std::uint64_t> fin(nv, ~std::uint64_t(0));
    std::vector<int> frozen_part(nv, -1);
    std::uint64_t next = rest_total;
    for (Index v = 0; v < nv; ++v) {
      if (!m.is_vertex_alive(v)) continue;
      const auto key = partition_detail::key_of(m.point(v));
      if (const auto n = frozen_at(frozen, key)) {
        const auto f = final_of.find(*n);
        if (f == final_of.end()) throw Error("ar3-mpi: --per-rank: a frozen vertex of the band is in no rest (an internal error)");
        fin[v] = f->second;
        frozen_part[v] = int(std::upper_bound(base.begin(), base.end(), *n) - base.begin()) - 1;
      } else {
        fin[v] = next++;
      }
    }
    global = next;
    auto face_part = [&](Index t, int i) {
      for (int j : tet_face_vertices[std::size_t(i)])
        if (frozen_part[m.tet_vertices(t)[std::size_t(j)]] >= 0) return frozen_part[m.tet_vertices(t)[std::size_t(j)]];
      return 0;
    };
    std::vector<int> owner(nt, -1);
    std::vector<Index> front;
    for (Index t = 0; t < nt; ++t) {
      if (!m.is_tet_alive(t)) continue;
      for (int i = 0; i < 4; ++i)
        if (m.face_patch(t, i) == part_interface_patch) {
          const int k = face_part(t, i);
          if (owner[t] < 0 || k < owner[t]) owner[t] = k;
        }
      if (owner[t] >= 0) front.push_back(t);
    }
    for (std::size_t h = 0; h < front.size(); ++h)
      for (int i = 0; i < 4; ++i) {
        const Index n = m.neighbor(front[h], i);
        if (n != invalid_index && owner[n] < 0) owner[n] = owner[front[h]], front.push_back(n);
      }
    for (Index t = 0; t < nt; ++t)
      if (m.is_tet_alive(t) && owner[t] < 0) owner[t] = 0;
    std::vector<Piece> extras{std::size_t(ranks)};  // the rests' faces to band tets of another rank
    for (Index t = 0; t < nt; ++t)
      for (int i = 0; m.is_tet_alive(t) && i < 4; ++i) {
        if (m.face_patch(t, i) != part_interface_patch) continue;
        const int other = face_part(t, i) % ranks;
        if (other == owner[t] % ranks) continue;
        const auto& tv = m.tet_vertices(t);
        const auto& f = tet_face_vertices[std::size_t(i)];
        extras[std::size_t(other)].triangles.push_back({fin[tv[f[0]]], fin[tv[f[1]]], fin[tv[f[2]]]});
        extras[std::size_t(other)].triangle_refs.push_back(part_interface_patch);
      }
    for (int r = ranks - 1; r >= 0; --r) {
      Piece p;
      std::vector<std::uint8_t> used(nv, 0);
      for (Index t = 0; t < nt; ++t) {
        if (!m.is_tet_alive(t) || owner[t] % ranks != r) continue;
        const auto& tv = m.tet_vertices(t);
        p.tets.push_back({fin[tv[0]], fin[tv[1]], fin[tv[2]], fin[tv[3]]}), p.tet_refs.push_back(m.subdomain(t));
        for (Index v : tv) used[v] = 1;
        for (int i = 0; i < 4; ++i) {
          const auto& f = tet_face_vertices[std::size_t(i)];
          const std::array<std::uint64_t, 3> g{fin[tv[f[0]]], fin[tv[f[1]]], fin[tv[f[2]]]};
          const int patch = m.face_patch(t, i);
          const Index n = m.neighbor(t, i);
          if (patch == part_interface_patch) {  // a rest's face
            const int other = face_part(t, i) % ranks;
            if (other != r) p.triangles.push_back(g), p.triangle_refs.push_back(part_interface_patch);
          } else if (n != invalid_index && owner[n] % ranks != r) {  // a face to another rank: a real patch kept once
            const bool real = patch != no_patch && t < n;
            p.triangles.push_back(g), p.triangle_refs.push_back(real ? patch : part_interface_patch);
          } else if (patch != no_patch && (n == invalid_index || t < n)) {
            p.triangles.push_back(g), p.triangle_refs.push_back(patch);
          }
        }
      }
      for (Index v = 0; v < nv; ++v)
        if (used[v]) {
          const Vector_3& x = m.point(v);
          p.gid.push_back(fin[v]), p.x.push_back({x[0], x[1], x[2]}), p.ref.push_back(m.vertex_ref(v));
          p.cls.push_back(std::uint8_t(m.vertex_class(v)));
          p.metric.push_back(to9(v < band_part->metrics.size() ? band_part->metrics[v] : Metric_3()));
        }
      for (const auto& [key, ref] : m.feature_edges()) {
        const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
        if (used[a] && used[b] && !(frozen_part[a] >= 0 && frozen_part[b] >= 0))  // frozen: the rests have the true ones
          p.features.push_back({fin[a], fin[b]}), p.feature_refs.push_back(ref);
      }
      if (r == 0) {
        mine = std::move(p), extra = std::move(extras[0]);
      } else {
        Byte_writer w;
        p.put(w), extras[std::size_t(r)].put(w), w.put(global);
        extras[std::size_t(r)] = Piece();
        send_bytes(w.bytes(), r, mpi_detail::tag_results, comm);
      }
    }
    band_part.reset();
  } else {
    const std::vector<char> bytes = receive_bytes(0, mpi_detail::tag_results, comm);
    Byte_reader in(bytes);
    mine.get(in), extra.get(in), global = in.get<std::uint64_t>();
  }
  // This rank's file: its rests in part order, then its band tets.
  rests.push_back(std::move(mine));
  rests.push_back(std::move(extra));
  Mesh_data& o = out.piece.mesh;
  std::unordered_map<std::uint64_t, Index> at;
  std::map<std::uint64_t, int> features;
  std::vector<Vertex_class> cls;
  for (const Piece& p : rests)
    for (std::size_t i = 0; i < p.gid.size(); ++i)
      if (at.emplace(p.gid[i], Index(o.points.size())).second) {
        o.points.push_back(p.x[i]), o.point_refs.push_back(p.ref[i]), cls.push_back(Vertex_class(p.cls[i]));
        out.metrics.push_back(from9(p.metric[i])), out.piece.global_vertex.push_back(p.gid[i] + 1);
      }
  for (Piece& p : rests) {
    append_piece(o, p, at, features);
    p = Piece();
  }
  write_features_and_corners(o, features, cls);
  out.global_vertices = global;
}

}  // namespace mpi_round2_detail

/// Round 2 on the ranks and the gathered output (file comment), after
/// round1_on_ranks(). `input_vertices` is V, `layers` the band's layers.
/// Collective. Rank 0 gets the output; the others an empty one.
inline Gathered_output round2_on_ranks(MPI_Comm comm, Round1_parts&& r1, const Input_surface& surface,
                                       std::uint64_t input_vertices, int layers, const Part_adapter& adapt,
                                       Distributed_round2_report& rep, bool per_rank = false) {
  using namespace mpi_round2_detail;
  const int rank = rank_of(comm), ranks = size_of(comm);
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t V = input_vertices;
  const std::size_t K = std::size_t(r1.parts);
  // Round 1's figures, summed on rank 0.
  {
    Byte_writer w;
    Operation_counts c;
    double sum = 0.0, max = 0.0, cut = 0.0;
    for (std::size_t q = 0; q < r1.built.size(); ++q) {
      c += r1.reports[q].total, sum += r1.seconds[q], max = std::max(max, r1.seconds[q]);
      cut += double(r1.built[q].cut_faces);
    }
    std::vector<double> all(4 * std::size_t(ranks));
    const std::array<double, 4> mine{sum, max, cut, 0.0};
    MPI_Gather(mine.data(), 4, MPI_DOUBLE, all.data(), 4, MPI_DOUBLE, 0, comm);
    std::vector<Operation_counts> counts(static_cast<std::size_t>(ranks));
    MPI_Gather(&c, int(sizeof c), MPI_BYTE, counts.data(), int(sizeof c), MPI_BYTE, 0, comm);
    Round_report& rr = rep.round1;
    rr.round = 1, rr.parts = r1.parts;
    for (int r = 0; rank == 0 && r < ranks; ++r) {
      rr.counts += counts[std::size_t(r)];
      rr.part_seconds_sum += all[4 * std::size_t(r)], rr.part_seconds_max = std::max(rr.part_seconds_max, all[4 * std::size_t(r) + 1]);
      rr.cut_faces += std::size_t(all[4 * std::size_t(r) + 2]);
    }
    if (rank == 0) rr.adapt_seconds = *std::max_element(r1.rank_adapt.begin(), r1.rank_adapt.end());
  }
  // Global vertex numbers (64-bit): the cut's are the input's; the others by part.
  std::vector<std::vector<std::uint64_t>> gid(r1.built.size());
  std::vector<std::uint64_t> new_count(K, 0);
  for (std::size_t q = 0; q < r1.built.size(); ++q) {
    const Mesh_part& part = r1.built[q];
    const Tet_mesh_3& m = part.mesh;
    gid[q].assign(m.vertex_capacity(), ~std::uint64_t(0));
    std::uint64_t n = 0;
    for (Index v = 0; v < m.vertex_capacity(); ++v) {
      if (!m.is_vertex_alive(v)) continue;
      const auto key = partition_detail::key_of(m.point(v));
      const auto it = std::lower_bound(part.cut_points.begin(), part.cut_points.end(), key,
                                       [](const auto& cp, const std::array<double, 3>& k) { return cp.first < k; });
      if (it != part.cut_points.end() && it->first == key) gid[q][v] = it->second;
      else ++n;
    }
    new_count[std::size_t(r1.k[q])] = n;
  }
  MPI_Allreduce(MPI_IN_PLACE, new_count.data(), int(K), MPI_UINT64_T, MPI_SUM, comm);
  std::vector<std::uint64_t> base(K, V);
  for (std::size_t k = 1; k < K; ++k) base[k] = base[k - 1] + new_count[k - 1];
  for (std::size_t q = 0; q < r1.built.size(); ++q) {
    std::uint64_t next = base[std::size_t(r1.k[q])];
    const Tet_mesh_3& m = r1.built[q].mesh;
    for (Index v = 0; v < m.vertex_capacity(); ++v)
      if (m.is_vertex_alive(v) && gid[q][v] == ~std::uint64_t(0)) gid[q][v] = next++;
  }
  // The band of each part: round 1's cut vertices' tets, grown through faces.
  std::vector<std::vector<std::uint8_t>> band(r1.built.size());
  double band_tets = 0.0, rest_tets = 0.0;
  for (std::size_t q = 0; q < r1.built.size(); ++q) {
    const Tet_mesh_3& m = r1.built[q].mesh;
    std::vector<std::uint8_t>& in = band[q];
    in.assign(m.tet_capacity(), 0);
    std::vector<Index> front;
    for (Index t = 0; t < m.tet_capacity(); ++t)
      if (m.is_tet_alive(t))
        for (Index v : m.tet_vertices(t))
          if (gid[q][v] < V) {
            in[t] = 1, front.push_back(t);
            break;
          }
    grow_by_face_layers(m, in, std::move(front), layers);
    for (Index t = 0; t < m.tet_capacity(); ++t)
      if (m.is_tet_alive(t)) (in[t] ? band_tets : rest_tets) += 1.0;
  }
  rep.band_tets_per_rank = mpi_input_detail::gather_double(band_tets, comm);
  rep.rest_tets_per_rank = mpi_input_detail::gather_double(rest_tets, comm);

  // The band pieces to rank 0, part after part; the cut's own ridges (between
  // round 1's cut vertices, not the input's) left out.
  auto input_ridge = [&surface](std::uint64_t a, std::uint64_t b) {
    return std::binary_search(surface.ridges.begin(), surface.ridges.end(), edge_key(Index(a), Index(b)));
  };
  auto band_piece = [&](std::size_t q) {
    Piece p = piece_of(r1.built[q].mesh, r1.built[q], gid[q], band[q], 1, part_interface_patch,
                       [&](std::uint64_t a, std::uint64_t b) { return a >= V || b >= V || input_ridge(a, b); });
    for (const auto& [f, patch] : r1.built[q].cut_patch_faces)  // real patch faces on round 1's cut
      p.triangles.push_back({f[0], f[1], f[2]}), p.triangle_refs.push_back(patch);
    return p;
  };
  auto rest_piece = [&](std::size_t q) {
    return piece_of(r1.built[q].mesh, r1.built[q], gid[q], band[q], 0, no_patch, [](std::uint64_t, std::uint64_t) { return true; });
  };
  // --per-rank: the rests stay here, numbered as the gathered file numbers
  // them (part after part, vertices in order: the rests of two parts share
  // no vertex, as a round-1 cut vertex is in the band), then the band's new
  // vertices; `finals` gives rank 0 the numbers of the band's frozen vertices.
  std::vector<Piece> rests;
  std::vector<std::uint64_t> offset(K, 0);
  std::uint64_t rest_total = 0;
  if (per_rank) {
    std::vector<std::uint64_t> count(K, 0);
    for (std::size_t q = 0; q < r1.built.size(); ++q)
      rests.push_back(rest_piece(q)), count[std::size_t(r1.k[q])] = rests.back().gid.size();
    MPI_Allreduce(MPI_IN_PLACE, count.data(), int(K), MPI_UINT64_T, MPI_SUM, comm);
    for (std::size_t k = 0; k < K; ++k) offset[k] = rest_total, rest_total += count[k];
  }
  auto finals = [&](std::size_t q, const Piece& p) {
    std::vector<std::uint64_t> f(p.gid.size(), ~std::uint64_t(0));
    const std::vector<std::uint64_t>& g = rests[q].gid;  // increasing
    for (std::size_t i = 0; i < p.gid.size(); ++i) {
      const auto it = std::lower_bound(g.begin(), g.end(), p.gid[i]);
      if (it != g.end() && *it == p.gid[i]) f[i] = offset[std::size_t(r1.k[q])] + std::uint64_t(it - g.begin());
    }
    return f;
  };
  const auto tb = std::chrono::steady_clock::now();
  for (std::size_t q = 0; q < r1.built.size() && rank != 0; ++q) {
    Byte_writer w;
    const Piece p = band_piece(q);
    p.put(w);
    if (per_rank) w.put_vector(finals(q, p));
    send_bytes(w.bytes(), 0, mpi_detail::tag_results, comm);
  }
  std::unordered_map<std::uint64_t, std::uint64_t> final_of;  // rank 0, per_rank: a frozen vertex's number
  std::optional<Mesh_part> band_part;
  std::vector<std::pair<std::array<double, 3>, std::uint64_t>> frozen;  // round 2's cut: position, number
  if (rank == 0) {
    std::vector<Piece> pieces(K);
    for (std::size_t k = 0; k < K; ++k) {
      std::vector<std::uint64_t> f;
      if (int(k) % ranks == 0) {
        const std::size_t q = std::size_t(std::find(r1.k.begin(), r1.k.end(), int(k)) - r1.k.begin());
        pieces[k] = band_piece(q);
        if (per_rank) f = finals(q, pieces[k]);
      } else {
        const std::vector<char> bytes = receive_bytes(int(k) % ranks, mpi_detail::tag_results, comm);
        Byte_reader in(bytes);
        pieces[k].get(in);
        if (per_rank) f = in.get_vector<std::uint64_t>();
      }
      for (std::size_t i = 0; i < f.size(); ++i)
        if (f[i] != ~std::uint64_t(0)) final_of[pieces[k].gid[i]] = f[i];
    }
    // One mesh by vertex number: vertices by increasing number.
    std::vector<std::pair<std::uint64_t, std::pair<std::size_t, std::size_t>>> vs;  // number, (piece, entry)
    for (std::size_t k = 0; k < K; ++k)
      for (std::size_t i = 0; i < pieces[k].gid.size(); ++i) vs.push_back({pieces[k].gid[i], {k, i}});
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end(), [](const auto& a, const auto& b) { return a.first == b.first; }), vs.end());
    auto local = [&vs](std::uint64_t g) {
      return Index(std::lower_bound(vs.begin(), vs.end(), g, [](const auto& x, std::uint64_t y) { return x.first < y; }) - vs.begin());
    };
    Mesh_data d;
    std::vector<std::uint8_t> cls, on_cut(vs.size(), 0);
    std::vector<Metric_3> metrics;
    for (const auto& [g, at] : vs) {
      const Piece& p = pieces[at.first];
      d.points.push_back(p.x[at.second]), d.point_refs.push_back(p.ref[at.second]);
      cls.push_back(p.cls[at.second]), metrics.push_back(from9(p.metric[at.second]));
    }
    std::map<std::uint64_t, int> features;
    std::size_t cut_faces = 0;
    for (Piece& p : pieces) {
      for (std::size_t i = 0; i < p.tets.size(); ++i)
        d.tetrahedra.push_back({local(p.tets[i][0]), local(p.tets[i][1]), local(p.tets[i][2]), local(p.tets[i][3])}),
            d.tetrahedron_refs.push_back(p.tet_refs[i]);
      for (std::size_t i = 0; i < p.triangles.size(); ++i) {
        const std::array<Index, 3> t{local(p.triangles[i][0]), local(p.triangles[i][1]), local(p.triangles[i][2])};
        d.triangles.push_back(t), d.triangle_refs.push_back(p.triangle_refs[i]);
        if (p.triangle_refs[i] == part_interface_patch) {
          ++cut_faces;
          for (Index v : t) on_cut[v] = 1;
        }
      }
      for (std::size_t i = 0; i < p.features.size(); ++i)
        features.emplace(edge_key(local(p.features[i][0]), local(p.features[i][1])), p.feature_refs[i]);
      p = Piece();
    }
    write_features(d, features);
    for (Index v = 0; v < vs.size(); ++v)
      if (vs[v].first < V ? std::binary_search(surface.corners.begin(), surface.corners.end(), Index(vs[v].first))
                          : Vertex_class(cls[v]) == Vertex_class::corner)
        d.corners.push_back(v);
    Mesh_part& b = band_part.emplace();
    b.mesh.assign(d);
    std::vector<std::uint64_t> drop;  // classified here but not given: only on the cut or between round 1's cut vertices
    for (const auto& [key, ref] : b.mesh.feature_edges()) {
      const Index x = Index(key >> 32), y = Index(key & 0xffffffffu);
      if (!features.count(key) && !(on_cut[x] && on_cut[y]) && !(vs[x].first < V && vs[y].first < V)) drop.push_back(key);
    }
    for (std::uint64_t key : drop) b.mesh.remove_feature_edge(Index(key >> 32), Index(key & 0xffffffffu));
    for (Index v = 0; v < vs.size(); ++v) {
      if (vs[v].first < V) continue;  // round 1's cut: the band's own classification
      const Vertex_class c = Vertex_class(cls[v]);
      if (!on_cut[v] || int(c) > int(b.mesh.vertex_class(v))) b.mesh.set_vertex_class(v, c);
      if (on_cut[v]) frozen.push_back({d.points[v], vs[v].first});
    }
    std::sort(frozen.begin(), frozen.end());
    b.metrics = std::move(metrics);
    b.cut_faces = cut_faces;
    Round_report& rr = rep.round2;
    rr.round = 2, rr.parts = 1, rr.adapted_tets = d.tetrahedra.size(), rr.cut_faces = cut_faces;
    rr.extract_seconds = parallel_detail::seconds_since(tb);
    const auto ta = std::chrono::steady_clock::now();
    Adapt_report ar;
    adapt(b, ar);
    rr.adapt_seconds = rr.part_seconds_sum = rr.part_seconds_max = parallel_detail::seconds_since(ta);
    rr.counts = ar.total;
  }
  sleeping_barrier(comm);  // the others wait without spinning while rank 0 adapts the band
  rep.band_seconds = parallel_detail::seconds_since(tb);
  rep.memory_mb = gather_peak_memory_mb(comm);

  // The output: the rests streamed to rank 0 in part order, then the band.
  const auto tg = std::chrono::steady_clock::now();
  Gathered_output out;
  if (per_rank) {
    mpi_round2_detail::per_rank_output(comm, r1, rests, offset, rest_total, base, band_part, frozen, final_of, out);
    rep.gather_seconds = parallel_detail::seconds_since(tg);
    rep.round2.seconds = parallel_detail::seconds_since(t0);
    return out;
  }
  if (rank != 0) {
    for (std::size_t q = 0; q < r1.built.size(); ++q) {
      Byte_writer w;
      rest_piece(q).put(w);
      r1.built[q] = Mesh_part();
      send_bytes(w.bytes(), 0, mpi_detail::tag_results, comm);
    }
    return out;
  }
  Mesh_data& o = out.mesh;
  std::unordered_map<std::uint64_t, Index> at;
  std::map<std::uint64_t, int> features;  // by output ids
  std::vector<Vertex_class> cls;
  auto add_vertex = [&](std::uint64_t g, const std::array<double, 3>& x, int ref, Vertex_class c, const Metric_3& m) {
    const auto [it, added] = at.emplace(g, Index(o.points.size()));
    if (added) o.points.push_back(x), o.point_refs.push_back(ref), cls.push_back(c), out.metrics.push_back(m);
    return it->second;
  };
  for (std::size_t k = 0; k < K; ++k) {
    Piece p;
    if (int(k) % ranks == 0) {
      const std::size_t q = std::size_t(std::find(r1.k.begin(), r1.k.end(), int(k)) - r1.k.begin());
      p = rest_piece(q);
      r1.built[q] = Mesh_part();
    } else {
      const std::vector<char> bytes = receive_bytes(int(k) % ranks, mpi_detail::tag_results, comm);
      Byte_reader in(bytes);
      p.get(in);
    }
    for (std::size_t i = 0; i < p.gid.size(); ++i) add_vertex(p.gid[i], p.x[i], p.ref[i], Vertex_class(p.cls[i]), from9(p.metric[i]));
    append_piece(o, p, at, features);
  }
  {  // the adapted band: its frozen vertices are the rests' (by position)
    const Tet_mesh_3& m = band_part->mesh;
    std::vector<Index> to(m.vertex_capacity(), invalid_index);
    std::vector<std::uint8_t> is_frozen(m.vertex_capacity(), 0);
    for (Index v = 0; v < m.vertex_capacity(); ++v) {
      if (!m.is_vertex_alive(v)) continue;
      const auto key = partition_detail::key_of(m.point(v));
      if (const auto n = frozen_at(frozen, key)) {
        const auto found = at.find(*n);
        if (found == at.end()) throw Error("ar3-mpi: round 2: a frozen vertex of the band is in no rest (an internal error)");
        to[v] = found->second, is_frozen[v] = 1;
      } else {
        to[v] = Index(o.points.size());
        o.points.push_back(key), o.point_refs.push_back(m.vertex_ref(v)), cls.push_back(m.vertex_class(v));
        out.metrics.push_back(v < band_part->metrics.size() ? band_part->metrics[v] : Metric_3());
      }
    }
    for (Index t = 0; t < m.tet_capacity(); ++t) {
      if (!m.is_tet_alive(t)) continue;
      const auto& tv = m.tet_vertices(t);
      o.tetrahedra.push_back({to[tv[0]], to[tv[1]], to[tv[2]], to[tv[3]]}), o.tetrahedron_refs.push_back(m.subdomain(t));
      for (int i = 0; i < 4; ++i) {
        const int patch = m.face_patch(t, i);
        const Index n = m.neighbor(t, i);
        if (patch == no_patch || patch == part_interface_patch || (n != invalid_index && n < t)) continue;
        const auto& f = tet_face_vertices[std::size_t(i)];
        o.triangles.push_back({to[tv[f[0]]], to[tv[f[1]]], to[tv[f[2]]]}), o.triangle_refs.push_back(patch);
      }
    }
    for (const auto& [key, ref] : m.feature_edges()) {
      const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
      if (is_frozen[a] && is_frozen[b]) continue;  // the rests have the true ones
      features.emplace(edge_key(to[a], to[b]), ref);
    }
    band_part.reset();
  }
  write_features_and_corners(o, features, cls);
  rep.gather_seconds = parallel_detail::seconds_since(tg);
  rep.round2.seconds = parallel_detail::seconds_since(t0);
  return out;
}

}  // namespace Anisotropic_remeshing_3::mpi

#endif
