// Anisotropic_remeshing_3 — a CAD model (STEP, IGES, BRep, read by
// OpenCASCADE) as the true geometry of the boundary (issue "CAD geometry").
//
// The umbrella of the CAD headers, one job each (doc/cad.md):
//   - geometry/cad_reader.h: reading STEP, IGES and BRep files
//     (read_cad_shape; OpenCASCADE's messages and exceptions turned into
//     Error with the file's name), Cad_location;
//   - geometry/cad_model_3.h: the model (Cad_model_3): its faces, edges and
//     vertices numbered as OpenCASCADE's TopExp::MapShapes does; projections
//     onto faces (closed forms for the elementary surfaces, a warm-started
//     local search otherwise; trimmed by the face's trim polygon), edges and
//     vertices; principal curvatures (geometry/cad_curve_projection.h: the
//     closest point of an edge's curve, in closed form for lines and circles);
//   - geometry/cad_association.h: the association of a mesh's boundary
//     patches, ridges and corners with the model's faces, edges and vertices
//     by distance (Cad_geometry_3, a model of Surface_geometry_3);
//   - geometry/cad_side_file.h: the association side file (write, parse).
//
// Errors are Error with the file's name; OpenCASCADE's exceptions
// (Standard_Failure) are caught and their message passed on. Not thread safe:
// the surface evaluators of OpenCASCADE keep caches (the engine is serial).
//
// Needs OpenCASCADE: include it only when AR3_HAVE_OCCT is defined (link the
// ar3_occt target of CMakeLists.txt). OpenCASCADE defines a function-like
// macro Handle(T) that breaks CGAL headers read after it: cad_reader.h
// includes the CGAL headers the library uses first; include any other CGAL
// header before these.
#ifndef ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_GEOMETRY_3_H
#define ANISOTROPIC_REMESHING_3_GEOMETRY_CAD_GEOMETRY_3_H

#include <Anisotropic_remeshing_3/geometry/cad_reader.h>
#include <Anisotropic_remeshing_3/geometry/cad_model_3.h>
#include <Anisotropic_remeshing_3/geometry/cad_association.h>
#include <Anisotropic_remeshing_3/geometry/cad_side_file.h>

#endif
