// ar3-mpi — the partitioned driver with its parts on MPI ranks (doc/parallel.md,
// "Distributed (MPI)"). Option parsing only; the run is
// Anisotropic_remeshing_3::mpi::run_mpi_adapt (parallel/mpi_driver.h).
//
//   mpirun -np P ar3-mpi adapt IN.mesh[b] (--ugawg CASE | --metric IN.sol | --hmax H)
//          [--metric-scale S] [--hmin H] [--hgrad B] [--cycles N] [--parts K] [--nosurf] -o OUT.mesh [--per-rank]
//          [--json FILE] [--quiet]
#include <Anisotropic_remeshing_3/parallel/mpi_driver.h>

#include <charconv>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <string>

namespace ar3 = Anisotropic_remeshing_3;

namespace {

const char* usage =
    "usage: mpirun -np P ar3-mpi adapt IN (--ugawg CASE | --metric SOL | --hmax H) -o OUT [options]\n"
    "  --ugawg CASE   analytic UGAWG metric: linear, polar-1 or polar-2\n"
    "  --metric SOL   a metric per input vertex (.sol/.solb): one cycle\n"
    "  --metric-scale S   the --ugawg metric times S (as ar3 adapt)\n"
    "  --hmin H, --hmax H, --hgrad B   size bounds and gradation (as ar3 adapt)\n"
    "  --cycles N     adapt N times, the analytic metric evaluated anew each time (default 1)\n"
    "  --parts K      parts of round 1 (default 0: from the mesh and metric, as ar3 adapt --parts 0)\n"
    "  --nosurf       keep the boundary as it is\n"
    "  --per-rank     one file per rank, OUT.<rank>.<ext> and OUT.<rank>.gid (global vertex numbers)\n"
    "  --json FILE    the run's figures (rounds, migration, peak memory per rank)\n"
    "  --quiet        no progress lines\n"
    "The test hook AR3_MPI_FAIL_RANK=R makes rank R fail on its first part (the error path);\n"
    "AR3_MPI_BREAK_PIECE=R inverts a tet of rank R's --per-rank piece before the pieces' check.\n";

struct Usage_error {
  std::string message;
};

double real(const std::string& name, const std::string& s) {
  double x = 0.0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x))
    throw Usage_error{name + ": '" + s + "' is not a number"};
  return x;
}

int integer(const std::string& name, const std::string& s, int minimum) {
  int x = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || end != s.data() + s.size() || x < minimum)
    throw Usage_error{name + ": expected an integer >= " + std::to_string(minimum) + ", got '" + s + "'"};
  return x;
}

ar3::mpi::Mpi_adapt_options parse(int argc, char** argv) {
  ar3::mpi::Mpi_adapt_options o;
  if (argc < 2 || std::string(argv[1]) != "adapt") throw Usage_error{"expected the command 'adapt'"};
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Usage_error{a + " needs a value"};
      return argv[++i];
    };
    if (a == "--ugawg")
      o.ugawg_case = value();
    else if (a == "--metric")
      o.metric_path = value();
    else if (a == "--metric-scale")
      o.metric_scale = real(a, value());
    else if (a == "--hmin")
      o.hmin = real(a, value());
    else if (a == "--hmax")
      o.hmax = real(a, value());
    else if (a == "--hgrad")
      o.hgrad = real(a, value());
    else if (a == "--cycles")
      o.cycles = integer(a, value(), 1);
    else if (a == "--parts")
      o.parts = integer(a, value(), 0);
    else if (a == "-o" || a == "--output")
      o.output = value();
    else if (a == "--json")
      o.json = value();
    else if (a == "--per-rank")
      o.per_rank = true;
    else if (a == "--nosurf")
      o.keep_boundary = true;
    else if (a == "--quiet")
      o.quiet = true;
    else if (!a.empty() && a[0] == '-')
      throw Usage_error{"unknown option " + a};
    else if (o.input.empty())
      o.input = a;
    else
      throw Usage_error{"unexpected argument " + a + " (the input is " + o.input + ")"};
  }
  if (o.input.empty()) throw Usage_error{"no input mesh"};
  if (o.output.empty()) throw Usage_error{"no output: -o OUT"};
  if (!o.ugawg_case.empty() && !o.metric_path.empty()) throw Usage_error{"give --ugawg or --metric, not both"};
  if (!(o.metric_scale > 0.0)) throw Usage_error{"--metric-scale: expected a positive number"};
  if (o.metric_scale != 1.0 && o.ugawg_case.empty()) throw Usage_error{"--metric-scale goes with --ugawg"};
  if (o.ugawg_case.empty() && o.metric_path.empty() && !std::isfinite(o.hmax))
    throw Usage_error{"give a metric: --ugawg CASE, --metric SOL or --hmax H"};
  if (!ar3::io::is_mesh_output(o.output))
    throw Usage_error{"cannot write a mesh to " + o.output + ": unknown extension"};
  if (!o.ugawg_case.empty()) {
    try {
      ar3::ugawg::by_name(o.ugawg_case);
    } catch (const std::exception& e) {
      throw Usage_error{std::string("--ugawg: ") + e.what()};
    }
  }
  if (const char* f = std::getenv("AR3_MPI_FAIL_RANK")) o.fail_rank = integer("AR3_MPI_FAIL_RANK", f, 0);
  if (const char* f = std::getenv("AR3_MPI_BREAK_PIECE")) o.break_piece_rank = integer("AR3_MPI_BREAK_PIECE", f, 0);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int status = 0;
  try {
    const ar3::mpi::Mpi_adapt_options o = parse(argc, argv);
    status = ar3::mpi::run_mpi_adapt(MPI_COMM_WORLD, o);
  } catch (const Usage_error& e) {
    // Every rank parses the same arguments and stops here the same way.
    if (rank == 0) std::cerr << "ar3-mpi: " << e.message << "\n" << usage;
    status = 2;
  } catch (const std::exception& e) {
    // One write of the whole line: mpirun forwards each write of a rank as it
    // comes, and its own MPI_Abort banner could otherwise split the line.
    const std::string line =
        "ar3-mpi: rank " + std::to_string(rank) + " of " + std::to_string(ranks) + ": error: " + e.what() + "\n";
    std::fwrite(line.data(), 1, line.size(), stderr);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);  // the other ranks may be waiting on this one: stop them all
  }
  MPI_Finalize();
  return status;
}
