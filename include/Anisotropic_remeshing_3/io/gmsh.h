// Anisotropic_remeshing_3 — Gmsh MSH 4.1 files, ASCII and binary.
//
// What a .msh file carries here:
//   - points: coordinates (bit-exact in binary; ASCII prints the shortest
//     text that reads back to the same double);
//   - tetrahedra, prisms (type 6, Gmsh's node order: nodes 0 1 2 a triangle
//     whose normal points towards nodes 3 4 5), triangles and edges with
//     their reference: an element's
//     reference is the first physical tag of its entity, or the entity tag
//     when the entity has no physical tag (or there is no $Entities section);
//   - corners, as point elements (type 15); a corner's point entity carries
//     the vertex reference as its physical tag, so corner vertices keep their
//     reference; other vertex references are not carried (read as 0).
// Not carried (lost when going through Gmsh): ridges, required vertices,
// edges and triangles, and the references of non-corner vertices.
//
// Reading: $MeshFormat (4.1 only), $PhysicalNames (surface names become
// Mesh_data::patch_names, volume names subdomain_names; writing puts those
// of the refs in use back, names holding a quote or a new line left out),
// $Entities, $Nodes (node tags may be sparse and unordered: they are mapped
// to 0-based indices in file order), $Elements (types 4 tetrahedron,
// 6 prism, 2 triangle, 1 line, 15 point; other types are skipped). Any other section
// is skipped up to its $End line, as the format asks.
// Writing: one entity per distinct reference in each dimension (each with
// that reference as its single physical tag, so references round-trip) and
// one point entity per corner; elements keep their order (one block per run
// of equal references). All nodes go in one block.
//
// Reading is in io/gmsh_reader.h, writing in io/gmsh_writer.h; this header
// includes both.
#ifndef ANISOTROPIC_REMESHING_3_IO_GMSH_H
#define ANISOTROPIC_REMESHING_3_IO_GMSH_H

#include <Anisotropic_remeshing_3/io/gmsh_reader.h>
#include <Anisotropic_remeshing_3/io/gmsh_writer.h>

#endif
