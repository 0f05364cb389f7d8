// Anisotropic_remeshing_3 — the partitioned driver on MPI ranks (doc/parallel.md,
// "Distributed (MPI)"). Needs MPI (<mpi.h>); the serial library never includes it.
//
// The parts are those of the threads driver (parallel/partitioned_adapt.h):
// the same first parts (slabs; RCB for K > 2), refined cuts, bands and round
// 3, from the mesh only. Rank 0
// holds the mesh, cuts it, and sends each part (a Mesh_part: its own
// Tet_mesh_3, cut faces as the frozen patch part_interface_patch, vertex
// metrics and fields) to a rank; each rank adapts its parts with the serial
// engine and sends them back; rank 0 merges them, and the next round's cuts
// (bands around the old cut) put the old interfaces inside parts, which
// migrate to the ranks again. The part of order i goes to rank i mod P
// (order: largest predicted first, as the threads), so the mesh does not
// depend on P.
//
//   Mpi_part_runner runner(MPI_COMM_WORLD, adapt_one);  // rank 0: adapt_partitioned(..., runner.runner())
//   serve_parts(MPI_COMM_WORLD, adapt_one);             // ranks > 0: until rank 0 calls runner.stop()
//
// This is the path where rank 0 holds the whole mesh (it merges every
// round); round 1 built on the ranks that hold its tets, and with one cycle
// round 2 from the parts kept there, are parallel/mpi_round1.h and
// parallel/mpi_round2.h (doc/parallel.md, "Round 1 and round 2 on the ranks").
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_MPI_ADAPT_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_MPI_ADAPT_H

#include <Anisotropic_remeshing_3/parallel/partitioned_adapt.h>

#include <mpi.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace Anisotropic_remeshing_3::mpi {

/// Bytes of plain records, written in order and read back in the same order.
class Byte_writer {
 public:
  template <class T>
  void put(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    const char* p = reinterpret_cast<const char*>(&x);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(std::uint64_t(v.size()));
    const char* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  /// Pairs (not trivially copyable: std::pair's assignment) member by member.
  template <class A, class B>
  void put_vector(const std::vector<std::pair<A, B>>& v) {
    put(std::uint64_t(v.size()));
    for (const auto& [a, b] : v) put(a), put(b);
  }
  void put_string(const std::string& s) { put_vector(std::vector<char>(s.begin(), s.end())); }
  std::vector<char>& bytes() { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Byte_reader {
 public:
  explicit Byte_reader(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T x;
    std::memcpy(&x, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return x;
  }
  template <class A, class B>
  std::vector<std::pair<A, B>> get_pairs() {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / (sizeof(A) + sizeof(B))) need(std::numeric_limits<std::size_t>::max());
    std::vector<std::pair<A, B>> v;
    v.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      const A a = get<A>();
      const B b = get<B>();
      v.push_back({a, b});
    }
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / std::max<std::size_t>(sizeof(T), 1)) need(std::numeric_limits<std::size_t>::max());
    std::vector<T> v(n);
    need(n * sizeof(T));
    if (n) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  std::string get_string() {
    const std::vector<char> c = get_vector<char>();
    return std::string(c.begin(), c.end());
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  void need(std::size_t n) const {
    if (n > bytes_.size() - at_)
      throw Error("ar3-mpi: a message ends early (" + std::to_string(bytes_.size()) + " bytes, read at " +
                  std::to_string(at_) + "): an internal error");
  }
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

/// Mesh_data records (a piece of the output, or the tables of a part) to and from bytes.
inline void put_mesh_data(Byte_writer& w, const Mesh_data& d) {
  w.put_vector(d.points);
  w.put_vector(d.point_refs);
  w.put_vector(d.tetrahedra);
  w.put_vector(d.tetrahedron_refs);
  w.put_vector(d.triangles);
  w.put_vector(d.triangle_refs);
  w.put_vector(d.edges);
  w.put_vector(d.edge_refs);
  w.put_vector(d.ridges);
  w.put_vector(d.corners);
}
inline Mesh_data get_mesh_data(Byte_reader& r) {
  Mesh_data d;
  d.points = r.get_vector<std::array<double, 3>>();
  d.point_refs = r.get_vector<int>();
  d.tetrahedra = r.get_vector<std::array<Index, 4>>();
  d.tetrahedron_refs = r.get_vector<int>();
  d.triangles = r.get_vector<std::array<Index, 3>>();
  d.triangle_refs = r.get_vector<int>();
  d.edges = r.get_vector<std::array<Index, 2>>();
  d.edge_refs = r.get_vector<int>();
  d.ridges = r.get_vector<Index>();
  d.corners = r.get_vector<Index>();
  return d;
}

/// A Tet_mesh_3 as records: its tables (to_mesh_data), then the exact vertex
/// classes and feature edges it has (extract_part sets some by hand), so the
/// mesh read back is the same mesh. `old_to_new` gets the map of to_mesh_data.
inline void put_mesh(Byte_writer& w, const Tet_mesh_3& m, std::vector<Index>& old_to_new) {
  const Mesh_data d = m.to_mesh_data(&old_to_new);
  put_mesh_data(w, d);
  std::vector<std::uint8_t> classes(d.points.size(), 0);
  for (Index v = 0; v < old_to_new.size(); ++v)
    if (old_to_new[v] != invalid_index) classes[old_to_new[v]] = std::uint8_t(m.vertex_class(v));
  w.put_vector(classes);
  std::vector<std::pair<std::uint64_t, int>> features;
  for (const auto& [key, ref] : m.feature_edges()) {
    const Index a = Index(key >> 32), b = Index(key & 0xffffffffu);
    if (a < old_to_new.size() && b < old_to_new.size() && old_to_new[a] != invalid_index && old_to_new[b] != invalid_index)
      features.push_back({edge_key(old_to_new[a], old_to_new[b]), ref});
  }
  std::sort(features.begin(), features.end());
  w.put_vector(features);
}

inline void get_mesh(Byte_reader& r, Tet_mesh_3& m) {
  const Mesh_data d = get_mesh_data(r);
  const std::vector<std::uint8_t> classes = r.get_vector<std::uint8_t>();
  const std::vector<std::pair<std::uint64_t, int>> features = r.get_pairs<std::uint64_t, int>();
  m.assign(d);
  std::vector<std::uint64_t> drop;
  for (const auto& [key, ref] : m.feature_edges())
    if (!std::binary_search(features.begin(), features.end(), std::pair<std::uint64_t, int>(key, ref),
                            [](const auto& x, const auto& y) { return x.first < y.first; }))
      drop.push_back(key);
  for (std::uint64_t key : drop) m.remove_feature_edge(Index(key >> 32), Index(key & 0xffffffffu));
  for (const auto& [key, ref] : features) m.add_feature_edge(Index(key >> 32), Index(key & 0xffffffffu), ref);
  for (Index v = 0; v < classes.size(); ++v) m.set_vertex_class(v, Vertex_class(classes[v]));
}

/// A part as records: its mesh (compacted), per-vertex metrics and fields in
/// the same order, its cut points and the real patch faces on its cut.
inline void put_part(Byte_writer& w, const Mesh_part& p) {
  std::vector<Index> map;
  put_mesh(w, p.mesh, map);
  Index n = 0;
  for (Index x : map) n += x != invalid_index;
  std::vector<double> metrics(std::size_t(n) * 9, 0.0);
  for (Index v = 0; v < map.size(); ++v)
    if (map[v] != invalid_index) {
      const Matrix_3 a = v < p.metrics.size() ? p.metrics[v].matrix() : Metric_3().matrix();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) metrics[std::size_t(map[v]) * 9 + std::size_t(3 * i + j)] = a(i, j);
    }
  w.put_vector(metrics);
  w.put(std::uint64_t(p.fields.size()));
  for (const Vertex_field& f : p.fields) {
    std::vector<double> values(std::size_t(n) * std::size_t(f.components), 0.0);
    for (Index v = 0; v < map.size(); ++v)
      if (map[v] != invalid_index && std::size_t(v + 1) * f.components <= f.values.size())
        std::copy_n(f.values.begin() + std::size_t(v) * f.components, f.components,
                    values.begin() + std::size_t(map[v]) * f.components);
    w.put(f.components);
    w.put_vector(values);
  }
  w.put_vector(p.cut_points);
  w.put_vector(p.cut_patch_faces);
  w.put(std::uint64_t(p.cut_faces));
  w.put(std::uint8_t(p.adapt));
}

inline void get_part(Byte_reader& r, Mesh_part& p) {
  get_mesh(r, p.mesh);
  const std::vector<double> metrics = r.get_vector<double>();
  p.metrics.assign(metrics.size() / 9, Metric_3());
  for (std::size_t v = 0; v < p.metrics.size(); ++v) {
    Matrix_3 a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) a(i, j) = metrics[v * 9 + std::size_t(3 * i + j)];
    p.metrics[v] = Metric_3::from_matrix(a);
  }
  p.fields.resize(r.get<std::uint64_t>());
  for (Vertex_field& f : p.fields) {
    f.components = r.get<int>();
    f.values = r.get_vector<double>();
  }
  p.cut_points = r.get_pairs<std::array<double, 3>, Index>();
  p.cut_patch_faces = r.get_pairs<Face_key, int>();
  p.cut_faces = r.get<std::uint64_t>();
  p.adapt = r.get<std::uint8_t>() != 0;
  p.source_vertex.clear();  // meaningful at extraction only
}

/// Waits for a message from `from` with `tag` without spinning: a blocked
/// MPI_Recv polls at full speed in OpenMPI, which takes the core from the
/// ranks that work when ranks outnumber cores (--oversubscribe). Polls every
/// 0.5 ms instead.
inline void wait_for_message(int from, int tag, MPI_Comm comm) {
  for (int flag = 0;;) {
    MPI_Iprobe(from, tag, comm, &flag, MPI_STATUS_IGNORE);
    if (flag) return;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

/// MPI_Barrier without spinning (MPI_Ibarrier tested every 0.5 ms), for the
/// ranks that wait while others adapt (as wait_for_message).
inline void sleeping_barrier(MPI_Comm comm) {
  MPI_Request request;
  MPI_Ibarrier(comm, &request);
  for (int flag = 0;;) {
    MPI_Test(&request, &flag, MPI_STATUS_IGNORE);
    if (flag) return;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

/// Point to point: the size, then the bytes in pieces of at most 1 GiB (MPI counts are int).
inline void send_bytes(const std::vector<char>& bytes, int to, int tag, MPI_Comm comm) {
  const std::uint64_t n = bytes.size();
  MPI_Send(&n, 1, MPI_UINT64_T, to, tag, comm);
  for (std::uint64_t at = 0; at < n;) {
    const int piece = int(std::min<std::uint64_t>(n - at, std::uint64_t(1) << 30));
    MPI_Send(bytes.data() + at, piece, MPI_BYTE, to, tag, comm);
    at += std::uint64_t(piece);
  }
}

inline std::vector<char> receive_bytes(int from, int tag, MPI_Comm comm) {
  std::uint64_t n = 0;
  wait_for_message(from, tag, comm);
  MPI_Recv(&n, 1, MPI_UINT64_T, from, tag, comm, MPI_STATUS_IGNORE);
  std::vector<char> bytes(n);
  for (std::uint64_t at = 0; at < n;) {
    const int piece = int(std::min<std::uint64_t>(n - at, std::uint64_t(1) << 30));
    MPI_Recv(bytes.data() + at, piece, MPI_BYTE, from, tag, comm, MPI_STATUS_IGNORE);
    at += std::uint64_t(piece);
  }
  return bytes;
}

/// From `root` to every rank (the size first).
inline void broadcast_bytes(std::vector<char>& bytes, int root, MPI_Comm comm) {
  std::uint64_t n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, comm);
  bytes.resize(n);
  for (std::uint64_t at = 0; at < n;) {
    const int piece = int(std::min<std::uint64_t>(n - at, std::uint64_t(1) << 30));
    MPI_Bcast(bytes.data() + at, piece, MPI_BYTE, root, comm);
    at += std::uint64_t(piece);
  }
}

inline int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}
inline int size_of(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

/// This process's peak resident memory (getrusage, MB).
inline double peak_memory_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // kB on Linux
}

/// Every rank's peak memory, on rank 0 (the others get an empty vector).
inline std::vector<double> gather_peak_memory_mb(MPI_Comm comm) {
  const double mine = peak_memory_mb();
  std::vector<double> all(rank_of(comm) == 0 ? std::size_t(size_of(comm)) : 0);
  MPI_Gather(&mine, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, comm);
  return all;
}

/// Adapts one part on this rank (the same function on every rank).
using Part_adapter = std::function<void(Mesh_part&, Adapt_report&)>;

/// One round's traffic, seen from rank 0.
struct Migration_report {
  int parts = 0, parts_sent = 0;       ///< parts adapted; parts sent to other ranks
  std::uint64_t bytes_out = 0;         ///< to the other ranks (their parts)
  std::uint64_t bytes_back = 0;        ///< back from them (the adapted parts)
  double pack_send_seconds = 0.0;      ///< serialising and sending (rank 0, before it adapts its own)
  double local_adapt_seconds = 0.0;    ///< rank 0's own parts
  double wait_receive_seconds = 0.0;   ///< waiting for and reading the adapted parts
  std::vector<double> rank_adapt_seconds;  ///< adapt() time per rank (sum of its parts)
};

namespace mpi_detail {
inline constexpr int tag_command = 1901, tag_parts = 1902, tag_results = 1903, tag_input = 1904,
                     tag_exchange = 1905;  // and 1906
inline constexpr std::int32_t command_stop = 0, command_parts = 1;
}  // namespace mpi_detail

/// Rank 0's side: a Part_runner for adapt_partitioned() that adapts the part
/// of order i on rank i mod P (rank 0 included), and stop() for the others.
class Mpi_part_runner {
 public:
  Mpi_part_runner(MPI_Comm comm, Part_adapter adapt) : comm_(comm), adapt_(std::move(adapt)) {}

  Part_runner runner() {
    return [this](std::vector<Mesh_part>& parts, const std::vector<std::size_t>& order,
                  std::vector<Adapt_report>& reports, std::vector<double>& seconds) {
      run(parts, order, reports, seconds);
    };
  }

  void run(std::vector<Mesh_part>& parts, const std::vector<std::size_t>& order, std::vector<Adapt_report>& reports,
           std::vector<double>& seconds) {
    using namespace mpi_detail;
    const int size = size_of(comm_);
    Migration_report mr;
    mr.parts = int(order.size());
    mr.rank_adapt_seconds.assign(std::size_t(size), 0.0);
    std::vector<std::vector<std::size_t>> of_rank(static_cast<std::size_t>(size));
    for (std::size_t i = 0; i < order.size(); ++i) of_rank[i % std::size_t(size)].push_back(order[i]);
    auto t = std::chrono::steady_clock::now();
    for (int r = 1; r < size; ++r) {
      std::int32_t command = command_parts;
      MPI_Send(&command, 1, MPI_INT32_T, r, tag_command, comm_);
      Byte_writer w;
      w.put(std::uint64_t(of_rank[std::size_t(r)].size()));
      for (std::size_t k : of_rank[std::size_t(r)]) {
        put_part(w, parts[k]);
        parts[k] = Mesh_part();  // it lives on rank r now
        ++mr.parts_sent;
      }
      mr.bytes_out += w.bytes().size();
      send_bytes(w.bytes(), r, tag_parts, comm_);
    }
    mr.pack_send_seconds = parallel_detail::seconds_since(t);
    t = std::chrono::steady_clock::now();
    for (std::size_t k : of_rank[0]) {
      const auto s = std::chrono::steady_clock::now();
      adapt_(parts[k], reports[k]);
      seconds[k] = parallel_detail::seconds_since(s);
      mr.rank_adapt_seconds[0] += seconds[k];
    }
    mr.local_adapt_seconds = parallel_detail::seconds_since(t);
    t = std::chrono::steady_clock::now();
    for (int r = 1; r < size; ++r) {
      const std::vector<char> bytes = receive_bytes(r, tag_results, comm_);
      mr.bytes_back += bytes.size();
      Byte_reader in(bytes);
      for (std::size_t k : of_rank[std::size_t(r)]) {
        get_part(in, parts[k]);
        reports[k].total = in.get<Operation_counts>();
        reports[k].stopped = in.get_string();
        seconds[k] = in.get<double>();
        mr.rank_adapt_seconds[std::size_t(r)] += seconds[k];
      }
    }
    mr.wait_receive_seconds = parallel_detail::seconds_since(t);
    rounds_.push_back(std::move(mr));
  }

  /// Tells the other ranks there is no more work (call once, on rank 0).
  void stop() {
    if (stopped_) return;
    stopped_ = true;
    for (int r = 1; r < size_of(comm_); ++r) {
      std::int32_t command = mpi_detail::command_stop;
      MPI_Send(&command, 1, MPI_INT32_T, r, mpi_detail::tag_command, comm_);
    }
  }

  /// Records a round that ran on the ranks without this runner (the distributed round 1).
  void add_round(Migration_report r) { rounds_.push_back(std::move(r)); }

  /// One entry per round that ran on the ranks, in order (every cycle).
  const std::vector<Migration_report>& rounds() const { return rounds_; }

 private:
  MPI_Comm comm_;
  Part_adapter adapt_;
  std::vector<Migration_report> rounds_;
  bool stopped_ = false;
};

/// The other ranks' side: adapts the parts rank 0 sends until it says stop.
inline void serve_parts(MPI_Comm comm, const Part_adapter& adapt) {
  using namespace mpi_detail;
  for (;;) {
    std::int32_t command = command_stop;
    wait_for_message(0, tag_command, comm);
    MPI_Recv(&command, 1, MPI_INT32_T, 0, tag_command, comm, MPI_STATUS_IGNORE);
    if (command == command_stop) return;
    std::vector<Mesh_part> parts;
    {
      const std::vector<char> bytes = receive_bytes(0, tag_parts, comm);
      Byte_reader in(bytes);
      parts.resize(in.get<std::uint64_t>());
      for (Mesh_part& p : parts) get_part(in, p);
    }
    Byte_writer w;
    for (Mesh_part& p : parts) {
      Adapt_report r;
      const auto s = std::chrono::steady_clock::now();
      adapt(p, r);
      const double seconds = parallel_detail::seconds_since(s);
      put_part(w, p);
      p = Mesh_part();
      w.put(r.total);
      w.put_string(r.stopped);
      w.put(seconds);
    }
    send_bytes(w.bytes(), 0, tag_results, comm);
  }
}

/// The boundary triangles of `mesh` with only their own points: what every
/// rank needs to build the input's curved surface (Reference_surface_3).
inline Mesh_data boundary_surface(const Mesh_data& mesh) {
  Mesh_data s;
  std::vector<Index> id(mesh.points.size(), invalid_index);
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    std::array<Index, 3> t;
    for (int c = 0; c < 3; ++c) {
      Index& x = id[mesh.triangles[k][c]];
      if (x == invalid_index) x = Index(s.points.size()), s.points.push_back(mesh.points[mesh.triangles[k][c]]);
      t[c] = x;
    }
    s.triangles.push_back(t);
    s.triangle_refs.push_back(k < mesh.triangle_refs.size() ? mesh.triangle_refs[k] : 0);
  }
  s.point_refs.assign(s.points.size(), 0);
  return s;
}


/// combined_verdict() over the ranks of `comm` (collective): `mine` is this
/// rank's verdict (empty: its piece is valid). The lowest failing rank and the
/// failure count by MPI_Allreduce, then that rank's text broadcast; every
/// rank returns the same message (empty when all pieces are valid).
inline std::string allreduce_verdict(MPI_Comm comm, const std::string& mine) {
  const int rank = rank_of(comm), ranks = size_of(comm);
  std::array<int, 2> v{mine.empty() ? ranks : rank, mine.empty() ? 0 : 1};
  MPI_Allreduce(MPI_IN_PLACE, &v[0], 1, MPI_INT, MPI_MIN, comm);
  MPI_Allreduce(MPI_IN_PLACE, &v[1], 1, MPI_INT, MPI_SUM, comm);
  if (v[0] == ranks) return {};
  std::vector<char> text;
  if (rank == v[0]) text.assign(mine.begin(), mine.end());
  broadcast_bytes(text, v[0], comm);
  return verdict_message(v[0], ranks, v[1], std::string(text.begin(), text.end()));
}

/// One rank's piece of the output: its tets (the faces it shares with another
/// rank as triangles of ref part_interface_patch) and, per vertex, its
/// 1-based number in the gathered mesh (64-bit).
struct Rank_piece {
  Mesh_data mesh;
  std::vector<std::uint64_t> global_vertex;
};

/// The gathered mesh `mesh` (compact: its vertex ids are the gathered file's)
/// cut into `ranks` slabs of equal tet counts (slab_partition), one piece per rank.
inline std::vector<Rank_piece> rank_pieces(const Tet_mesh_3& mesh, std::span<const Metric_3> metrics, int ranks) {
  const std::vector<double> ones(mesh.tet_capacity(), 1.0);
  const std::vector<int> part_of_tet = slab_partition(mesh, ones, ranks);
  const std::vector<std::vector<Index>> tets = tets_of_parts(mesh, part_of_tet, ranks);
  std::vector<Rank_piece> pieces(std::size_t(std::max(ranks, 0)));
  for (int r = 0; r < ranks; ++r) {
    if (tets[std::size_t(r)].empty()) continue;
    const Mesh_part part = extract_part(mesh, part_of_tet, r, tets[std::size_t(r)], metrics);
    std::vector<Index> map;
    pieces[std::size_t(r)].mesh = part.mesh.to_mesh_data(&map);
    pieces[std::size_t(r)].global_vertex.assign(pieces[std::size_t(r)].mesh.points.size(), 0);
    for (Index v = 0; v < map.size(); ++v)
      if (map[v] != invalid_index) pieces[std::size_t(r)].global_vertex[map[v]] = std::uint64_t(part.source_vertex[v]) + 1;
  }
  return pieces;
}

/// The text of a piece's global vertex numbers (doc/parallel.md, "--per-rank").
inline std::string global_numbers_text(const Rank_piece& piece, int rank, int ranks, std::uint64_t global_vertices) {
  std::string s = "ar3-mpi global vertex numbers 1\nrank " + std::to_string(rank) + " of " + std::to_string(ranks) +
                  "\nglobal_vertices " + std::to_string(global_vertices) + "\nvertices " +
                  std::to_string(piece.global_vertex.size()) + "\n";
  for (std::uint64_t g : piece.global_vertex) s += std::to_string(g) + "\n";
  return s;
}

}  // namespace Anisotropic_remeshing_3::mpi

#endif
