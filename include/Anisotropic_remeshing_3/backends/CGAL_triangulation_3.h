// Anisotropic_remeshing_3 — the CGAL backend: a model of Remeshable_mesh_3
// over a CGAL Triangulation_3 whose cells carry a subdomain index, adapted in
// place.
//
//   CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K> tr = ...;
//   ar3::Triangulation_3_mesh<decltype(tr)> mesh(tr);
//   ar3::adapt(mesh, field);                      // tr is the adapted mesh
//
//   C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria);
//   ar3::Mesh_complex_3_mesh<C3t3> mesh(c3t3);    // the same, plus the complex
//   ar3::adapt(mesh, field);                      // (features, counts) kept in sync
//
// The domain is the set of finite cells of non-default subdomain index (not
// 0); its boundary is the set of facets between cells of different indices
// (the infinite cells count as index 0). Cells of index 0 inside the convex
// hull and the infinite cells are the *exterior*: they are not remeshed, but
// they follow every change of the domain boundary, so the triangulation is a
// valid CGAL triangulation after every operation:
// - splitting a boundary edge splits the exterior cells around it too;
// - collapsing a boundary vertex re-attaches its exterior cells as well
//   (refused unless the link condition holds in the whole triangulation and
//   every re-attached finite exterior cell stays positive);
// - moving a boundary vertex is refused if a finite exterior cell would not
//   stay positive.
// The operators ask through the optional members accepts_cavity(),
// cavity_committed() and accepts_move() (doc/concepts.md).
//
// Indices. Domain vertices and cells are named by 32-bit indices, kept in side
// tables (handle, point, class, incident cell; the 4 vertex indices, 4
// neighbour indices, 4 patch ids and the subdomain of each cell) that mirror
// the triangulation: every add_tet()/remove_tet()/set_neighbor() creates,
// deletes or links a CGAL cell at once (tds().create_cell, delete_cell,
// Cell::set_neighbor), every add_vertex()/set_point() a CGAL vertex. The
// operators read the side tables only (no handle chasing, no hashing).
// compact() drops dead slots and writes what is not mirrored at once: the
// surface patch index of each boundary facet (both sides) and the vertex
// dimension (3 interior, 2 surface, 1 ridge, 0 corner).
//
// Patch ids. A facet's Surface_patch_index becomes the integer patch id (the
// value itself when the index is an integer, else the order of first
// appearance, from 1); boundary facets without one get patches derived as
// classify_boundary() derives them (connected regions between ridges), written back as
// the integer (integral index types) or as the pair of subdomain indices
// (std::pair, as Mesh_3's labeled domains use). Vertex classes and ridges are
// derived from the boundary by classify_boundary() (boundary_classification.h), plus the given
// features (for a C3t3: its edges and corners in complex).
//
// Split by job: backends/CGAL_triangulation_3_mesh.h (the adaptor),
// backends/CGAL_mesh_complex_3_mesh.h (over a Mesh_3 complex),
// backends/CGAL_triangulation_3_conversion.h (records to and from a
// triangulation, its check). This header includes them all.
#ifndef ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_TRIANGULATION_3_H
#define ANISOTROPIC_REMESHING_3_BACKENDS_CGAL_TRIANGULATION_3_H

#include <Anisotropic_remeshing_3/backends/CGAL_mesh_complex_3_mesh.h>
#include <Anisotropic_remeshing_3/backends/CGAL_triangulation_3_conversion.h>
#include <Anisotropic_remeshing_3/backends/CGAL_triangulation_3_mesh.h>

#endif
