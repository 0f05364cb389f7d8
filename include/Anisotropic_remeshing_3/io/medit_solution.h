// Anisotropic_remeshing_3 — Medit solution files, .sol (ASCII) and .solb
// (binary): the SolAtVertices section with any number of scalar, vector and
// symmetric tensor fields (read_medit_solution, read_medit_solution_from_memory,
// write_medit_solution, check_solution_size). Other sections are skipped.
// Readers reject bad input with an Error naming the file, the line (ASCII) or
// byte offset (binary) and what was expected.
#ifndef ANISOTROPIC_REMESHING_3_IO_MEDIT_SOLUTION_H
#define ANISOTROPIC_REMESHING_3_IO_MEDIT_SOLUTION_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/medit_format.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>
#include <Anisotropic_remeshing_3/io/scanners.h>
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3::io {

namespace detail {

inline std::string unknown_field_type_message(int field, std::int64_t type) {
  return "SolAtVertices field " + number(field) + ": unknown field type " + number(type) +
         ": expected 1 (scalar), 2 (vector) or 3 (symmetric tensor)";
}

/// Splits the interleaved per-vertex values of a solution into its fields.
struct Solution_layout {
  std::vector<Field_kind> kinds;
  int values_per_vertex = 0;
  void add(Field_kind k) {
    kinds.push_back(k);
    values_per_vertex += field_size(k);
  }
};

inline void prepare_fields(Solution_data& sol, const Solution_layout& layout, std::int64_t count,
                           std::size_t max_values) {
  sol.vertex_count = static_cast<std::size_t>(count);
  for (Field_kind k : layout.kinds) {
    Field_data f;
    f.kind = k;
    std::size_t want = static_cast<std::size_t>(count) * field_size(k);
    f.values.reserve(std::min(want, max_values));
    sol.fields.push_back(std::move(f));
  }
}

constexpr int max_solution_fields = 1000;  // libMeshb's limit on types per keyword

inline Solution_data read_medit_ascii_solution(const std::string& path, std::span<const char> bytes) {
  reject_binary_content(bytes, path, ".solb");
  Text_scanner in(path, bytes.data(), bytes.data() + bytes.size(), '#');
  Solution_data sol;
  bool have_dimension = false, have_solution = false, have_keyword = false;
  std::string first_solution;
  for (;;) {
    if (in.at_end()) {
      if (!have_keyword && !have_solution && !bytes.empty())
        fail_not_medit_text(path, bytes, "solution", "MeshVersionFormatted, Dimension, SolAtVertices, End");
      if (bytes.empty()) in.fail("the file is empty: expected a Medit solution (MeshVersionFormatted, Dimension, ..., End)");
      in.fail("expected a keyword or End, found end of file (the file is truncated or misses End)");
    }
    std::string_view keyword = in.read_word();
    if (keyword == "End") break;
    if (read_ascii_header_keyword(in, keyword, have_dimension)) {
      have_keyword = true;
      continue;
    }
    bool is_solution = keyword == "SolAtVertices";
    check_ascii_keyword(in, keyword, have_dimension, is_solution);
    if (!is_solution) {
      skip_ascii_section(in);
      continue;
    }
    if (have_solution)
      in.fail_at_last_token("a second SolAtVertices section: expected one (the first is at " + first_solution + ")");
    first_solution = in.location_of(Text_scanner::Mark{in.line(), in.position()});
    have_solution = true;
    std::int64_t count = read_ascii_count(in, "SolAtVertices", "vertex");
    std::int64_t field_count;
    if (!in.try_integer(field_count)) in.fail_expected("the number of fields of SolAtVertices");
    if (field_count < 1 || field_count > max_solution_fields)
      in.fail_at_last_token("expected a number of fields from 1 to " + number(max_solution_fields) +
                            " in SolAtVertices, found " + number(field_count));
    Solution_layout layout;
    for (int i = 1; i <= field_count; ++i) {
      std::int64_t type;
      if (!in.try_integer(type))
        in.fail_expected("the type of SolAtVertices field " + number(i) + " of " + number(field_count) +
                         " (1 scalar, 2 vector, 3 symmetric tensor)");
      if (type < 1 || type > 3) in.fail_at_last_token(unknown_field_type_message(i, type));
      layout.add(static_cast<Field_kind>(type));
    }
    std::size_t left = static_cast<std::size_t>(in.end() - in.position());
    prepare_fields(sol, layout, count, left / 2);
    for (std::int64_t v = 1; v <= count; ++v) {
      for (std::size_t fi = 0; fi < layout.kinds.size(); ++fi) {
        int n = field_size(layout.kinds[fi]);
        for (int c = 0; c < n; ++c) {
          double x;
          if (!in.try_real(x))
            in.fail_expected("vertex " + number(v) + " of " + number(count) + ", field " + number(fi + 1) + " (" +
                                 field_kind_name(layout.kinds[fi]) + ")",
                             number(n) + (n == 1 ? " real value" : " real values"));
          if (!std::isfinite(x))
            in.fail_at_last_token("vertex " + number(v) + ", field " + number(fi + 1) +
                                  ": value is not a finite number (expected a finite real)");
          sol.fields[fi].values.push_back(x);
        }
      }
    }
  }
  if (!have_solution) in.fail_at_last_token("expected a SolAtVertices section before End, found none");
  return sol;
}

inline Solution_data read_medit_binary_solution(const std::string& path, std::span<const char> bytes) {
  Binary_scanner in(path, bytes.data(), bytes.size());
  Medit_binary_format f = read_medit_binary_header(in);
  Solution_data sol;
  bool have_dimension = false, have_solution = false;
  std::size_t first_solution = 0;
  for (;;) {
    Medit_binary_record r = read_medit_binary_record(in, f);
    if (r.code == medit_code::end) break;
    if (r.code == medit_code::dimension) {
      read_binary_dimension(in);
      have_dimension = true;
      go_to_next_medit_record(in, r, "Dimension");
      continue;
    }
    if (r.code != medit_code::sol_at_vertices) {
      skip_medit_binary_record(in, r);
      continue;
    }
    if (!have_dimension) in.fail_at(r.start, "expected the Dimension keyword before SolAtVertices");
    if (have_solution)
      in.fail_at(r.start, "a second SolAtVertices section: expected one (the first is at byte " +
                              number(std::int64_t(first_solution)) + ")");
    have_solution = true;
    first_solution = r.start;
    std::int64_t count = read_binary_count(in, f, "SolAtVertices");
    std::size_t at = in.offset();
    in.require(4, "the number of fields of SolAtVertices (an int32)");
    std::int32_t field_count = in.read<std::int32_t>();
    if (field_count < 1 || field_count > max_solution_fields)
      in.fail_at(at, "expected a number of fields from 1 to " + number(max_solution_fields) +
                         " in SolAtVertices, found " + number(field_count));
    in.require(4 * std::size_t(field_count), "the types of the " + number(field_count) + " fields of SolAtVertices");
    Solution_layout layout;
    for (int i = 1; i <= field_count; ++i) {
      at = in.offset();
      std::int32_t type = in.read<std::int32_t>();
      if (type < 1 || type > 3) in.fail_at(at, unknown_field_type_message(i, type));
      layout.add(static_cast<Field_kind>(type));
    }
    std::size_t entry_bytes = std::size_t(layout.values_per_vertex) * f.real_bytes;
    Entry_kind kind{"SolAtVertices", "vertex", "", ""};
    require_binary_entries(in, count, entry_bytes, kind);
    prepare_fields(sol, layout, count, in.remaining());
    for (std::int64_t v = 1; v <= count; ++v) {
      for (std::size_t fi = 0; fi < layout.kinds.size(); ++fi) {
        int n = field_size(layout.kinds[fi]);
        for (int c = 0; c < n; ++c) {
          at = in.offset();
          double x = in.read_real(f.real_bytes);
          if (!std::isfinite(x))
            in.fail_at(at, "vertex " + number(v) + ", field " + number(fi + 1) +
                               ": value is not a finite number (expected a finite real)");
          sol.fields[fi].values.push_back(x);
        }
      }
    }
    go_to_next_medit_record(in, r, "SolAtVertices");
  }
  if (!have_solution) in.fail_at(in.offset(), "expected a SolAtVertices record before End, found none");
  return sol;
}

inline void check_writable_solution(const Solution_data& sol, const std::string& path) {
  if (sol.fields.empty()) throw Error(path + ": cannot write the solution: it has no field (expected at least one)");
  if (sol.fields.size() > std::size_t(max_solution_fields))
    throw Error(path + ": cannot write the solution: " + number(std::int64_t(sol.fields.size())) +
                " fields, expected at most " + number(max_solution_fields));
  for (std::size_t i = 0; i < sol.fields.size(); ++i) {
    const Field_data& f = sol.fields[i];
    int k = static_cast<int>(f.kind);
    if (k < 1 || k > 3)
      throw Error(path + ": cannot write the solution: field " + number(std::int64_t(i) + 1) +
                  " has unknown kind " + number(k) + " (expected scalar, vector or symmetric tensor)");
    std::size_t want = sol.vertex_count * std::size_t(field_size(f.kind));
    if (f.values.size() != want)
      throw Error(path + ": cannot write the solution: field " + number(std::int64_t(i) + 1) + " has " +
                  number(std::int64_t(f.values.size())) + " values, expected " + number(std::int64_t(want)) +
                  " (" + number(std::int64_t(sol.vertex_count)) + " vertices of " + field_kind_name(f.kind) + ")");
    for (std::size_t j = 0; j < f.values.size(); ++j)
      if (!std::isfinite(f.values[j]))
        throw Error(path + ": cannot write the solution: field " + number(std::int64_t(i) + 1) + ", vertex " +
                    number(std::int64_t(j / field_size(f.kind)) + 1) + ": value is not finite");
  }
}

}  // namespace detail

/// Reads a Medit solution (".solb" binary, ".sol" ASCII): the SolAtVertices
/// section, with any number of scalar, vector and symmetric tensor fields
/// (tensors in Medit order xx xy yy xz yz zz). Other sections are skipped.
/// The same reader on bytes in memory; `name` as for read_medit_mesh_from_memory().
inline Solution_data read_medit_solution_from_memory(std::span<const char> bytes, const std::string& name) {
  const bool binary = detail::is_medit_binary(bytes, detail::lower_extension(name), ".sol", ".solb");
  return binary ? detail::read_medit_binary_solution(name, bytes)
                : detail::read_medit_ascii_solution(name, bytes);
}

inline Solution_data read_medit_solution(const std::string& path) {
  std::vector<char> bytes = detail::read_file_bytes(path);
  return read_medit_solution_from_memory(bytes, path);
}

/// Writes a Medit solution through a temporary file: ".sol" ASCII, ".solb"
/// binary (`binary_version` 0: version 2, or 3/4 when sizes need 64 bits).
inline void write_medit_solution(const std::string& path, const Solution_data& sol, int binary_version = 0) {
  std::string ext = detail::lower_extension(path);
  detail::check_medit_output_name(path, ext, "solution", ".sol", ".solb", binary_version);
  detail::check_writable_solution(sol, path);
  int values_per_vertex = 0;
  for (const Field_data& f : sol.fields) values_per_vertex += field_size(f.kind);
  const std::size_t n = sol.vertex_count;
  Atomic_output_file out(path);
  if (ext == ".sol") {
    out.put("MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n");
    out.put_integer(n);
    out.put('\n');
    out.put_integer(sol.fields.size());
    for (const Field_data& f : sol.fields) {
      out.put(' ');
      out.put_integer(static_cast<int>(f.kind));
    }
    out.put('\n');
    for (std::size_t v = 0; v < n; ++v) {
      bool first = true;
      for (const Field_data& f : sol.fields) {
        int s = field_size(f.kind);
        for (int c = 0; c < s; ++c) {
          if (!first) out.put(' ');
          first = false;
          out.put_real(f.values[v * s + c]);
        }
      }
      out.put('\n');
    }
    out.put("\nEnd\n");
  } else {
    auto size_for = [&](int version) -> std::uint64_t {
      std::uint64_t ib = version == 4 ? 8 : 4, pb = version >= 3 ? 8 : 4;
      return 8 + (4 + pb + 4) + (4 + pb + ib + 4 + 4 * sol.fields.size() + n * values_per_vertex * 8ull) + (4 + pb);
    };
    int version = detail::choose_medit_version(binary_version, size_for(2), n, path);
    if (version == 1)
      for (const Field_data& f : sol.fields)
        for (double x : f.values)
          if (std::fabs(x) > std::numeric_limits<float>::max())
            throw Error(path + ": cannot write binary Medit version 1: a solution value is beyond the float32 "
                        "range (use version 2, 3 or 4)");
    detail::Medit_binary_writer w(out, version);
    std::uint64_t content = w.integer_bytes() + 4 + 4 * sol.fields.size() +
                            std::uint64_t(n) * values_per_vertex * w.real_bytes();
    w.begin_record(medit_code::sol_at_vertices, content);
    w.put_integer(static_cast<std::int64_t>(n));
    out.put_binary<std::int32_t>(static_cast<std::int32_t>(sol.fields.size()));
    for (const Field_data& f : sol.fields) out.put_binary<std::int32_t>(static_cast<std::int32_t>(f.kind));
    for (std::size_t v = 0; v < n; ++v)
      for (const Field_data& f : sol.fields) {
        int s = field_size(f.kind);
        for (int c = 0; c < s; ++c) w.put_real(f.values[v * s + c]);
      }
    w.end();
  }
  out.commit();
}

/// Throws Error unless the solution has one value set per mesh vertex
/// (`path` names the solution file in the message).
inline void check_solution_size(const Solution_data& sol, std::size_t vertex_count, const std::string& path) {
  if (sol.vertex_count != vertex_count)
    throw Error(path + ": the solution has values at " + detail::number(std::int64_t(sol.vertex_count)) +
                " vertices but the mesh has " + detail::number(std::int64_t(vertex_count)) +
                " vertices: expected one value set per mesh vertex (was it computed on another mesh?)");
  for (std::size_t i = 0; i < sol.fields.size(); ++i) {
    const Field_data& f = sol.fields[i];
    std::size_t want = vertex_count * std::size_t(field_size(f.kind));
    if (f.values.size() != want)
      throw Error(path + ": solution field " + detail::number(std::int64_t(i) + 1) + " has " +
                  detail::number(std::int64_t(f.values.size())) + " values: expected " +
                  detail::number(std::int64_t(want)) + " (" + detail::number(std::int64_t(vertex_count)) +
                  " vertices of " + detail::field_kind_name(f.kind) + ")");
  }
}

}  // namespace Anisotropic_remeshing_3::io

#endif
