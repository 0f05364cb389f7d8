// Anisotropic_remeshing_3 — ar3-mpi's input read by the ranks (doc/parallel.md,
// "Distributed input"). A .meshb is read by offset (io/meshb_sections.h):
// every rank reads the record headers, then rank r reads the contiguous
// share [T·r/P, T·(r+1)/P) of the T tetrahedra, the share of the V vertices
// [V·r/P, V·(r+1)/P), and the vertices its tets use (sorted, read in runs);
// a truncated or corrupt file fails on the rank that finds it, with the file
// and the section in the message. The shares then go to rank 0 in rank
// order, one at a time, which lays them end to end: the Mesh_data is
// read_mesh()'s, entry for entry (test: mpi_test), so the run after it is
// unchanged. Other formats are read whole by rank 0. The shares can stay on
// their ranks (read_input's `keep`): ar3-mpi finds the round-1 RCB from them
// (parallel/mpi_partition.h).
//
// With round 1 built on the ranks (parallel/mpi_round1.h) the shares are
// kept and never assembled (read_input's `assemble` false); otherwise rank 0
// assembles (and then holds) the whole input.
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_MPI_INPUT_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_MPI_INPUT_H

#include <Anisotropic_remeshing_3/io/meshb_sections.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/parallel/mpi_adapt.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3::mpi {

/// What the read did on this rank (every rank's figures gathered on rank 0).
struct Input_read_report {
  bool by_offset = false;            ///< a .meshb read in shares by the ranks
  std::vector<double> tets;          ///< per rank: tets read
  std::vector<double> used_vertices; ///< per rank: vertices its tets use (read by offset)
  std::vector<double> bytes_sent;    ///< per rank: bytes of its share sent to rank 0
  std::vector<double> seconds;       ///< per rank: read time
};

/// This rank's share of a .meshb: tets [first, first + count) and the vertices they use.
struct Meshb_share {
  io::Meshb_range tets;
  io::Meshb_points used;          ///< the vertices of `tets`, by id
  io::Meshb_points vertex_range;  ///< the vertices [V·r/P, V·(r+1)/P) (what rank 0 lays end to end)
  io::Meshb_layout layout;        ///< the file's sections
};

/// Reads rank `rank`'s share of the tets of `f` (of `ranks`) and the vertices they use.
inline Meshb_share read_meshb_share(const io::Meshb_layout& f, int rank, int ranks) {
  const std::uint64_t t = std::uint64_t(f.count(io::medit_code::tetrahedra));
  const std::uint64_t a = t * std::uint64_t(rank) / std::uint64_t(ranks), b = t * std::uint64_t(rank + 1) / std::uint64_t(ranks);
  Meshb_share s;
  s.tets = io::read_meshb_tetrahedra(f, a, b - a);
  std::vector<std::uint64_t> ids;
  ids.reserve(s.tets.vertices.size() * 4);
  for (const auto& tv : s.tets.vertices) ids.insert(ids.end(), tv.begin(), tv.end());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  s.used = io::read_meshb_vertices(f, ids);
  return s;
}

namespace mpi_input_detail {
inline std::vector<double> gather_double(double x, MPI_Comm comm) {
  std::vector<double> all(std::size_t(size_of(comm)), 0.0);
  MPI_Gather(&x, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, comm);
  if (rank_of(comm) != 0) all.clear();
  return all;
}
}  // namespace mpi_input_detail

/// Rank 0 lays the ranks' shares of a .meshb end to end (in rank order, one
/// message at a time): read_mesh()'s Mesh_data, entry for entry, on rank 0
/// (nullopt on the others). Collective. Returns this rank's bytes sent.
inline double assemble_shares(MPI_Comm comm, Meshb_share& share, std::optional<Mesh_data>& mesh) {
  const int rank = rank_of(comm), ranks = size_of(comm);
  const io::Meshb_layout& f = share.layout;
  const std::uint64_t v = std::uint64_t(f.count(io::medit_code::vertices));
  io::Meshb_points& vertex_share = share.vertex_range;
  double sent = 0.0;
  if (rank == 0) {
    mesh.emplace(io::read_meshb_surface(f));
    Mesh_data& m = *mesh;
    m.points.reserve(std::size_t(v)), m.point_refs.reserve(std::size_t(v));
    m.tetrahedra.reserve(std::size_t(f.count(io::medit_code::tetrahedra)));
    m.tetrahedron_refs.reserve(m.tetrahedra.capacity());
    auto append = [&m](const std::vector<std::array<double, 3>>& p, const std::vector<int>& pr,
                       const std::vector<std::array<std::uint64_t, 4>>& t, const std::vector<int>& tr) {
      m.points.insert(m.points.end(), p.begin(), p.end());
      m.point_refs.insert(m.point_refs.end(), pr.begin(), pr.end());
      for (const auto& a : t) m.tetrahedra.push_back({Index(a[0]), Index(a[1]), Index(a[2]), Index(a[3])});
      m.tetrahedron_refs.insert(m.tetrahedron_refs.end(), tr.begin(), tr.end());
    };
    append(vertex_share.points, vertex_share.refs, share.tets.vertices, share.tets.refs);
    vertex_share = io::Meshb_points();
    for (int r = 1; r < ranks; ++r) {  // in rank order, one share at a time
      const std::vector<char> bytes = receive_bytes(r, mpi_detail::tag_input, comm);
      Byte_reader in(bytes);
      const auto p = in.get_vector<std::array<double, 3>>();
      const auto pr = in.get_vector<int>();
      const auto t = in.get_vector<std::array<std::uint64_t, 4>>();
      const auto tr = in.get_vector<int>();
      append(p, pr, t, tr);
    }
    if (v > std::uint64_t(invalid_index))
      throw Error(f.path + ": " + std::to_string(v) + " vertices: rank 0's whole mesh needs fewer than 2^32 (32-bit indices)");
  } else {
    Byte_writer w;
    w.put_vector(vertex_share.points);
    w.put_vector(vertex_share.refs);
    w.put_vector(share.tets.vertices);
    w.put_vector(share.tets.refs);
    sent = double(w.bytes().size());
    vertex_share = io::Meshb_points();
    send_bytes(w.bytes(), 0, mpi_detail::tag_input, comm);
  }
  return sent;
}

/// The input on rank 0 (nullopt on the others): a .meshb read by the ranks
/// by offset (file comment), any other format by rank 0 (io::read_mesh).
/// Called on every rank. `report` is filled on rank 0.
/// With `keep`, a .meshb's share of this rank is left there (empty for other
/// formats); with `assemble` false as well, rank 0 does not lay the shares
/// end to end (nullopt on every rank; assemble_shares() may do it later).
inline std::optional<Mesh_data> read_input(MPI_Comm comm, const std::string& path, Input_read_report& report,
                                           Meshb_share* keep = nullptr, bool assemble = true) {
  const int rank = rank_of(comm), ranks = size_of(comm);
  const auto start = std::chrono::steady_clock::now();
  std::optional<Mesh_data> mesh;
  if (io::detail::lower_extension(path) != ".meshb") {
    if (rank == 0) mesh = io::read_mesh(path);
    report.seconds = mpi_input_detail::gather_double(parallel_detail::seconds_since(start), comm);
    return mesh;
  }
  report.by_offset = true;
  const io::Meshb_layout f = io::read_meshb_layout(path);
  Meshb_share share = read_meshb_share(f, rank, ranks);
  share.layout = f;
  const std::uint64_t v = std::uint64_t(f.count(io::medit_code::vertices));
  const std::uint64_t va = v * std::uint64_t(rank) / std::uint64_t(ranks), vb = v * std::uint64_t(rank + 1) / std::uint64_t(ranks);
  share.vertex_range = io::read_meshb_vertex_range(f, va, vb - va);
  const double tets_read = double(share.tets.vertices.size()), used = double(share.used.ids.size());
  const double sent = assemble || !keep ? assemble_shares(comm, share, mesh) : 0.0;
  report.seconds = mpi_input_detail::gather_double(parallel_detail::seconds_since(start), comm);
  report.tets = mpi_input_detail::gather_double(tets_read, comm);
  report.used_vertices = mpi_input_detail::gather_double(used, comm);
  report.bytes_sent = mpi_input_detail::gather_double(sent, comm);
  if (keep) *keep = std::move(share);
  return mesh;
}

}  // namespace Anisotropic_remeshing_3::mpi

#endif
