// Anisotropic_remeshing_3 — the whole `ar3-mpi adapt` run on every rank:
// read (a .meshb by the ranks by offset, any other format by rank 0:
// parallel/mpi_input.h; with --parts K >= 3 and an analytic metric, every
// cycle on the ranks: round 1 from their shares, parallel/mpi_round1.h,
// round 2 from the parts kept there, parallel/mpi_round2.h, the next cycle
// from the pieces they hold, parallel/mpi_cycles.h; else the shares laid end
// to end on rank 0), the input's boundary to every rank (the curved surface the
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
#include <Anisotropic_remeshing_3/parallel/mpi_cycles.h>
#include <Anisotropic_remeshing_3/parallel/mpi_input.h>
#include <Anisotropic_remeshing_3/parallel/mpi_partition.h>
#include <Anisotropic_remeshing_3/parallel/mpi_round1.h>
#include <Anisotropic_remeshing_3/parallel/mpi_round2.h>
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
  int break_piece_rank = -1;  ///< a test of the pieces' check: this rank inverts a tet of its --per-rank piece
};

namespace mpi_driver_detail {

inline std::string piece_path(const std::string& out, int rank, const std::string& extension) {
  const std::string ext = io::detail::lower_extension(out);
  const std::string stem = out.substr(0, out.size() - ext.size());
  return stem + "." + std::to_string(rank) + (extension.empty() ? ext : extension);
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

  // The field new points take in a part: the analytic metric (bounded) where
  // there is one and no gradation; else the part's own vertex metrics.
  Any_metric_field_3 analytic(Analytic_metric_field([](const Vector_3&) { return Metric_3(); }));
  if (!o.ugawg_case.empty()) {
    const ugawg::Function f = ugawg::by_name(o.ugawg_case);
    const double s = o.metric_scale;
    analytic = Any_metric_field_3(Analytic_metric_field([f, s](const Vector_3& x) { return s == 1.0 ? f(x) : f(x).scaled(s); }));
  }
  const bool vertex_interpolation = p.hgrad > 1.0 || !o.metric_path.empty();
  Adapt_parameters pp;  // part_parameters(p), once p has the input's surface (below)
  int parts_done = 0;
  const Part_adapter adapt_one = [&](Mesh_part& part, Adapt_report& r) {
    if (rank == o.fail_rank && parts_done == 0)
      throw Error("a failure asked for by the test hook AR3_MPI_FAIL_RANK=" + std::to_string(o.fail_rank) +
                  " while adapting a part of " + std::to_string(part.mesh.number_of_tets()) + " tets");
    ++parts_done;
    if (vertex_interpolation) {
      parallel_detail::adapt_part_with(part, Vertex_metric_field(), pp, r);
    } else {
      parallel_detail::adapt_part_with(part, Bounded_metric_field<Any_metric_field_3>(analytic, p.hmin, p.hmax, p.max_anisotropy),
                                       pp, r);
    }
  };

  // The ranks read a .meshb by offset, rank 0 any other format
  // (parallel/mpi_input.h). With --parts K >= 3 (K lowered as the threads
  // driver lowers it on a coarse input) and an analytic metric, round 1 is
  // built on the ranks from their shares (parallel/mpi_round1.h) and no rank
  // holds the whole input; else rank 0 lays the shares end to end.
  Input_read_report read_report;
  Meshb_share share;
  const bool may_distribute = o.parts >= 3 && !vertex_interpolation;
  std::optional<Mesh_data> input = read_input(comm, o.input, read_report, &share, !may_distribute);
  int k1 = 0;
  if (read_report.by_offset && may_distribute)
    k1 = std::min(o.parts, distributed_resolution_parts(comm, share, Partition_parameters{}.min_forced_part_tets));
  const bool distributed = read_report.by_offset && may_distribute && k1 >= 3;
  if (read_report.by_offset && may_distribute && !distributed)
    read_report.bytes_sent = mpi_input_detail::gather_double(assemble_shares(comm, share, input), comm);
  const double input_vertices = distributed ? double(share.layout.count(io::medit_code::vertices))
                                : rank == 0           ? double(input->points.size())
                                                      : 0.0;
  const double input_tets = distributed ? double(share.layout.count(io::medit_code::tetrahedra))
                            : rank == 0           ? double(input->tetrahedra.size())
                                                  : 0.0;
  std::vector<char> surface_bytes;
  Input_surface given_surface;  // the distributed round 1's: the input's surface records by global id
  double read_seconds = 0.0;
  if (rank == 0) {
    Byte_writer w;
    if (distributed) {
      const Mesh_data s = io::read_meshb_surface(share.layout);
      given_surface = input_surface(s);
      put_mesh_data(w, boundary_surface_by_offset(share.layout, s));
    } else {
      throw_if_invalid(*input, o.input);
      put_mesh_data(w, boundary_surface(*input));
    }
    surface_bytes = std::move(w.bytes());
    read_seconds = parallel_detail::seconds_since(start);
  }
  broadcast_bytes(surface_bytes, 0, comm);
  if (distributed) broadcast_input_surface(given_surface, comm);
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
  pp = part_parameters(p);
  const std::vector<double> memory_read = gather_peak_memory_mb(comm);  // after the read (a running peak)

  std::optional<Tet_mesh_3> mesh;
  Distributed_round1_report round1;
  // Every cycle on the ranks: round 1 from the shares, round 2 from the parts
  // kept on their ranks (parallel/mpi_round2.h); between cycles the pieces
  // stay on their ranks and are the next cycle's shares
  // (parallel/mpi_cycles.h); the last cycle's output streamed to rank 0 or
  // (--per-rank) written by each rank without a gather.
  const bool on_ranks = distributed;
  const bool no_gather = on_ranks && o.per_rank;
  std::optional<Gathered_output> gathered;
  Distributed_round2_report round2;
  std::vector<Metric_3> metrics;
  std::vector<Adapt_report> reports;
  std::vector<std::size_t> first_migration;  // per cycle: its first entry in runner.rounds()
  for (int c = 1; distributed && c <= o.cycles; ++c) {
    const Bounded_metric_field bounded{Metric_field_ref(analytic), p.hmin, p.hmax, p.max_anisotropy};
    if (c > 1) {
      next_cycle_input(comm, gathered->piece, gathered->global_vertices, "cycle " + std::to_string(c) + "'s mesh", share,
                       given_surface);
      gathered.reset();
      k1 = std::max(3, std::min(o.parts, distributed_resolution_parts(comm, share, Partition_parameters{}.min_forced_part_tets)));
    }
    round1 = Distributed_round1_report();
    round2 = Distributed_round2_report();
    Round1_parts r1 = round1_on_ranks(comm, share, given_surface, bounded, k1, adapt_one, round1);
    const std::uint64_t v = std::uint64_t(share.layout.count(io::medit_code::vertices));
    share = Meshb_share();
    gathered = round2_on_ranks(comm, std::move(r1), given_surface, v, Partition_parameters{}.band_layers, adapt_one, round2,
                               o.per_rank || c < o.cycles);
    if (rank == 0) {
      Adapt_report r;
      for (double x : round1.tets_held) round2.round1.adapted_tets += std::size_t(x);
      round2.round1.extract_seconds = *std::max_element(round1.build_seconds.begin(), round1.build_seconds.end());
      round2.round1.seconds = round2.round1.extract_seconds + round2.round1.adapt_seconds;
      r.rounds = {round2.round1, round2.round2};
      r.total = round2.round1.counts;
      r.total += round2.round2.counts;
      reports.push_back(std::move(r));
      first_migration.push_back(0);
    }
  }
  share = Meshb_share();
  if (rank != 0 && !on_ranks) {
    serve_parts(comm, adapt_one);
  }
  Mpi_part_runner runner(comm, adapt_one);
  double adapt_seconds = 0.0;
  if (rank == 0 && on_ranks) {
    adapt_seconds = parallel_detail::seconds_since(start) - read_seconds;
    if (!no_gather) metrics = std::move(gathered->metrics);
  }
  if (rank == 0 && !on_ranks) {
    if (!mesh) mesh.emplace(*input);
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
      std::cout << "ar3-mpi: adapting " << o.input << " (" << input_vertices << " vertices, " << input_tets
                << " tetrahedra" << (distributed ? ", round 1 built on the ranks" : "") << ") on " << ranks << " ranks, " << cycles << " cycle(s)\n"
                << pass_line_header(cycles > 1) << std::endl;
    }
    input.reset();  // the mesh is in `mesh` now
    const auto ta = std::chrono::steady_clock::now();
    for (int c = 1; c <= cycles; ++c) {
      Adapt_parameters pc = p;
      if (!o.quiet) pc.on_pass = [&](const Pass_report& r) { std::cout << pass_line(r, cycles > 1 ? c : 0) << std::endl; };
      pc.keep_metrics = c == cycles;
      first_migration.push_back(runner.rounds().size());
      Adapt_result cycle =
          adapt_partitioned(*mesh, *field, pc, Partition_parameters{}, runner.runner());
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
  // Every rank checks its piece exactly (validity.h; the manifold check off:
  // a piece's boundary includes its interface faces, which need not be a
  // manifold, two fans at a vertex, seen on the test cube); the verdicts are
  // combined before any rank writes (allreduce_verdict), and a failure stops
  // every rank with the first failing rank's report.
  auto check_pieces = [&](const Mesh_data& piece) {
    Validity_options vo;
    vo.check_manifold_boundary = false;
    std::string mine;  // an empty piece (a rank with no tets) is no error
    if (!piece.tetrahedra.empty() || !piece.points.empty()) {
      const Validity_report report = check_validity(piece, vo);
      if (!report.valid()) mine = report.summary();
    }
    const std::string verdict = allreduce_verdict(comm, mine);
    if (!verdict.empty()) throw Error("--per-rank: " + verdict);
  };
  if (no_gather) {  // each rank checks and writes its piece; the figures summed
    Rank_piece& mine = gathered->piece;
    if (rank == o.break_piece_rank && !mine.mesh.tetrahedra.empty())  // the test hook: one inverted tet
      std::swap(mine.mesh.tetrahedra[0][0], mine.mesh.tetrahedra[0][1]);
    check_pieces(mine.mesh);
    const Mesh_statistics s = compute_statistics(mine.mesh, gathered->metrics);
    // tets, volume, quality sum, unit edges, edges (an edge on an interface counted on each side), then the minimum
    std::array<double, 5> sum{double(s.tets), s.volume, s.quality_mean * double(s.tets), double(s.edges_unit), double(s.edges)};
    double qmin = s.tets ? s.quality_min : 1.0;
    MPI_Allreduce(MPI_IN_PLACE, sum.data(), 5, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(MPI_IN_PLACE, &qmin, 1, MPI_DOUBLE, MPI_MIN, comm);
    stats.tets = std::size_t(sum[0]), stats.volume = sum[1], stats.quality_mean = sum[0] > 0 ? sum[2] / sum[0] : 0.0;
    stats.unit_share = sum[4] > 0 ? sum[3] / sum[4] : 0.0, stats.quality_min = qmin;
    stats.vertices = std::size_t(gathered->global_vertices);
    io::write_mesh(piece_path(o.output, rank, ""), mine.mesh);
    write_text_file(piece_path(o.output, rank, ".gid"), global_numbers_text(mine, rank, ranks, gathered->global_vertices));
    gathered.reset();
  }
  if (rank == 0 && !no_gather) {
    const Mesh_data result = on_ranks ? std::move(gathered->mesh) : mesh->to_mesh_data();
    gathered.reset();
    throw_if_invalid(result, "adapted mesh (an internal error: please report it; nothing was written)");
    stats = compute_statistics(result, metrics);
    global_vertices = result.points.size();
    if (!o.per_rank) io::write_mesh(o.output, result);
  }
  if (o.per_rank && !no_gather) {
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
    check_pieces(mine.mesh);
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
              << ", volume " << text_format::json_number(stats.volume) << "; " << wall << " s; peak memory per rank (MB)";
    for (double x : memory) std::cout << " " << text_format::json_number(x);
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
    if (distributed) j["peak_memory_mb_per_rank_after"]["round1_on_ranks"] = round1.memory_mb;
    if (on_ranks) j["peak_memory_mb_per_rank_after"]["round2_band_on_rank0"] = round2.memory_mb;
    j["read"] = {{"by_offset", read_report.by_offset},
                 {"tets_per_rank", read_report.tets},
                 {"used_vertices_per_rank", read_report.used_vertices},
                 {"bytes_to_rank0_per_rank", read_report.bytes_sent},
                 {"seconds_per_rank", read_report.seconds}};
    if (distributed)
      j["distributed_round1"] = {{"parts", round1.parts},
                                 {"input_vertices", input_vertices},
                                 {"input_tets", input_tets},
                                 {"tets_held_per_rank", round1.tets_held},
                                 {"vertices_held_per_rank", round1.vertices_held},
                                 {"tets_moved_per_rank", round1.tets_moved},
                                 {"cut_faces_per_rank", round1.cut_faces},
                                 {"build_seconds_per_rank", round1.build_seconds},
                                 {"tets_adapted_per_rank", round1.tets_out}};
    else
      j["distributed_round1"] = nullptr;
    if (on_ranks)
      j["distributed_round2"] = {{"per_rank_without_gather", no_gather},{"band_tets_per_rank", round2.band_tets_per_rank},
                                 {"rest_tets_per_rank", round2.rest_tets_per_rank},
                                 {"band_seconds", round2.band_seconds},
                                 {"gather_seconds", round2.gather_seconds}};
    else
      j["distributed_round2"] = nullptr;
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
        Json round = {{"cycle", c + 1}};
        round.update(Json(x));  // progress.h's Round_report object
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
