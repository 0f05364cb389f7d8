// Anisotropic_remeshing_3 — round 1 of the partitioned driver built on the
// ranks that hold its tets (doc/parallel.md, "Distributed round 1"): no rank
// holds the whole input mesh.
//
//   each rank: its share of a .meshb (parallel/mpi_input.h), read by offset
//   -> the round-1 RCB found together (distributed_rcb), the tets sent to the
//      rank of their part (part k on rank k mod P, exchange_tets)
//   -> the faces seen once in a part matched across the ranks (each face to
//      the rank its vertex ids hash to): a face another part also has is a
//      cut face (the frozen patch part_interface_patch), any other is an
//      input boundary face, which must be an input triangle (its ref)
//   -> each part built as extract_part() would number it (vertices by
//      increasing global id, tets in increasing global id, triangles face by
//      face in that order), with the input's ridges, edges and corners on
//      it; its classes are its own (a vertex off the cut has all its tets in
//      the part, so its class is the input's; the cut's vertices are frozen)
//   -> adapted on its rank (the same Part_adapter as every other round),
//      kept there for round 2 (parallel/mpi_round2.h).
//
// Not the threads driver's round 1: no refined cut (refine_cut splits the
// cut's edges on the whole mesh; here the cut is the input's), so the mesh
// differs from `ar3 adapt --parts K`'s. It does not depend on P for a given K
// (test: mpi_test).
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_MPI_ROUND1_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_MPI_ROUND1_H

#include <Anisotropic_remeshing_3/parallel/mpi_input.h>
#include <Anisotropic_remeshing_3/parallel/mpi_partition.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace Anisotropic_remeshing_3::mpi {

/// The input's surface records by global (0-based, file) vertex ids, on every rank.
struct Input_surface {
  std::vector<std::pair<Face_key, int>> triangles;   ///< (sorted ids, ref), sorted
  std::vector<std::pair<std::uint64_t, int>> edges;  ///< (edge_key, ref) of Edges, sorted
  std::vector<std::uint64_t> ridges;                 ///< edge keys of Ridges, sorted
  std::vector<Index> corners;                        ///< Corners and RequiredVertices, sorted
};

/// The surface records of `s` (read_meshb_surface's Mesh_data) by key.
inline Input_surface input_surface(const Mesh_data& s) {
  Input_surface out;
  for (std::size_t i = 0; i < s.triangles.size(); ++i)
    out.triangles.push_back({face_key(s.triangles[i][0], s.triangles[i][1], s.triangles[i][2]),
                             i < s.triangle_refs.size() ? s.triangle_refs[i] : 0});
  std::sort(out.triangles.begin(), out.triangles.end());
  for (std::size_t i = 0; i < s.edges.size(); ++i)
    out.edges.push_back({edge_key(s.edges[i][0], s.edges[i][1]), i < s.edge_refs.size() ? s.edge_refs[i] : 0});
  std::sort(out.edges.begin(), out.edges.end());
  for (Index e : s.ridges) out.ridges.push_back(edge_key(s.edges[e][0], s.edges[e][1]));
  std::sort(out.ridges.begin(), out.ridges.end());
  out.corners = s.corners;
  out.corners.insert(out.corners.end(), s.required_vertices.begin(), s.required_vertices.end());
  std::sort(out.corners.begin(), out.corners.end());
  out.corners.erase(std::unique(out.corners.begin(), out.corners.end()), out.corners.end());
  return out;
}

/// From rank 0 to every rank.
inline void broadcast_input_surface(Input_surface& s, MPI_Comm comm) {
  std::vector<char> bytes;
  if (rank_of(comm) == 0) {
    Byte_writer w;
    w.put_vector(s.triangles), w.put_vector(s.edges), w.put_vector(s.ridges), w.put_vector(s.corners);
    bytes = std::move(w.bytes());
  }
  broadcast_bytes(bytes, 0, comm);
  Byte_reader in(bytes);
  s.triangles = in.get_pairs<Face_key, int>();
  s.edges = in.get_pairs<std::uint64_t, int>();
  s.ridges = in.get_vector<std::uint64_t>();
  s.corners = in.get_vector<Index>();
}

/// boundary_surface() of the input without the input: the triangles of
/// `surface` (global ids) with their vertices read from the file by offset,
/// numbered in the same order (first use).
inline Mesh_data boundary_surface_by_offset(const io::Meshb_layout& f, const Mesh_data& surface) {
  std::vector<std::uint64_t> ids;
  for (const auto& t : surface.triangles) ids.insert(ids.end(), t.begin(), t.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const io::Meshb_points pts = io::read_meshb_vertices(f, ids);
  Mesh_data s;
  std::unordered_map<Index, Index> id;
  for (std::size_t k = 0; k < surface.triangles.size(); ++k) {
    std::array<Index, 3> t;
    for (int c = 0; c < 3; ++c) {
      const Index g = surface.triangles[k][c];
      auto [it, added] = id.emplace(g, Index(s.points.size()));
      if (added) {
        const std::size_t at = std::size_t(std::lower_bound(pts.ids.begin(), pts.ids.end(), std::uint64_t(g)) - pts.ids.begin());
        s.points.push_back(pts.points[at]);
      }
      t[c] = it->second;
    }
    s.triangles.push_back(t);
    s.triangle_refs.push_back(k < surface.triangle_refs.size() ? surface.triangle_refs[k] : 0);
  }
  s.point_refs.assign(s.points.size(), 0);
  return s;
}

/// resolution_parts() of the input from the ranks' shares (the box of the
/// vertices, the volume and tet count summed over the ranks). Collective.
inline int distributed_resolution_parts(MPI_Comm comm, const Meshb_share& share, double thickness) {
  if (!(thickness > 0.0)) return std::numeric_limits<int>::max();
  std::array<double, 6> box{1e300, 1e300, 1e300, 1e300, 1e300, 1e300};  // lo, -hi
  for (const auto& p : share.vertex_range.points)
    for (int k = 0; k < 3; ++k) box[k] = std::min(box[k], p[k]), box[3 + k] = std::min(box[3 + k], -p[k]);
  MPI_Allreduce(MPI_IN_PLACE, box.data(), 6, MPI_DOUBLE, MPI_MIN, comm);
  const io::Meshb_points& u = share.used;
  std::array<double, 2> vt{0.0, double(share.tets.vertices.size())};
  for (const auto& tv : share.tets.vertices) {
    std::array<Vector_3, 4> x;
    for (int k = 0; k < 4; ++k) {
      const auto& p = u.points[std::size_t(std::lower_bound(u.ids.begin(), u.ids.end(), tv[k]) - u.ids.begin())];
      x[k] = Vector_3(p[0], p[1], p[2]);
    }
    vt[0] += std::abs((x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0]))) / 6.0;
  }
  MPI_Allreduce(MPI_IN_PLACE, vt.data(), 2, MPI_DOUBLE, MPI_SUM, comm);
  if (!(vt[1] > 0.0 && vt[0] > 0.0)) return 1;
  const double h = std::cbrt(6.0 * vt[0] / vt[1]);
  double n = 1.0;
  for (int k = 0; k < 3; ++k) n *= std::max(1.0, std::floor((-box[3 + k] - box[k]) / (thickness * h)));
  return int(std::min(n, 1e9));
}

namespace mpi_round1_detail {

/// Every rank sends out[r] to rank r and gets in[r] from it. Collective.
inline std::vector<std::vector<char>> all_to_all(MPI_Comm comm, std::vector<Byte_writer>& out) {
  const int ranks = size_of(comm);
  std::vector<int> send_counts(static_cast<std::size_t>(ranks)), receive_counts(static_cast<std::size_t>(ranks)), sd(static_cast<std::size_t>(ranks)),
      rd(static_cast<std::size_t>(ranks));
  std::vector<char> send;
  for (int r = 0; r < ranks; ++r) {
    const auto& b = out[std::size_t(r)].bytes();
    if (send.size() + b.size() > std::size_t(std::numeric_limits<int>::max()))
      throw Error("ar3-mpi: more than 2 GiB to exchange in one step (distributed round 1)");
    sd[std::size_t(r)] = int(send.size()), send_counts[std::size_t(r)] = int(b.size());
    send.insert(send.end(), b.begin(), b.end());
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, comm);
  std::size_t total = 0;
  for (int r = 0; r < ranks; ++r) rd[std::size_t(r)] = int(total), total += std::size_t(receive_counts[std::size_t(r)]);
  std::vector<char> receive(total);
  MPI_Alltoallv(send.data(), send_counts.data(), sd.data(), MPI_BYTE, receive.data(), receive_counts.data(), rd.data(),
                MPI_BYTE, comm);
  std::vector<std::vector<char>> in(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r)
    in[std::size_t(r)].assign(receive.begin() + rd[std::size_t(r)],
                              receive.begin() + rd[std::size_t(r)] + receive_counts[std::size_t(r)]);
  return in;
}

using Global_face = std::array<std::uint64_t, 3>;

inline int owner_of(const Global_face& f, int ranks) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint64_t x : f) h = (h ^ x) * 1099511628211ull;
  return int(h % std::uint64_t(ranks));
}

/// For each (face, part) of `once` (faces seen once in their part on this
/// rank): the other part holding the face, or -1 (an input boundary face).
/// Collective; a face held by more than two parts is an error.
inline std::vector<int> other_part(MPI_Comm comm, const std::vector<std::pair<Global_face, int>>& once) {
  const int ranks = size_of(comm);
  std::vector<Byte_writer> out(static_cast<std::size_t>(ranks));
  std::vector<std::vector<std::size_t>> sent(static_cast<std::size_t>(ranks));
  for (std::size_t i = 0; i < once.size(); ++i) sent[std::size_t(owner_of(once[i].first, ranks))].push_back(i);
  for (int r = 0; r < ranks; ++r) {
    std::vector<std::array<std::uint64_t, 4>> items;
    for (std::size_t i : sent[std::size_t(r)])
      items.push_back({once[i].first[0], once[i].first[1], once[i].first[2], std::uint64_t(once[i].second)});
    out[std::size_t(r)].put_vector(items);
  }
  const std::vector<std::vector<char>> in = all_to_all(comm, out);
  // As owner: every face sent here, from every rank.
  struct Item {
    Global_face f;
    int part, from;
    std::size_t at;
  };
  std::vector<Item> all;
  std::vector<std::size_t> received(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    Byte_reader br(in[std::size_t(r)]);
    const auto items = br.get_vector<std::array<std::uint64_t, 4>>();
    received[std::size_t(r)] = items.size();
    for (std::size_t j = 0; j < items.size(); ++j) all.push_back({{items[j][0], items[j][1], items[j][2]}, int(items[j][3]), r, j});
  }
  std::sort(all.begin(), all.end(), [](const Item& a, const Item& b) { return a.f < b.f || (a.f == b.f && a.part < b.part); });
  std::vector<std::vector<int>> answer(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) answer[std::size_t(r)].assign(received[std::size_t(r)], -1);
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].f == all[i].f) ++j;
    if (j - i > 2)
      throw Error("ar3-mpi: a face (vertices " + std::to_string(all[i].f[0] + 1) + ", " + std::to_string(all[i].f[1] + 1) +
                  ", " + std::to_string(all[i].f[2] + 1) + ") is in " + std::to_string(j - i) + " tets of the input");
    if (j - i == 2) {
      answer[std::size_t(all[i].from)][all[i].at] = all[i + 1].part;
      answer[std::size_t(all[i + 1].from)][all[i + 1].at] = all[i].part;
    }
    i = j;
  }
  std::vector<Byte_writer> back(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) back[std::size_t(r)].put_vector(answer[std::size_t(r)]);
  const std::vector<std::vector<char>> replies = all_to_all(comm, back);
  std::vector<int> result(once.size(), -1);
  for (int r = 0; r < ranks; ++r) {
    Byte_reader br(replies[std::size_t(r)]);
    const auto a = br.get_vector<int>();
    for (std::size_t j = 0; j < a.size() && j < sent[std::size_t(r)].size(); ++j) result[sent[std::size_t(r)][j]] = a[j];
  }
  return result;
}

}  // namespace mpi_round1_detail

/// What the distributed round 1 did, per rank (gathered on rank 0).
struct Distributed_round1_report {
  int parts = 0;
  double input_vertices = 0.0, input_tets = 0.0;
  std::vector<double> tets_held;       ///< per rank: input tets of its parts
  std::vector<double> vertices_held;   ///< per rank: vertices of its parts (before adapting)
  std::vector<double> tets_moved;      ///< per rank: tets it sent to another rank
  std::vector<double> cut_faces;       ///< per rank: cut faces of its parts
  std::vector<double> build_seconds;   ///< per rank: RCB, exchange, face matching and the parts' construction
  std::vector<double> memory_mb;       ///< per rank: the running peak after adapting its parts (before round 2)
  std::vector<double> tets_out;        ///< per rank: tets of its adapted parts
};

/// This rank's round-1 parts, adapted (round1_on_ranks()).
struct Round1_parts {
  int parts = 0;                               ///< K
  std::vector<int> k;                          ///< the parts held here (k mod P == rank), increasing
  std::vector<Mesh_part> built;                ///< adapted; cut_points hold the input's vertex ids
  std::vector<std::vector<int>> cut_refs;      ///< per part: the input ref of each cut point
  std::vector<Adapt_report> reports;
  std::vector<double> seconds;                 ///< adapt() per part
  std::vector<double> rank_adapt;              ///< rank 0: adapt() seconds per rank
  double exchange_seconds = 0.0;
  std::chrono::steady_clock::time_point start;
};

/// Round 1's parts built and adapted on the ranks that hold their tets
/// (file comment): `parts` RCB parts of the input whose shares the ranks
/// hold, `bounded` the bounded analytic metric. Collective.
template <class Bounded>
Round1_parts round1_on_ranks(MPI_Comm comm, const Meshb_share& share, const Input_surface& surface, const Bounded& bounded,
                             int parts, const Part_adapter& adapt, Distributed_round1_report& rep) {
  using namespace mpi_round1_detail;
  const int rank = rank_of(comm), ranks = size_of(comm);
  const auto t0 = std::chrono::steady_clock::now();
  // Centroids and predicted weights (rcb_partition's and predicted_tets'
  // formulas, term by term), then the RCB and the tets to their ranks.
  const io::Meshb_points& u = share.used;
  if (!u.ids.empty() && u.ids.back() >= std::uint64_t(invalid_index))
    throw Error(share.layout.path + ": vertex ids need fewer than 2^32 (32-bit indices)");
  std::vector<double> root_det(u.ids.size());
  for (std::size_t i = 0; i < u.ids.size(); ++i) {
    const Vector_3 x(u.points[i][0], u.points[i][1], u.points[i][2]);
    root_det[i] = std::sqrt(std::max(0.0, metric_at_vertex(bounded, Index(u.ids[i]), x).determinant()));
  }
  Distributed_tets dt;
  Rank_tets mine;
  for (std::size_t t = 0; t < share.tets.vertices.size(); ++t) {
    std::array<std::size_t, 4> at;
    std::array<Vector_3, 4> x;
    std::array<double, 12> xyz;
    std::array<int, 4> refs;
    for (int k = 0; k < 4; ++k) {
      at[k] = std::size_t(std::lower_bound(u.ids.begin(), u.ids.end(), share.tets.vertices[t][k]) - u.ids.begin());
      x[k] = Vector_3(u.points[at[k]][0], u.points[at[k]][1], u.points[at[k]][2]);
      for (int c = 0; c < 3; ++c) xyz[3 * k + c] = u.points[at[k]][c];
      refs[k] = u.refs[at[k]];
    }
    Vector_3 c = Vector_3::Zero();
    for (int k = 0; k < 4; ++k) c += 0.25 * x[k];
    const double vol = std::abs((x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0]))) / 6.0;
    double sd = 0.0;
    for (int k = 0; k < 4; ++k) sd += root_det[at[k]];
    dt.id.push_back(share.tets.first + t), dt.centroid.push_back(c), dt.weight.push_back(vol * 0.25 * sd / 0.11785113019775792);
    mine.id.push_back(share.tets.first + t), mine.vertices.push_back(share.tets.vertices[t]);
    mine.refs.push_back(share.tets.refs[t]), mine.points.push_back(xyz), mine.point_refs.push_back(refs);
  }
  mine.part = distributed_rcb(comm, dt, parts);
  double moved = 0.0;
  for (int k : mine.part) moved += k % ranks != rank;
  const auto te = std::chrono::steady_clock::now();
  const Rank_tets held = exchange_tets(comm, mine);
  mine = Rank_tets(), dt = Distributed_tets();
  const double exchange_seconds = parallel_detail::seconds_since(te);

  // The faces of each part: seen twice inside it, or once (a cut face or the input's boundary).
  struct Face {
    Global_face f;
    int part;
    std::uint32_t slot;  // 4 × held tet + face
  };
  std::vector<Face> faces;
  faces.reserve(4 * held.id.size());
  for (std::size_t i = 0; i < held.id.size(); ++i)
    for (int j = 0; j < 4; ++j) {
      const auto& fv = tet_face_vertices[std::size_t(j)];
      Global_face f{held.vertices[i][fv[0]], held.vertices[i][fv[1]], held.vertices[i][fv[2]]};
      std::sort(f.begin(), f.end());
      faces.push_back({f, held.part[i], std::uint32_t(4 * i + std::size_t(j))});
    }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.part < b.part || (a.part == b.part && (a.f < b.f || (a.f == b.f && a.slot < b.slot)));
  });
  enum : int { inside_first = -3, inside_second = -4 };
  std::vector<int> status(4 * held.id.size(), inside_first);  // the other part, -1 (boundary) or inside_*
  std::vector<std::pair<Global_face, int>> once;
  std::vector<std::uint32_t> once_slot;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].part == faces[i].part && faces[j].f == faces[i].f) ++j;
    if (j - i == 1) {
      once.push_back({faces[i].f, faces[i].part}), once_slot.push_back(faces[i].slot);
    } else {
      status[faces[i].slot] = inside_first;
      for (std::size_t k = i + 1; k < j; ++k) status[faces[k].slot] = inside_second;
    }
    i = j;
  }
  faces = {};
  {
    const std::vector<int> other = other_part(comm, once);
    for (std::size_t i = 0; i < once.size(); ++i) status[once_slot[i]] = other[i];
  }
  auto triangle_ref = [&surface](const Global_face& f) -> std::optional<int> {
    const Face_key k{Index(f[0]), Index(f[1]), Index(f[2])};
    const auto it = std::lower_bound(surface.triangles.begin(), surface.triangles.end(), k,
                                     [](const auto& x, const Face_key& y) { return x.first < y; });
    if (it == surface.triangles.end() || it->first != k) return std::nullopt;
    return it->second;
  };

  // Build this rank's parts (k mod P == rank), in increasing k.
  std::vector<int> mine_parts;
  for (int k = rank; k < parts; k += ranks) mine_parts.push_back(k);
  std::vector<Mesh_part> built(mine_parts.size());
  std::vector<std::vector<int>> cut_refs(mine_parts.size());  // the input ref of each cut point
  double vertices_held = 0.0, cut_faces = 0.0;
  for (std::size_t q = 0; q < mine_parts.size(); ++q) {
    const int k = mine_parts[q];
    Mesh_part& part = built[q];
    std::vector<std::size_t> tets;
    for (std::size_t i = 0; i < held.id.size(); ++i)
      if (held.part[i] == k) tets.push_back(i);
    std::vector<std::uint64_t> g;
    for (std::size_t i : tets) g.insert(g.end(), held.vertices[i].begin(), held.vertices[i].end());
    std::sort(g.begin(), g.end());
    g.erase(std::unique(g.begin(), g.end()), g.end());
    auto local = [&g](std::uint64_t v) { return Index(std::lower_bound(g.begin(), g.end(), v) - g.begin()); };
    Mesh_data d;
    d.points.resize(g.size()), d.point_refs.resize(g.size());
    std::vector<std::uint8_t> on_cut(g.size(), 0);
    for (std::size_t i : tets) {
      std::array<Index, 4> tv;
      for (int c = 0; c < 4; ++c) {
        tv[c] = local(held.vertices[i][c]);
        d.points[tv[c]] = {held.points[i][3 * c], held.points[i][3 * c + 1], held.points[i][3 * c + 2]};
        d.point_refs[tv[c]] = held.point_refs[i][c];
      }
      d.tetrahedra.push_back(tv), d.tetrahedron_refs.push_back(held.refs[i]);
      for (int j = 0; j < 4; ++j) {
        const int s = status[4 * i + std::size_t(j)];
        if (s == inside_second) continue;
        const auto& fv = tet_face_vertices[std::size_t(j)];
        const std::array<std::uint64_t, 3> gv{held.vertices[i][fv[0]], held.vertices[i][fv[1]], held.vertices[i][fv[2]]};
        Global_face f = gv;
        std::sort(f.begin(), f.end());
        const std::optional<int> patch = triangle_ref(f);
        const std::array<Index, 3> tri{tv[fv[0]], tv[fv[1]], tv[fv[2]]};
        if (s >= 0) {  // shared with part s: the cut
          d.triangles.push_back(tri), d.triangle_refs.push_back(part_interface_patch);
          for (Index v : tri) on_cut[v] = 1;
          ++part.cut_faces;
          if (patch && k < s) part.cut_patch_faces.push_back({face_key(Index(gv[0]), Index(gv[1]), Index(gv[2])), *patch});
        } else if (patch) {
          if (*patch == part_interface_patch)
            throw Error("partition: patch id " + std::to_string(part_interface_patch) +
                        " is reserved for part interfaces; renumber this boundary patch");
          d.triangles.push_back(tri), d.triangle_refs.push_back(*patch);
        } else if (s == -1) {
          throw Error(share.layout.path + ": the boundary face (vertices " + std::to_string(f[0] + 1) + ", " +
                      std::to_string(f[1] + 1) + ", " + std::to_string(f[2] + 1) +
                      ") has no triangle: the distributed round 1 needs every boundary face given as a Triangle");
        }
      }
    }
    // The input's edges on the part's triangles (refs; Ridges as ridges), its corners.
    std::vector<std::uint64_t> on_triangles;
    for (const auto& tri : d.triangles)
      for (int e = 0; e < 3; ++e) on_triangles.push_back(edge_key(Index(g[tri[e]]), Index(g[tri[(e + 1) % 3]])));
    std::sort(on_triangles.begin(), on_triangles.end());
    on_triangles.erase(std::unique(on_triangles.begin(), on_triangles.end()), on_triangles.end());
    for (std::uint64_t key : on_triangles) {
      const auto it = std::lower_bound(surface.edges.begin(), surface.edges.end(), key,
                                       [](const auto& x, std::uint64_t y) { return x.first < y; });
      const bool ridge = std::binary_search(surface.ridges.begin(), surface.ridges.end(), key);
      const bool edge = it != surface.edges.end() && it->first == key;
      if (!edge && !ridge) continue;
      if (ridge) d.ridges.push_back(Index(d.edges.size()));
      d.edges.push_back({local(key >> 32), local(key & 0xffffffffu)});
      d.edge_refs.push_back(edge ? it->second : 0);
    }
    for (Index v = 0; v < g.size(); ++v)
      if (std::binary_search(surface.corners.begin(), surface.corners.end(), Index(g[v]))) d.corners.push_back(v);
    part.mesh.assign(d);
    part.source_vertex.assign(g.begin(), g.end());
    for (Index v = 0; v < g.size(); ++v)
      if (on_cut[v]) part.cut_points.push_back({d.points[v], Index(g[v])});
    std::sort(part.cut_points.begin(), part.cut_points.end());
    for (const auto& cp : part.cut_points) cut_refs[q].push_back(d.point_refs[local(cp.second)]);
    part.metrics.resize(g.size());
    for (Index v = 0; v < g.size(); ++v)
      part.metrics[v] = metric_at_vertex(bounded, Index(g[v]), Vector_3(d.points[v][0], d.points[v][1], d.points[v][2]));
    vertices_held += double(g.size()), cut_faces += double(part.cut_faces);
  }
  const double tets_held = double(held.id.size());
  const double build_seconds = parallel_detail::seconds_since(t0);

  // Adapt them here.
  std::vector<Adapt_report> reports(built.size());
  std::vector<double> seconds(built.size());
  double adapt_seconds = 0.0, tets_out = 0.0;
  for (std::size_t q = 0; q < built.size(); ++q) {
    const auto s = std::chrono::steady_clock::now();
    adapt(built[q], reports[q]);
    seconds[q] = parallel_detail::seconds_since(s);
    adapt_seconds += seconds[q];
    tets_out += double(built[q].mesh.number_of_tets());
  }
  sleeping_barrier(comm);  // the ranks that finish first wait without spinning
  rep.memory_mb = gather_peak_memory_mb(comm);
  rep.tets_held = mpi_input_detail::gather_double(tets_held, comm);
  rep.vertices_held = mpi_input_detail::gather_double(vertices_held, comm);
  rep.tets_moved = mpi_input_detail::gather_double(moved, comm);
  rep.cut_faces = mpi_input_detail::gather_double(cut_faces, comm);
  rep.build_seconds = mpi_input_detail::gather_double(build_seconds, comm);
  rep.tets_out = mpi_input_detail::gather_double(tets_out, comm);
  const std::vector<double> rank_adapt = mpi_input_detail::gather_double(adapt_seconds, comm);
  rep.parts = parts;
  Round1_parts out;
  out.parts = parts, out.k = std::move(mine_parts), out.built = std::move(built), out.cut_refs = std::move(cut_refs);
  out.reports = std::move(reports), out.seconds = std::move(seconds), out.rank_adapt = rank_adapt;
  out.exchange_seconds = exchange_seconds, out.start = t0;
  return out;
}

}  // namespace Anisotropic_remeshing_3::mpi

#endif
