// Anisotropic_remeshing_3 — the geometric predicates every part of the library
// shares, so that "is this tetrahedron valid" has one answer everywhere.
//
// Sign convention (the one of the whole library)
// ----------------------------------------------
// A tetrahedron (a, b, c, d) is *positive* when
//     det[b - a, c - a, d - a] > 0,
// that is when d lies on the side of the plane (a, b, c) from which a, b, c
// are seen counterclockwise. This is exactly CGAL::orientation(a, b, c, d) ==
// CGAL::POSITIVE (e.g. (origin, e_x, e_y, e_z) is positive), and it is the
// convention of the Medit files: every tetrahedron of data/cube-linear-00.mesh
// and data/cube-cylinder.mesh is positive under it (checked by
// test/predicates_test.cpp).
//
// orientation() and is_positive() are exact (the only orientation predicate of
// the library: the operators' context and the CGAL backend call it too): they use the filtered predicate
// of CGAL::Exact_predicates_inexact_constructions_kernel (a fast floating
// point evaluation with a certified error bound, falling back to exact
// arithmetic only when that bound cannot decide), so nearly flat tetrahedra
// get the right answer and exactly flat ones get ZERO. signed_volume() is
// plain floating point: use it for measures (volumes, qualities), never to
// decide validity — near degeneracy its sign can be wrong.
#ifndef ANISOTROPIC_REMESHING_3_PREDICATES_H
#define ANISOTROPIC_REMESHING_3_PREDICATES_H

#include <Anisotropic_remeshing_3/Metric_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>

namespace Anisotropic_remeshing_3 {

/// The kernel whose predicates the library trusts (exact, filtered).
using Exact_predicates_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Kernel_point_3 = Exact_predicates_kernel::Point_3;

/// A point as Mesh_data stores it, as a CGAL point (no rounding: both hold doubles).
inline Kernel_point_3 to_kernel_point(const std::array<double, 3>& p) {
  return Kernel_point_3(p[0], p[1], p[2]);
}

/// Exact orientation of the tetrahedron (a, b, c, d): POSITIVE, NEGATIVE or
/// ZERO (flat), in the library's convention (see the top of this file).
/// The coordinates must be finite.
inline CGAL::Orientation orientation(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                     const std::array<double, 3>& c, const std::array<double, 3>& d) {
  return CGAL::orientation(to_kernel_point(a), to_kernel_point(b), to_kernel_point(c),
                           to_kernel_point(d));
}

/// The same predicate on points as the engine holds them (Vector_3): the
/// same kernel, the same doubles, so the same answer.
inline CGAL::Orientation orientation(const Vector_3& a, const Vector_3& b, const Vector_3& c, const Vector_3& d) {
  return CGAL::orientation(Kernel_point_3(a[0], a[1], a[2]), Kernel_point_3(b[0], b[1], b[2]),
                           Kernel_point_3(c[0], c[1], c[2]), Kernel_point_3(d[0], d[1], d[2]));
}

/// True iff (a, b, c, d) is strictly positive, exactly (a flat tetrahedron is not).
inline bool is_positive(const std::array<double, 3>& a, const std::array<double, 3>& b,
                        const std::array<double, 3>& c, const std::array<double, 3>& d) {
  return orientation(a, b, c, d) == CGAL::POSITIVE;
}

/// det[b - a, c - a, d - a] in floating point: six times the signed volume.
/// Kept separate from signed_volume() so sums of volumes can divide by 6
/// once at the end (a unit cube cut into tetrahedra then sums to exactly 1).
inline double orientation_determinant(const std::array<double, 3>& a,
                                      const std::array<double, 3>& b,
                                      const std::array<double, 3>& c,
                                      const std::array<double, 3>& d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}

/// Signed volume of (a, b, c, d) in floating point: det[b - a, c - a, d - a] / 6,
/// positive for positive tetrahedra (up to rounding near degeneracy).
inline double signed_volume(const std::array<double, 3>& a, const std::array<double, 3>& b,
                            const std::array<double, 3>& c, const std::array<double, 3>& d) {
  return orientation_determinant(a, b, c, d) / 6.0;
}

}  // namespace Anisotropic_remeshing_3

#endif
