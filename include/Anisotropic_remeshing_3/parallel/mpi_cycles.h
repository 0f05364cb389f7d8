// Anisotropic_remeshing_3 — several cycles on the ranks (doc/parallel.md,
// "Several cycles on the ranks"): the next cycle's round 1 starts from the
// pieces the ranks hold after round 2 (round2_on_ranks with per_rank, no
// gather), as cycle 1's starts from the shares of a .meshb read by offset.
//
//   - each rank's piece becomes a Meshb_share: its tets numbered by an
//     exclusive scan of the ranks' tet counts (64-bit: MPI_Exscan), their
//     vertices by the pieces' global numbers (64-bit, 0-based: the numbers
//     of the gathered file), with coordinates and refs;
//   - the surface records (the pieces' boundary triangles, not their
//     interface faces; their feature edges as ridges with their refs; their
//     corners), by global number, go to rank 0, which sorts them and
//     broadcasts them, as it broadcasts the input's surface in cycle 1
//     (every rank holds the surface, no rank the volume mesh);
//   - then round1_on_ranks: the distributed RCB of that mesh, the tets moved
//     to the rank of their part.
// No rank assembles the whole mesh between cycles. The tet numbers (the RCB's
// tie-break and the parts' tet order) follow the pieces, which follow the
// rank count, so the mesh is not P's by construction; measured (mpi_test):
// the same tets and triangles on 2 and 3 ranks, in another file order.
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_MPI_CYCLES_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_MPI_CYCLES_H

#include <Anisotropic_remeshing_3/parallel/mpi_round2.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3::mpi {

/// The next cycle's input from this rank's piece `piece` (1-based global
/// vertex numbers) of a mesh of `global_vertices` vertices: `share` (its tets
/// with 0-based global numbers, tet ids by an exclusive scan) and `surface`
/// (every rank's, from rank 0). `what` names the mesh in messages. Collective.
inline void next_cycle_input(MPI_Comm comm, const Rank_piece& piece, std::uint64_t global_vertices,
                             const std::string& what, Meshb_share& share, Input_surface& surface) {
  const int rank = rank_of(comm), ranks = size_of(comm);
  const Mesh_data& m = piece.mesh;
  if (global_vertices >= std::uint64_t(std::numeric_limits<Index>::max()))
    throw Error(what + ": vertex numbers need fewer than 2^32 (32-bit indices)");
  std::uint64_t tets = m.tetrahedra.size(), first = 0, total = 0;
  MPI_Exscan(&tets, &first, 1, MPI_UINT64_T, MPI_SUM, comm);
  if (rank == 0) first = 0;  // MPI_Exscan leaves rank 0's undefined
  MPI_Allreduce(&tets, &total, 1, MPI_UINT64_T, MPI_SUM, comm);
  auto g = [&piece](Index v) { return piece.global_vertex.at(v) - 1; };
  share = Meshb_share();
  share.layout.path = what;
  io::Meshb_section sv, st;
  sv.code = io::medit_code::vertices, sv.name = "Vertices", sv.count = std::int64_t(global_vertices);
  st.code = io::medit_code::tetrahedra, st.name = "Tetrahedra", st.count = std::int64_t(total);
  share.layout.sections = {sv, st};
  share.tets.first = first;
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& tv = m.tetrahedra[t];
    share.tets.vertices.push_back({g(tv[0]), g(tv[1]), g(tv[2]), g(tv[3])});
    share.tets.refs.push_back(t < m.tetrahedron_refs.size() ? m.tetrahedron_refs[t] : 0);
  }
  std::vector<std::pair<std::uint64_t, Index>> by_number;
  for (Index v = 0; v < m.points.size(); ++v) by_number.push_back({g(v), v});
  std::sort(by_number.begin(), by_number.end());
  for (const auto& [n, v] : by_number) {
    share.used.ids.push_back(n), share.used.points.push_back(m.points[v]);
    share.used.refs.push_back(v < m.point_refs.size() ? m.point_refs[v] : 0);
  }
  share.vertex_range = share.used;  // the box of the mesh (distributed_resolution_parts)

  // The surface records by global number, to rank 0, then to every rank.
  Input_surface mine;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const int ref = i < m.triangle_refs.size() ? m.triangle_refs[i] : 0;
    if (ref == part_interface_patch) continue;
    const auto& t = m.triangles[i];
    mine.triangles.push_back({face_key(Index(g(t[0])), Index(g(t[1])), Index(g(t[2]))), ref});
  }
  for (std::size_t e = 0; e < m.edges.size(); ++e)
    mine.edges.push_back({edge_key(Index(g(m.edges[e][0])), Index(g(m.edges[e][1]))), e < m.edge_refs.size() ? m.edge_refs[e] : 0});
  for (Index e : m.ridges) mine.ridges.push_back(edge_key(Index(g(m.edges[e][0])), Index(g(m.edges[e][1]))));
  for (Index v : m.corners) mine.corners.push_back(Index(g(v)));
  for (Index v : m.required_vertices) mine.corners.push_back(Index(g(v)));
  if (rank != 0) {
    Byte_writer w;
    w.put_vector(mine.triangles), w.put_vector(mine.edges), w.put_vector(mine.ridges), w.put_vector(mine.corners);
    send_bytes(w.bytes(), 0, mpi_detail::tag_results, comm);
    surface = Input_surface();
  } else {
    surface = std::move(mine);
    for (int r = 1; r < ranks; ++r) {
      const std::vector<char> bytes = receive_bytes(r, mpi_detail::tag_results, comm);
      Byte_reader in(bytes);
      auto append = [](auto& to, auto&& from) { to.insert(to.end(), from.begin(), from.end()); };
      append(surface.triangles, in.get_pairs<Face_key, int>());
      append(surface.edges, in.get_pairs<std::uint64_t, int>());
      append(surface.ridges, in.get_vector<std::uint64_t>());
      append(surface.corners, in.get_vector<Index>());
    }
    auto sort_unique = [](auto& v) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    };
    sort_unique(surface.triangles), sort_unique(surface.edges), sort_unique(surface.ridges), sort_unique(surface.corners);
  }
  broadcast_input_surface(surface, comm);
}

}  // namespace Anisotropic_remeshing_3::mpi

#endif
