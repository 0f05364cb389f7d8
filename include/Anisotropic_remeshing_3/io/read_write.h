// Anisotropic_remeshing_3 — read and write meshes and solutions by file name.
//
//   mesh input : .mesh .meshb (Medit), .msh (Gmsh 4.1, ASCII or binary),
//                .ugrid .b8.ugrid .lb8.ugrid (UGRID, with its .mapbc), .su2 (SU2),
//                .vtu (VTK XML UnstructuredGrid), .cgns (CGNS, where the program
//                was built with the CGNS library: AR3_HAVE_CGNS)
//   mesh output: the same
//   solutions  : .sol .solb (Medit)
// doc/formats.md says what each format carries.
//
// Prisms (hybrid meshes: Medit Prisms, Gmsh type 6, VTK_WEDGE): read_mesh()
// and read_mesh_from_memory() cut them into tets and mark their vertices as
// layer vertices (io/prism_layers.h: cut_prisms_into_tets), as the library
// is tetrahedral; the format readers (read_medit_mesh...) keep them. With
// Write_options::prisms, write_mesh() writes the layer tets recombined into
// prisms (recombine_layer_prisms) to .mesh, .meshb, .msh and .vtu; the
// other formats' writers take no prism (refused with a message).
//
// read_mesh_from_memory() and read_solution_from_memory() read the bytes of
// a file already in memory, a name standing for the file (its extension
// picks the format, and messages name it).
//
// Extensions are matched without regard to case. Every writer goes through a
// temporary file renamed on success (atomic_file.h); a tool should also call
// check_not_same_file(input, output) before writing.
#ifndef ANISOTROPIC_REMESHING_3_IO_READ_WRITE_H
#define ANISOTROPIC_REMESHING_3_IO_READ_WRITE_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/atomic_file.h>
#include <Anisotropic_remeshing_3/io/gmsh.h>
#include <Anisotropic_remeshing_3/io/medit.h>
#include <Anisotropic_remeshing_3/io/prism_layers.h>
#include <Anisotropic_remeshing_3/io/su2.h>
#include <Anisotropic_remeshing_3/io/ugrid.h>
#include <Anisotropic_remeshing_3/io/vtu.h>
#include <Anisotropic_remeshing_3/io/vtu_reader.h>
#if defined(AR3_HAVE_CGNS)
#include <Anisotropic_remeshing_3/io/cgns.h>
#endif
#include <Anisotropic_remeshing_3/mesh_data.h>

#include <span>
#include <string>

namespace Anisotropic_remeshing_3::io {

/// Choices of the writers that the file name does not settle.
struct Write_options {
  int medit_binary_version = 0;  // .meshb/.solb: 0 automatic (2, or 3/4 when needed), or 1-4
  bool gmsh_binary = false;      // .msh: binary instead of ASCII
  bool vtu_binary = true;        // .vtu: appended raw binary instead of ASCII
  bool vtu_boundary_triangles = true;   // .vtu: also write the boundary triangles as cells (their patch ids)
  bool prisms = false;  // .mesh .meshb .msh .vtu: the layer tets recombined into prisms (io/prism_layers.h)
};

namespace detail {
[[noreturn]] inline void no_cgns(const std::string& path) {
  throw Error(path + ": cannot read or write CGNS: this program was built without the CGNS library "
                     "(install libcgns-dev and configure with -DAR3_WITH_CGNS=ON)");
}

[[noreturn]] inline void unknown_extension(const std::string& path, const char* what, const char* accepted) {
  std::string ext = lower_extension(path);
  throw Error(path + ": cannot " + what + ": unknown file extension " +
              (ext.empty() ? std::string("(none)") : "'" + ext + "'") + ": expected " + accepted);
}
#if defined(AR3_HAVE_CGNS)
inline constexpr const char* mesh_input_extensions = ".mesh, .meshb, .msh, .ugrid (.b8.ugrid, .lb8.ugrid), .su2, .vtu or .cgns";
#else
inline constexpr const char* mesh_input_extensions = ".mesh, .meshb, .msh, .ugrid (.b8.ugrid, .lb8.ugrid), .su2 or .vtu";
#endif
inline constexpr const char* mesh_output_extensions = mesh_input_extensions;
}  // namespace detail

/// Whether read_mesh() takes a file of this name (by its extension).
inline bool is_mesh_input(const std::string& path) {
  std::string ext = detail::lower_extension(path);
#if defined(AR3_HAVE_CGNS)
  if (ext == ".cgns") return true;
#endif
  return ext == ".mesh" || ext == ".meshb" || ext == ".msh" || ext == ".ugrid" || ext == ".su2" || ext == ".vtu";
}

/// Whether write_mesh() writes a file of this name (by its extension).
inline bool is_mesh_output(const std::string& path) {
  return is_mesh_input(path);
}

/// The extensions read_mesh() and write_mesh() take, for messages.
inline std::string mesh_input_extensions() { return detail::mesh_input_extensions; }
inline std::string mesh_output_extensions() { return detail::mesh_output_extensions; }

namespace detail {
inline Mesh_data read_mesh_cells(const std::string& path) {
  std::string ext = detail::lower_extension(path);
  if (ext == ".mesh" || ext == ".meshb") return read_medit_mesh(path);
  if (ext == ".msh") return read_gmsh(path);
  if (ext == ".ugrid") return read_ugrid(path);
  if (ext == ".su2") return read_su2(path);
  if (ext == ".vtu") return read_vtu(path);
#if defined(AR3_HAVE_CGNS)
  if (ext == ".cgns") return read_cgns(path);
#else
  if (ext == ".cgns") detail::no_cgns(path);
#endif
  detail::unknown_extension(path, "read a mesh", detail::mesh_input_extensions);
}
inline Mesh_data read_mesh_cells_from_memory(std::span<const char> bytes, const std::string& name) {
  std::string ext = detail::lower_extension(name);
  if (ext == ".mesh" || ext == ".meshb") return read_medit_mesh_from_memory(bytes, name);
  if (ext == ".msh") return read_gmsh_from_memory(bytes, name);
  if (ext == ".ugrid") return read_ugrid_from_memory(bytes, name);
  if (ext == ".su2") return read_su2_from_memory(bytes, name);
  if (ext == ".vtu") return read_vtu_from_memory(bytes, name);
  if (ext == ".cgns")
    throw Error(name + ": cannot read CGNS from memory: the CGNS library reads files only (use read_mesh())");
  detail::unknown_extension(name, "read a mesh", detail::mesh_input_extensions);
}
}  // namespace detail

/// Reads a mesh, choosing the format from the extension
/// (mesh_input_extensions()); prisms are cut into tets (see above).
inline Mesh_data read_mesh(const std::string& path) {
  Mesh_data m = detail::read_mesh_cells(path);
  cut_prisms_into_tets(m);
  return m;
}

/// Reads a mesh held in memory: `name` stands for the file in messages and
/// chooses the format by its extension, as read_mesh() does (side files such
/// as a UGRID's .mapbc are not read).
inline Mesh_data read_mesh_from_memory(std::span<const char> bytes, const std::string& name) {
  Mesh_data m = detail::read_mesh_cells_from_memory(bytes, name);
  cut_prisms_into_tets(m);
  return m;
}

/// Writes a mesh, choosing the format from the extension (mesh_output_extensions()).
inline void write_mesh(const std::string& path, const Mesh_data& mesh, const Write_options& options = {}) {
  std::string ext = detail::lower_extension(path);
  const bool takes_prisms = ext == ".mesh" || ext == ".meshb" || ext == ".msh" || ext == ".vtu";
  if ((options.prisms || !mesh.prisms.empty()) && !takes_prisms && is_mesh_output(path))
    throw Error(path + ": cannot write prisms to a '" + ext + "' file: prisms are written to .mesh, .meshb, .msh and .vtu");
  if (options.prisms) {
    Mesh_data hybrid = mesh;
    recombine_layer_prisms(hybrid);
    Write_options o = options;
    o.prisms = false;
    return write_mesh(path, hybrid, o);
  }
  if (ext == ".mesh") return write_medit_mesh(path, mesh);
  if (ext == ".meshb") return write_medit_mesh(path, mesh, options.medit_binary_version);
  if (ext == ".msh") return write_gmsh(path, mesh, options.gmsh_binary);
  if (ext == ".ugrid") return write_ugrid(path, mesh);
  if (ext == ".su2") return write_su2(path, mesh);
#if defined(AR3_HAVE_CGNS)
  if (ext == ".cgns") return write_cgns(path, mesh);
#else
  if (ext == ".cgns") detail::no_cgns(path);
#endif
  if (ext == ".vtu")
    return write_vtu(path, mesh, {}, {.binary = options.vtu_binary,
                                      .boundary_triangles = options.vtu_boundary_triangles});
  detail::unknown_extension(path, "write a mesh", detail::mesh_output_extensions);
}

/// Reads a solution (.sol .solb; .cgns: the vertex fields of the file).
inline Solution_data read_solution(const std::string& path) {
  std::string ext = detail::lower_extension(path);
  if (ext == ".sol" || ext == ".solb") return read_medit_solution(path);
#if defined(AR3_HAVE_CGNS)
  if (ext == ".cgns") return read_cgns_solution(path);  // its FlowSolution vertex fields
#endif
  detail::unknown_extension(path, "read a solution", ".sol or .solb");
}

/// Reads a solution held in memory (`name`: as for read_mesh_from_memory()).
inline Solution_data read_solution_from_memory(std::span<const char> bytes, const std::string& name) {
  std::string ext = detail::lower_extension(name);
  if (ext == ".sol" || ext == ".solb") return read_medit_solution_from_memory(bytes, name);
  detail::unknown_extension(name, "read a solution", ".sol or .solb");
}

/// Writes a solution (.sol .solb).
inline void write_solution(const std::string& path, const Solution_data& solution,
                           const Write_options& options = {}) {
  std::string ext = detail::lower_extension(path);
  if (ext == ".sol") return write_medit_solution(path, solution);
  if (ext == ".solb") return write_medit_solution(path, solution, options.medit_binary_version);
  detail::unknown_extension(path, "write a solution", ".sol or .solb");
}

/// Writes a mesh with its vertex fields, where one file holds both (.cgns:
/// the fields as a FlowSolution at Vertex).
inline void write_mesh_with_solution(const std::string& path, const Mesh_data& mesh, const Solution_data& solution) {
  std::string ext = detail::lower_extension(path);
#if defined(AR3_HAVE_CGNS)
  if (ext == ".cgns") return write_cgns(path, mesh, solution);
#else
  if (ext == ".cgns") detail::no_cgns(path);
#endif
  detail::unknown_extension(path, "write a mesh with its solution fields", ".cgns");
}

}  // namespace Anisotropic_remeshing_3::io

#endif
