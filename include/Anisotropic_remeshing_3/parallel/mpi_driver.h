// Anisotropic_remeshing_3 — the whole `ar3-mpi adapt` run on every rank:
// read (a .meshb by the ranks by offset and laid end to end on rank 0, any
// other format by rank 0: parallel/mpi_input.h; with --parts K >= 3 and an
// analytic metric, the round-1 RCB found from the ranks' shares and checked
// against rank 0's: parallel/mpi_partition.h), the input's boundary to every rank (the curved surface the
// boundary vertices slide on), cycles of adapt_partitioned() with the parts
// on the ranks (parallel/mpi_adapt.h), the exact validity check, and the
// output (one gathered file written by rank 0, or one file per rank with the
// global vertex numbers). Any rank that throws prints its error and calls
// MPI_Abort: the whole run stops, and no output file is left half written
// (the writers write a temporary file and rename it).
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_MPI_DRIVER_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_MPI_DRIVER_H

#include <Anisotropic_remeshing_3/geometry/reference_surface_3.h>
#include <Anisotropic_remeshing_3/io/read_write.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/any_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/background_metric_field.h>
#include <Anisotropic_remeshing_3/metric_fields/vertex_metric_field.h>
#include <Anisotropic_remeshing_3/parallel/mpi_adapt.h>
#include <Anisotropic_remeshing_3/parallel/mpi_input.h>
#include <Anisotropic_remeshing_3/parallel/mpi_partition.h>
#include <Anisotropic_remeshing_3/plot.h>
#include <Anisotropic_remeshing_3/progress.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/text_format.h>
#include <Anisotropic_remeshing_3/validity.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3::mpi {

struct Mpi_adapt_options {
  std::string input, output, json;
  std::string ugawg_case;     ///< --ugawg
  std::string metric_path;    ///< --metric SOL
  double metric_scale = 1.0;  ///< --metric-scale: the --ugawg metric times this (as ar3 adapt)
  double hmin = 0.0, hmax = std::numeric_limits<double>::infinity(), hgrad = 0.0;
  int cycles = 1;
  int parts = 0;              ///< 0: the threads driver's count, from the mesh and metric
  bool per_rank = false;
  bool keep_boundary = false;  ///< --nosurf
  bool quiet = false;
  int fail_rank = -1;         ///< a test of the error path: this rank throws on its first part
};

namespace mpi_driver_detail {

/// x in %.9g (null when not finite), for the progress lines.
inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.9g", x);
  return b;
}

inline std::string piece_path(const std::string& out, int rank, const std::string& extension) {
  const std::string ext = io::detail::lower_extension(out);
  const std::string stem = out.substr(0, out.size() - ext.size());
  return stem + "." + std::to_string(rank) + (extension.empty() ? ext : extension);
}

}  // namespace mpi_driver_detail

namespace mpi_driver_detail {
// The faces seen once in their part (tets by vertex ids, the part of each):
// the parts' boundaries, input boundary and cut faces alike.
inline std::size_t part_boundary_faces(const std::vector<std::array<std::uint64_t, 4>>& tets, const std::vector<int>& part) {
  std::vector<std::array<std::uint64_t, 4>> faces;
  faces.reserve(4 * tets.size());
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::uint64_t, 4> f{0, 0, 0, std::uint64_t(part[t])};
      for (int k = 0, j = 0; k < 4; ++k)
        if (k != skip) f[std::size_t(j++)] = tets[t][std::size_t(k)];
      std::sort(f.begin(), f.begin() + 3);
      faces.push_back(f);
    }
  std::sort(faces.begin(), faces.end());
  std::size_t once = 0;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j] == faces[i]) ++j;
    once += j - i == 1;
    i = j;
  }
  return once;
}
}  // namespace mpi_driver_detail

/// Runs on every rank of `comm`; returns the exit status (0).
inline int run_mpi_adapt(MPI_Comm comm, const Mpi_adapt_options& o) {
  using namespace mpi_driver_detail;
  const int rank = rank_of(comm), ranks = size_of(comm);
  const auto start = std::chrono::steady_clock::now();
  if (o.ugawg_case.empty() == o.metric_path.empty() && !(o.ugawg_case.empty() && std::isfinite(o.hmax)))
    throw Error("give one of --ugawg CASE, --metric SOL or --hmax H");
  Adapt_parameters p;
  p.threads = 1;  // one thread per rank
  p.parts = o.parts;
  p.hmin = o.hmin, p.hmax = o.hmax, p.hgrad = o.hgrad;
  p.keep_boundary = o.keep_boundary;
  p.max_vertex_ratio = 4.0;  // the growth guard at 4 x the predicted size, as ar3 adapt

  // The ranks read a .meshb by offset, rank 0 any other format
  // (parallel/mpi_input.h); rank 0 has the input; every rank gets its boundary.
  Input_read_report read_report;
  Meshb_share share;
  std::optional<Mesh_data> input = read_input(comm, o.input, read_report, &share);
  std::vector<char> surface_bytes;
  double read_seconds = 0.0;
  if (rank == 0) {
    throw_if_invalid(*input, o.input);
    Byte_writer w;
    put_mesh_data(w, boundary_surface(*input));
    surface_bytes = std::move(w.bytes());
    read_seconds = parallel_detail::seconds_since(start);
  }
  broadcast_bytes(surface_bytes, 0, comm);
  std::optional<Reference_surface_3> surface;
  std::optional<Boundary_projector> projector;
  {
    Byte_reader in(surface_bytes);
    const Mesh_data s = get_mesh_data(in);
    if (!s.triangles.empty() && !p.keep_boundary) {
      surface.emplace(s, o.input, Reference_surface_3::Interpolation::curved);
      projector.emplace(*surface);
      p.initial_surface = &*projector;
    }
  }
  surface_bytes = {};
  const std::vector<double> memory_read = gather_peak_memory_mb(comm);  // after the read (a running peak)

  // The field new points take in a part: the analytic metric (bounded) where
  // there is one and no gradation; else the part's own vertex metrics.
  Any_metric_field_3 analytic(Analytic_metric_field([](const Vector_3&) { return Metric_3(); }));
  if (!o.ugawg_case.empty()) {
    const ugawg::Function f = ugawg::by_name(o.ugawg_case);
    const double s = o.metric_scale;
    analytic = Any_metric_field_3(Analytic_metric_field([f, s](const Vector_3& x) { return s == 1.0 ? f(x) : f(x).scaled(s); }));
  }
  const bool vertex_interpolation = p.hgrad > 1.0 || !o.metric_path.empty();

  // The round-1 RCB found from the shares the ranks read (parallel/mpi_partition.h),
  // the tets sent to the ranks of their parts, checked against rank 0's
  // rcb_partition below. Not used by the rounds yet (doc/parallel.md).
  const bool rcb_on_shares = read_report.by_offset && o.parts >= 3 && !vertex_interpolation;
  std::vector<std::pair<std::uint64_t, int>> rcb_parts;  // rank 0: (tet, part) of every rank
  std::vector<double> rcb_held;                         // rank 0: tets held per rank after the exchange
  double rcb_part_faces = 0.0, rcb_part_faces_serial = 0.0;  // rank 0: the parts' boundary faces, both ways
  double rcb_seconds = 0.0;
  if (rcb_on_shares) {
    const auto t0 = std::chrono::steady_clock::now();
    const Bounded_metric_field bounded{Metric_field_ref(analytic), p.hmin, p.hmax, p.max_anisotropy};
    const io::Meshb_points& u = share.used;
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
      for (int k = 0; k < 4; ++k) {
        at[k] = std::size_t(std::lower_bound(u.ids.begin(), u.ids.end(), share.tets.vertices[t][k]) - u.ids.begin());
        x[k] = Vector_3(u.points[at[k]][0], u.points[at[k]][1], u.points[at[k]][2]);
        for (int c = 0; c < 3; ++c) xyz[3 * k + c] = u.points[at[k]][c];
      }
      // As rcb_partition's centroid and predicted_tets' weight, term by term.
      Vector_3 c = Vector_3::Zero();
      for (int k = 0; k < 4; ++k) c += 0.25 * x[k];
      const double vol = std::abs((x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0]))) / 6.0;
      double sd = 0.0;
      for (int k = 0; k < 4; ++k) sd += root_det[at[k]];
      dt.id.push_back(share.tets.first + t), dt.centroid.push_back(c), dt.weight.push_back(vol * 0.25 * sd / 0.11785113019775792);
      mine.id.push_back(share.tets.first + t), mine.vertices.push_back(share.tets.vertices[t]);
      mine.refs.push_back(share.tets.refs[t]), mine.points.push_back(xyz);
    }
    mine.part = distributed_rcb(comm, dt, o.parts);
    const Rank_tets held = exchange_tets(comm, mine);
    rcb_seconds = parallel_detail::seconds_since(t0);
    rcb_held = mpi_input_detail::gather_double(double(held.id.size()), comm);
    // Each part's boundary faces (the input's boundary and its cut) from the
    // held tets alone: the faces seen once in the part, summed over the ranks.
    double part_faces = double(part_boundary_faces(held.vertices, held.part));
    MPI_Reduce(rank == 0 ? MPI_IN_PLACE : &part_faces, &part_faces, 1, MPI_DOUBLE, MPI_SUM, 0, comm);
    rcb_part_faces = part_faces;
    // (tet, part) of every rank's held tets to rank 0, for the check.
    Byte_writer w;
    std::vector<std::pair<std::uint64_t, int>> pairs;
    for (std::size_t i = 0; i < held.id.size(); ++i) pairs.push_back({held.id[i], held.part[i]});
    w.put_vector(pairs);
    if (rank == 0) {
      rcb_parts = pairs;
      for (int r = 1; r < ranks; ++r) {
        const std::vector<char> bytes = receive_bytes(r, mpi_detail::tag_input, comm);
        Byte_reader in(bytes);
        const auto more = in.get_pairs<std::uint64_t, int>();
        rcb_parts.insert(rcb_parts.end(), more.begin(), more.end());
      }
    } else {
      send_bytes(w.bytes(), 0, mpi_detail::tag_input, comm);
    }
  }
  share = Meshb_share();
  const Adapt_parameters pp = part_parameters(p);
  int parts_done = 0;
  const Part_adapter adapt_one = [&](Mesh_part& part, Adapt_report& r) {
    if (rank == o.fail_rank && parts_done == 0)
      throw Error("a failure asked for by the test hook AR3_MPI_FAIL_RANK=" + std::to_string(o.fail_rank) +
                  " while adapting a part of " + std::to_string(part.mesh.number_of_tets()) + " tets");
    ++parts_done;
    if (vertex_interpolation) {
      parallel_detail::adapt_part_with(part, Vertex_metric_field(), pp, r);
    } else {
      const Any_metric_field_3 copy = analytic;  // its own state, as the threads driver's copy per part
      parallel_detail::adapt_part_with(part, Bounded_metric_field<Any_metric_field_3>(copy, p.hmin, p.hmax, p.max_anisotropy),
                                       pp, r);
    }
  };

  if (rank != 0) {
    serve_parts(comm, adapt_one);
  }
  std::optional<Tet_mesh_3> mesh;
  std::vector<Metric_3> metrics;
  std::vector<Adapt_report> reports;
  std::vector<std::size_t> first_migration;  // per cycle: its first entry in runner.rounds()
  Mpi_part_runner runner(comm, adapt_one);
  double adapt_seconds = 0.0;
  bool rcb_same = false;
  std::size_t rcb_differing = 0;
  if (rank == 0) {
    mesh.emplace(*input);
    std::optional<Any_metric_field_3> field;
    int cycles = o.cycles;
    if (!o.metric_path.empty()) {
      const Solution_data sol = io::read_solution(o.metric_path);
      io::check_solution_size(sol, input->points.size(), o.metric_path);
      field.emplace(Background_metric_field(*input, Vertex_metric_field::from_solution(sol, o.metric_path).metrics()));
      cycles = 1;  // a discrete metric is known on the input only
    } else {
      field.emplace(analytic);
    }
    if (!o.quiet) {
      std::cout << "ar3-mpi: adapting " << o.input << " (" << input->points.size() << " vertices, "
                << input->tetrahedra.size() << " tetrahedra) on " << ranks << " ranks, " << cycles << " cycle(s)\n"
                << pass_line_header(cycles > 1) << std::endl;
    }
    if (rcb_on_shares) {  // the serial RCB of the same cycle-1 weights
      const std::vector<double> w = parallel_detail::predicted_tets(*mesh, whole_mesh_vertex_metrics(*mesh, *field, p));
      const std::vector<int> serial = rcb_partition(*mesh, w, o.parts);
      rcb_same = rcb_parts.size() == serial.size();
      for (const auto& [t, k] : rcb_parts)
        if (t >= serial.size() || serial[std::size_t(t)] != k) ++rcb_differing, rcb_same = false;
      std::vector<std::array<std::uint64_t, 4>> tv;  // the same count on rank 0's mesh with the serial parts
      for (const auto& t : input->tetrahedra) tv.push_back({t[0], t[1], t[2], t[3]});
      rcb_part_faces_serial = double(part_boundary_faces(tv, serial));
    }
    input.reset();  // the mesh is in `mesh` now
    const auto ta = std::chrono::steady_clock::now();
    for (int c = 1; c <= cycles; ++c) {
      Adapt_parameters pc = p;
      if (!o.quiet) pc.on_pass = [&](const Pass_report& r) { std::cout << pass_line(r, cycles > 1 ? c : 0) << std::endl; };
      pc.keep_metrics = c == cycles;
      first_migration.push_back(runner.rounds().size());
      Adapt_result cycle = adapt_partitioned(*mesh, *field, pc, Partition_parameters{}, runner.runner());
      if (c == cycles) metrics = std::move(cycle.metrics);
      reports.push_back(std::move(cycle));
    }
    adapt_seconds = parallel_detail::seconds_since(ta);
    runner.stop();
    // The vertex numbers of the gathered file: compact (Morton order).
    const std::vector<Index> map = mesh->compact();
    std::vector<Metric_3> m(mesh->vertex_capacity());
    for (Index v = 0; v < map.size() && v < metrics.size(); ++v)
      if (map[v] != invalid_index) m[map[v]] = metrics[v];
    metrics = std::move(m);
  }

  const std::vector<double> memory_adapt = gather_peak_memory_mb(comm);  // after the cycles

  // Output.
  const auto tw = std::chrono::steady_clock::now();
  Mesh_statistics stats;
  std::size_t global_vertices = 0;
  if (rank == 0) {
    const Mesh_data result = mesh->to_mesh_data();
    throw_if_invalid(result, "adapted mesh (an internal error: please report it; nothing was written)");
    stats = compute_statistics(result, metrics);
    global_vertices = result.points.size();
    if (!o.per_rank) io::write_mesh(o.output, result);
  }
  if (o.per_rank) {
    Rank_piece mine;
    if (rank == 0) {
      std::vector<Rank_piece> pieces = rank_pieces(*mesh, metrics, ranks);
      for (int r = 1; r < ranks; ++r) {
        Byte_writer w;
        put_mesh_data(w, pieces[std::size_t(r)].mesh);
        w.put_vector(pieces[std::size_t(r)].global_vertex);
        w.put(std::uint64_t(global_vertices));
        pieces[std::size_t(r)] = Rank_piece();
        send_bytes(w.bytes(), r, mpi_detail::tag_results, comm);
      }
      mine = std::move(pieces[0]);
    } else {
      const std::vector<char> bytes = receive_bytes(0, mpi_detail::tag_results, comm);
      Byte_reader in(bytes);
      mine.mesh = get_mesh_data(in);
      mine.global_vertex = in.get_vector<std::uint64_t>();
      global_vertices = in.get<std::uint64_t>();
    }
    io::write_mesh(piece_path(o.output, rank, ""), mine.mesh);
    write_text_file(piece_path(o.output, rank, ".gid"), global_numbers_text(mine, rank, ranks, global_vertices));
  }
  const double write_seconds = parallel_detail::seconds_since(tw);
  const std::vector<double> memory = gather_peak_memory_mb(comm);
  MPI_Barrier(comm);
  if (rank != 0) return 0;

  const double wall = parallel_detail::seconds_since(start);
  if (!o.quiet) {
    for (std::size_t c = 0; c < reports.size(); ++c)
      for (std::size_t i = 0; i < reports[c].rounds.size(); ++i) {
        const Round_report& x = reports[c].rounds[i];
        std::cout << "cycle " << c + 1 << " round " << x.round << ": " << x.parts << " parts (" << x.adapted_tets
                  << " tets, " << x.cut_faces << " cut faces): " << x.seconds << " s (extract " << x.extract_seconds
                  << ", adapt on the ranks " << x.adapt_seconds << ", merge " << x.merge_seconds << ")";
        const std::size_t k = first_migration[c] + i;
        if (k < runner.rounds().size()) {
          const Migration_report& mr = runner.rounds()[k];
          std::cout << "; migration " << mr.parts_sent << " parts, " << (mr.bytes_out + mr.bytes_back) / 1e6
                    << " MB, pack+send " << mr.pack_send_seconds << " s";
        }
        std::cout << "\n";
      }
    std::cout << "ar3-mpi: " << stats.tets << " tets, " << stats.vertices << " vertices, unit edges "
              << 100.0 * stats.unit_share << " %, quality min " << stats.quality_min << " mean " << stats.quality_mean
              << ", volume " << json_number(stats.volume) << "; " << wall << " s; peak memory per rank (MB)";
    for (double x : memory) std::cout << " " << json_number(x);
    std::cout << "\nwrote " << (o.per_rank ? piece_path(o.output, 0, "") + " ... (" + std::to_string(ranks) + " files + .gid)" : o.output)
              << std::endl;
  }
  if (!o.json.empty()) {
    using Json = nlohmann::ordered_json;
    Json j = Json::object();
    j["program"] = "ar3-mpi";
    j["ranks"] = ranks;
    j["parts_option"] = o.parts;
    j["input"] = o.input;
    j["output"] = o.output;
    j["cycles"] = reports.size();
    j["wall_seconds"] = wall;
    j["read_seconds"] = read_seconds;
    j["adapt_seconds"] = adapt_seconds;
    j["write_seconds"] = write_seconds;
    j["peak_memory_mb_per_rank"] = memory;
    j["peak_memory_mb_per_rank_after"] = {{"read", memory_read}, {"adapt", memory_adapt}, {"write", memory}};
    j["read"] = {{"by_offset", read_report.by_offset},
                 {"tets_per_rank", read_report.tets},
                 {"used_vertices_per_rank", read_report.used_vertices},
                 {"bytes_to_rank0_per_rank", read_report.bytes_sent},
                 {"seconds_per_rank", read_report.seconds}};
    if (rcb_on_shares)
      j["distributed_rcb"] = {{"parts", o.parts},
                              {"tets_held_per_rank", rcb_held},
                              {"same_as_serial", rcb_same},
                              {"differing_tets", rcb_differing},
                              {"part_boundary_faces_from_ranks", rcb_part_faces},
                              {"part_boundary_faces_serial", rcb_part_faces_serial},
                              {"seconds_rank0", rcb_seconds}};
    else
      j["distributed_rcb"] = nullptr;
    j["vertices"] = stats.vertices;
    j["tets"] = stats.tets;
    j["unit_share"] = stats.unit_share;
    j["quality_min"] = stats.quality_min;
    j["quality_mean"] = stats.quality_mean;
    j["volume"] = stats.volume;
    j["valid"] = true;
    Json rounds = Json::array();
    for (std::size_t c = 0; c < reports.size(); ++c)
      for (std::size_t i = 0; i < reports[c].rounds.size(); ++i) {
        const Round_report& x = reports[c].rounds[i];
        Json round = {{"cycle", c + 1},
                      {"round", x.round},
                      {"parts", x.parts},
                      {"adapted_tets", x.adapted_tets},
                      {"cut_faces", x.cut_faces},
                      {"seconds", x.seconds},
                      {"extract_seconds", x.extract_seconds},
                      {"adapt_seconds", x.adapt_seconds},
                      {"merge_seconds", x.merge_seconds},
                      {"part_seconds_sum", x.part_seconds_sum},
                      {"part_seconds_max", x.part_seconds_max},
                      {"splits", x.counts.splits},
                      {"collapses", x.counts.collapses}};
        const std::size_t k = first_migration[c] + i;
        if (k < runner.rounds().size()) {
          const Migration_report& mr = runner.rounds()[k];
          round["parts_sent"] = mr.parts_sent;
          round["bytes_out"] = mr.bytes_out;
          round["bytes_back"] = mr.bytes_back;
          round["pack_send_seconds"] = mr.pack_send_seconds;
          round["rank0_adapt_seconds"] = mr.local_adapt_seconds;
          round["wait_receive_seconds"] = mr.wait_receive_seconds;
          round["rank_adapt_seconds"] = mr.rank_adapt_seconds;
        }
        rounds.push_back(std::move(round));
      }
    j["rounds"] = std::move(rounds);
    write_text_file(o.json, text_format::json_text(j) + "\n");
  }
  return 0;
}

}  // namespace Anisotropic_remeshing_3::mpi

#endif
