// Anisotropic_remeshing_3 — VTK XML UnstructuredGrid (.vtu) output, for ParaView.
//
// Cells: the tetrahedra (VTK type 10), the prisms (VTK_WEDGE 13, in VTK's
// order: its first triangle's normal points away from the second, so
// Mesh_data's (a, b, c, a', b', c') is written (a, c, b, a', c', b')), then, if asked (write_mesh() asks by
// default), the boundary triangles (VTK type 5), so that meshio and others
// see the patches: their "ref" is the patch id. Point data: an int "ref" array (vertex references)
// and any number of named fields: scalars, 3-vectors and symmetric tensors,
// the latter written as 9-component tensors so that ParaView's Tensor Glyph
// filter works (input tensors are in Medit order xx xy yy xz yz zz). Cell
// data: an int "ref" array (subdomain of tetrahedra, patch of triangles) and
// any number of named double or int arrays given per tetrahedron (triangle
// cells then get NaN, or 0 for int arrays; or, with
// triangle_values_from_tets, the value of the tetrahedron the triangle is a
// face of, so that a surface colored by it in ParaView looks the same with or
// without the triangles) or per cell (tetrahedra then triangles).
//
// io/vtu_reader.h reads such files back (and those of ParaView and meshio).
//
// Encodings: "appended raw" binary (the default: compact and fast; values
// in this machine's byte order, 64-bit size headers) or ASCII (reals printed
// so they read back exactly). The file is written through a temporary file
// renamed on success.
#ifndef ANISOTROPIC_REMESHING_3_IO_VTU_H
#define ANISOTROPIC_REMESHING_3_IO_VTU_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>  // check_writable, ref_or_zero
#include <Anisotropic_remeshing_3/io/scanners.h>     // read_file_bytes, scanners, number, quote_token
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace Anisotropic_remeshing_3::io {

/// Data attached to a .vtu file besides the mesh.
struct Vtu_fields {
  std::vector<Field_data> point_fields;  // one value set per point
  std::vector<std::pair<std::string, std::vector<double>>> cell_fields;  // e.g. quality
  std::vector<std::pair<std::string, std::vector<int>>> int_cell_fields;  // e.g. a color
};

struct Vtu_options {
  bool binary = true;               // appended raw binary; false: ASCII
  bool boundary_triangles = false;  // also write the triangles as cells
  bool triangle_values_from_tets = false;  // per-tet arrays: a triangle gets its tet's value
};

namespace detail {

using Anisotropic_remeshing_3::text_format::xml_escape;

/// One DataArray: its XML attributes and a function writing its values.
struct Vtu_array {
  std::string type;  // Float64, Int32, Int64, UInt8
  std::string name;
  int components = 1;
  std::uint64_t bytes = 0;  // size of the raw values
  std::function<void(Atomic_output_file&, bool binary)> write_values;
};

template <class T, class Get>
Vtu_array make_vtu_array(std::string type, std::string name, int components, std::uint64_t count, Get get) {
  Vtu_array a;
  a.type = std::move(type);
  a.name = std::move(name);
  a.components = components;
  a.bytes = count * sizeof(T);
  a.write_values = [count, get](Atomic_output_file& out, bool binary) {
    if (binary) {
      out.put_binary<std::uint64_t>(count * sizeof(T));
      for (std::uint64_t i = 0; i < count; ++i) out.put_binary<T>(static_cast<T>(get(i)));
      return;
    }
    for (std::uint64_t i = 0; i < count; ++i) {
      if constexpr (std::is_floating_point_v<T>)
        out.put_real(static_cast<double>(get(i)));
      else
        out.put_integer(static_cast<std::int64_t>(get(i)));
      out.put((i + 1) % 9 == 0 ? '\n' : ' ');
    }
    out.put('\n');
  };
  return a;
}

/// For each triangle, a tetrahedron of which it is a face (-1 if none).
inline std::vector<std::int64_t> tet_of_triangles(const Mesh_data& m) {
  using Face = std::array<Index, 3>;
  std::vector<std::pair<Face, std::int64_t>> faces;
  faces.reserve(m.tetrahedra.size() * 4);
  for (std::size_t t = 0; t < m.tetrahedra.size(); ++t)
    for (int k = 0; k < 4; ++k) {
      Face f;
      for (int j = 0, n = 0; j < 4; ++j)
        if (j != k) f[n++] = m.tetrahedra[t][j];
      std::sort(f.begin(), f.end());
      faces.push_back({f, std::int64_t(t)});
    }
  std::sort(faces.begin(), faces.end());
  std::vector<std::int64_t> out(m.triangles.size(), -1);
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    Face f = m.triangles[i];
    std::sort(f.begin(), f.end());
    auto it = std::lower_bound(faces.begin(), faces.end(), std::pair<Face, std::int64_t>{f, -1});
    if (it != faces.end() && it->first == f) out[i] = it->second;
  }
  return out;
}

inline void write_vtu_array_header(Atomic_output_file& out, const Vtu_array& a, bool binary,
                                   std::uint64_t offset) {
  out.put("        <DataArray type=\"");
  out.put(a.type);
  out.put("\" Name=\"");
  out.put(xml_escape(a.name));
  out.put('"');
  if (a.components != 1) {
    out.put(" NumberOfComponents=\"");
    out.put_integer(a.components);
    out.put('"');
  }
  if (binary) {
    out.put(" format=\"appended\" offset=\"");
    out.put_integer(offset);
    out.put("\"/>\n");
  } else {
    out.put(" format=\"ascii\">\n");
    a.write_values(out, false);
    out.put("        </DataArray>\n");
  }
}

}  // namespace detail

/// Writes `mesh` and `fields` as a VTK XML UnstructuredGrid file.
inline void write_vtu(const std::string& path, const Mesh_data& mesh, const Vtu_fields& fields = {},
                      const Vtu_options& options = {}) {
  using detail::make_vtu_array;
  using detail::number;
  detail::check_writable(mesh, path);
  const std::uint64_t n_points = mesh.points.size();
  const std::uint64_t n_tets = mesh.tetrahedra.size();
  const std::uint64_t n_prisms = mesh.prisms.size();
  const std::uint64_t n_tris = options.boundary_triangles ? mesh.triangles.size() : 0;
  const std::uint64_t n_volumes = n_tets + n_prisms;
  const std::uint64_t n_cells = n_volumes + n_tris;
  const bool binary = options.binary;
  auto fail = [&](const std::string& what) { throw Error(path + ": cannot write: " + what); };

  // ---- point data
  std::vector<detail::Vtu_array> point_arrays;
  point_arrays.push_back(make_vtu_array<std::int32_t>("Int32", "ref", 1, n_points, [&](std::uint64_t i) {
    return detail::ref_or_zero(mesh.point_refs, i);
  }));
  for (std::size_t f = 0; f < fields.point_fields.size(); ++f) {
    const Field_data& field = fields.point_fields[f];
    std::string name = field.name.empty() ? "field_" + number(std::int64_t(f) + 1) : field.name;
    int k = static_cast<int>(field.kind);
    if (k < 1 || k > 3) fail("point field '" + name + "' has unknown kind " + number(k));
    const int size = field_size(field.kind);
    if (field.values.size() != n_points * size)
      fail("point field '" + name + "' has " + number(std::int64_t(field.values.size())) + " values, expected " +
           number(std::int64_t(n_points * size)) + " (" + number(std::int64_t(n_points)) + " points of " +
           detail::field_kind_name(field.kind) + ")");
    const std::vector<double>& v = field.values;
    if (field.kind == Field_kind::symmetric_tensor) {
      // Medit order xx xy yy xz yz zz -> row-major 3x3.
      static constexpr int full[9] = {0, 1, 3, 1, 2, 4, 3, 4, 5};
      point_arrays.push_back(make_vtu_array<double>("Float64", name, 9, n_points * 9, [&v](std::uint64_t i) {
        return v[(i / 9) * 6 + full[i % 9]];
      }));
    } else {
      point_arrays.push_back(make_vtu_array<double>("Float64", name, size, n_points * size,
                                                    [&v](std::uint64_t i) { return v[i]; }));
    }
  }

  // ---- cell data
  std::vector<detail::Vtu_array> cell_arrays;
  cell_arrays.push_back(make_vtu_array<std::int32_t>("Int32", "ref", 1, n_cells, [&](std::uint64_t i) {
    return i < n_tets      ? detail::ref_or_zero(mesh.tetrahedron_refs, i)
           : i < n_volumes ? detail::ref_or_zero(mesh.prism_refs, i - n_tets)
                           : detail::ref_or_zero(mesh.triangle_refs, i - n_volumes);
  }));
  auto check_cell_size = [&](const std::string& name, std::size_t size) {
    if (size != n_tets && size != n_cells)
      fail("cell field '" + name + "' has " + number(std::int64_t(size)) + " values, expected " +
           number(std::int64_t(n_tets)) + " (one per tetrahedron)" +
           (n_tris ? " or " + number(std::int64_t(n_cells)) + " (one per cell)" : std::string()));
  };
  // Per-tet arrays on triangle cells: NaN / 0, or the value of the tet behind.
  const std::vector<std::int64_t> behind =
      n_tris != 0 && options.triangle_values_from_tets ? detail::tet_of_triangles(mesh) : std::vector<std::int64_t>();
  // (Per-tet arrays leave the prisms NaN / 0.)
  auto source = [&, n_tets, n_volumes](std::uint64_t i, std::size_t size) -> std::int64_t {
    if (size == n_cells || i < n_tets) return i < size ? std::int64_t(i) : -1;
    if (behind.empty() || i < n_volumes) return -1;
    return behind[i - n_volumes];
  };
  for (const auto& [name, values] : fields.cell_fields) {
    check_cell_size(name, values.size());
    const std::vector<double>& v = values;
    cell_arrays.push_back(make_vtu_array<double>("Float64", name, 1, n_cells, [&v, source](std::uint64_t i) {
      const std::int64_t j = source(i, v.size());
      return j >= 0 ? v[std::size_t(j)] : std::numeric_limits<double>::quiet_NaN();
    }));
  }
  for (const auto& [name, values] : fields.int_cell_fields) {
    check_cell_size(name, values.size());
    const std::vector<int>& v = values;
    cell_arrays.push_back(make_vtu_array<std::int32_t>("Int32", name, 1, n_cells, [&v, source](std::uint64_t i) {
      const std::int64_t j = source(i, v.size());
      return j >= 0 ? v[std::size_t(j)] : 0;
    }));
  }

  // ---- geometry and topology
  detail::Vtu_array points = make_vtu_array<double>("Float64", "Points", 3, n_points * 3, [&](std::uint64_t i) {
    return mesh.points[i / 3][i % 3];
  });
  detail::Vtu_array connectivity =
      make_vtu_array<std::int64_t>("Int64", "connectivity", 1, n_tets * 4 + n_prisms * 6 + n_tris * 3, [&](std::uint64_t i) {
        if (i < n_tets * 4) return static_cast<std::int64_t>(mesh.tetrahedra[i / 4][i % 4]);
        std::uint64_t j = i - n_tets * 4;
        if (j < n_prisms * 6) {
          static constexpr int vtk_order[6] = {0, 2, 1, 3, 5, 4};
          return static_cast<std::int64_t>(mesh.prisms[j / 6][vtk_order[j % 6]]);
        }
        j -= n_prisms * 6;
        return static_cast<std::int64_t>(mesh.triangles[j / 3][j % 3]);
      });
  detail::Vtu_array offsets = make_vtu_array<std::int64_t>("Int64", "offsets", 1, n_cells, [&](std::uint64_t c) {
    return static_cast<std::int64_t>(c < n_tets      ? 4 * (c + 1)
                                     : c < n_volumes ? 4 * n_tets + 6 * (c - n_tets + 1)
                                                     : 4 * n_tets + 6 * n_prisms + 3 * (c - n_volumes + 1));
  });
  detail::Vtu_array types = make_vtu_array<std::uint8_t>("UInt8", "types", 1, n_cells, [&](std::uint64_t c) {
    return static_cast<std::uint8_t>(c < n_tets ? 10 : c < n_volumes ? 13 : 5);  // VTK_TETRA, VTK_WEDGE, VTK_TRIANGLE
  });

  // Offsets in the appended block: every array is a UInt64 byte count then its bytes.
  std::uint64_t offset = 0;
  auto next_offset = [&](const detail::Vtu_array& a) {
    std::uint64_t here = offset;
    offset += sizeof(std::uint64_t) + a.bytes;
    return here;
  };

  Atomic_output_file out(path);
  out.put("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"");
  out.put(std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
  out.put("\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"");
  out.put_integer(n_points);
  out.put("\" NumberOfCells=\"");
  out.put_integer(n_cells);
  out.put("\">\n      <PointData>\n");
  for (const auto& a : point_arrays) detail::write_vtu_array_header(out, a, binary, next_offset(a));
  out.put("      </PointData>\n      <CellData>\n");
  for (const auto& a : cell_arrays) detail::write_vtu_array_header(out, a, binary, next_offset(a));
  out.put("      </CellData>\n      <Points>\n");
  detail::write_vtu_array_header(out, points, binary, next_offset(points));
  out.put("      </Points>\n      <Cells>\n");
  detail::write_vtu_array_header(out, connectivity, binary, next_offset(connectivity));
  detail::write_vtu_array_header(out, offsets, binary, next_offset(offsets));
  detail::write_vtu_array_header(out, types, binary, next_offset(types));
  out.put("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n");
  if (binary) {
    out.put("  <AppendedData encoding=\"raw\">\n   _");
    for (const auto& a : point_arrays) a.write_values(out, true);
    for (const auto& a : cell_arrays) a.write_values(out, true);
    points.write_values(out, true);
    connectivity.write_values(out, true);
    offsets.write_values(out, true);
    types.write_values(out, true);
    out.put("\n  </AppendedData>\n");
  }
  out.put("</VTKFile>\n");
  out.commit();
}

}  // namespace Anisotropic_remeshing_3::io

#endif
