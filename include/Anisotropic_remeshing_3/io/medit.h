// Anisotropic_remeshing_3 — Medit mesh and solution files.
//
//   .mesh  / .meshb : ASCII / binary mesh     (read_medit_mesh, write_medit_mesh)
//   .sol   / .solb  : ASCII / binary solution (read_medit_solution, write_medit_solution)
//
// What a Medit file carries, all of it round-trips through Mesh_data:
// vertices with a reference, edges, triangles, tetrahedra and prisms
// (Prisms, code 9) each with a reference, Corners and RequiredVertices (vertex lists), Ridges and
// RequiredEdges (edge lists), RequiredTriangles (a triangle list). Sections we
// do not model (Normals, Quadrilaterals, Hexahedra, VerticesOnGeometric...)
// are skipped on reading; the binary reader skips them through the position
// of the next keyword that every binary record carries.
//
// Binary layout (facts of the format as libMeshb writes it): int32 code 1
// (tells the byte order), int32 version, then records "int32 keyword code,
// position of the next record, content". Version 1: float32 reals, int32
// integers and positions; 2: float64 reals; 3: float64 reals and int64
// positions; 4: float64 reals, int64 integers (counts, indices, references)
// and positions. The Dimension record holds one int32 in every version; the
// solution header (number of fields, their types) is int32 in every version.
//
// Readers reject bad input with an Error naming the file, the line (ASCII) or
// byte offset (binary) and what was expected. They do not judge topology nor
// metric positivity: validity.h and the metric fields do that.
//
//
// The format is split by job: io/medit_mesh.h (meshes), io/medit_solution.h
// (solutions), io/medit_format.h (what both share: keyword codes, records,
// the binary version), on the readers' shared scanners (io/scanners.h) and
// checks (io/mesh_checks.h). This header includes them all, so includers of
// io/medit.h keep working.
#ifndef ANISOTROPIC_REMESHING_3_IO_MEDIT_H
#define ANISOTROPIC_REMESHING_3_IO_MEDIT_H

#include <Anisotropic_remeshing_3/io/medit_format.h>
#include <Anisotropic_remeshing_3/io/medit_mesh.h>
#include <Anisotropic_remeshing_3/io/medit_solution.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>
#include <Anisotropic_remeshing_3/io/scanners.h>

#endif
