// Anisotropic_remeshing_3 — plain, format-neutral mesh and solution records.
//
// Readers fill these; writers take them. They hold no topology, so file
// formats stay independent of the mesh backends (Tet_mesh_3, CGAL, a user's).
// Indices are 0-based in memory (files are 1-based where the format says so).
#ifndef ANISOTROPIC_REMESHING_3_MESH_DATA_H
#define ANISOTROPIC_REMESHING_3_MESH_DATA_H

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

using Index = std::uint32_t;
inline constexpr Index invalid_index = 0xffffffffu;

/// A tetrahedral mesh as files carry it.
struct Mesh_data {
  std::vector<std::array<double, 3>> points;
  std::vector<int> point_refs;  // one per point (Medit reference)

  std::vector<std::array<Index, 4>> tetrahedra;
  std::vector<int> tetrahedron_refs;  // subdomain ids

  /// Prisms (wedges) of a hybrid mesh, as the Medit, Gmsh and VTU readers
  /// find them and their writers write them: (a, b, c) one triangle,
  /// (a', b', c') the other, a-a', b-b', c-c' the three quad edges, and
  /// (a, b, c) turned so that its normal (right-hand rule) points towards
  /// (a', b', c') (positive volume; Gmsh's and Medit's order; the VTU
  /// reader and writer convert VTK's). The library's meshes are tetrahedral:
  /// io::read_mesh() cuts them into tets (io/prism_layers.h).
  std::vector<std::array<Index, 6>> prisms;
  std::vector<int> prism_refs;  // subdomain ids

  std::vector<std::array<Index, 3>> triangles;
  std::vector<int> triangle_refs;  // boundary patch ids

  std::vector<std::array<Index, 2>> edges;
  std::vector<int> edge_refs;

  std::vector<Index> corners;             // point indices
  std::vector<Index> ridges;              // indices into `edges`
  std::vector<Index> required_vertices;   // point indices
  std::vector<Index> required_edges;      // indices into `edges`
  std::vector<Index> required_triangles;  // indices into `triangles`

  /// Names of boundary patches (triangle refs) and of subdomains
  /// (tetrahedron refs), as CFD formats carry them: UGRID's .mapbc, SU2's
  /// MARKER_TAG, CGNS BC and Family names, Gmsh physical names. Optional:
  /// a ref without an entry simply has no name (writers then use the number).
  /// Patch ids are the refs themselves, so renumbering is never needed.
  std::map<int, std::string> patch_names;
  std::map<int, std::string> subdomain_names;
  /// The solver's boundary condition code of a patch, where the format has
  /// one (the second column of UGRID's .mapbc: FUN3D's 3000, 4000, 5000...).
  std::map<int, int> patch_bc_codes;
};

/// Copies the names and codes of the patches and subdomains from `from` to
/// `to`: the mesh backends keep refs, not names, so a tool gives an adapted
/// mesh the names of its input this way.
inline void copy_names(const Mesh_data& from, Mesh_data& to) {
  to.patch_names = from.patch_names;
  to.subdomain_names = from.subdomain_names;
  to.patch_bc_codes = from.patch_bc_codes;
}

/// Kind of one field of a solution file (Medit codes 1, 2, 3).
enum class Field_kind : int { scalar = 1, vector = 2, symmetric_tensor = 3 };

/// Number of doubles a field of this kind takes per vertex in 3D.
inline constexpr int field_size(Field_kind k) {
  return k == Field_kind::scalar ? 1 : (k == Field_kind::vector ? 3 : 6);
}

/// One field given at every vertex. Tensors are in Medit order
/// (xx, xy, yy, xz, yz, zz).
struct Field_data {
  std::string name;  // optional (VTU, Gmsh); Medit files have none
  Field_kind kind = Field_kind::scalar;
  std::vector<double> values;  // size = number of vertices * field_size(kind)
};

/// The fields of a solution file, all at vertices.
struct Solution_data {
  std::size_t vertex_count = 0;
  std::vector<Field_data> fields;
};

}  // namespace Anisotropic_remeshing_3

#endif
