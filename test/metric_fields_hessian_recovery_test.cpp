// Tests of metric_fields/hessian_recovery.h: exactness on quadratics,
// convergence on a smooth field, boundary vertices, bad input.
#include <Anisotropic_remeshing_3/metric_fields/hessian_recovery.h>

#include "jittered_cube_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace Anisotropic_remeshing_3;

namespace {

using ar3_test::cube_mesh;


Vector_3 point(const Mesh_data& m, Index v) { return {m.points[v][0], m.points[v][1], m.points[v][2]}; }

// u = sin(2x) cos(3y) e^z and its Hessian.
double smooth_field(const Vector_3& x) { return std::sin(2 * x[0]) * std::cos(3 * x[1]) * std::exp(x[2]); }
Matrix_3 smooth_hessian(const Vector_3& x) {
  const double s2 = std::sin(2 * x[0]), c2 = std::cos(2 * x[0]), c3 = std::cos(3 * x[1]), s3 = std::sin(3 * x[1]),
               e = std::exp(x[2]);
  Matrix_3 h;
  h << -4 * s2 * c3 * e, -6 * c2 * s3 * e, 2 * c2 * c3 * e,  //
      -6 * c2 * s3 * e, -9 * s2 * c3 * e, -3 * s2 * s3 * e,  //
      2 * c2 * c3 * e, -3 * s2 * s3 * e, s2 * c3 * e;
  return h;
}

struct Errors {
  double interior_rms = 0, boundary_rms = 0;
};

Errors hessian_errors(int n, double jitter, Hessian_method method) {
  const Mesh_data m = cube_mesh(n, jitter);
  std::vector<double> u;
  for (Index v = 0; v < m.points.size(); ++v) u.push_back(smooth_field(point(m, v)));
  const Vertex_adjacency adj = Vertex_adjacency::build(m);
  const std::vector<Symmetric_3> h = recover_hessian(m, u, method);
  double si = 0, sb = 0;
  int ni = 0, nb = 0;
  for (Index v = 0; v < m.points.size(); ++v) {
    const double e = (h[v].matrix() - smooth_hessian(point(m, v))).squaredNorm();
    if (adj.on_boundary[v])
      sb += e, ++nb;
    else
      si += e, ++ni;
  }
  return {std::sqrt(si / ni), std::sqrt(sb / nb)};
}

double rate(double e_coarse, double e_fine, double refinement) { return std::log(e_coarse / e_fine) / std::log(refinement); }

}  // namespace

TEST(HessianRecovery, AdjacencyOfTheCubeMesh) {
  const Mesh_data m = cube_mesh(3, 0.0);
  const Vertex_adjacency adj = Vertex_adjacency::build(m);
  int boundary = 0;
  for (Index v = 0; v < m.points.size(); ++v) {
    boundary += adj.on_boundary[v];
    if (!adj.on_boundary[v]) {
      EXPECT_EQ(adj.neighbors_of(v).size(), 14u);  // Kuhn (Freudenthal) split: 14 edges per interior vertex
      EXPECT_EQ(adj.tets_of(v).size(), 24u);
    }
  }
  EXPECT_EQ(boundary, 64 - 8);
}

TEST(HessianRecovery, LeastSquaresIsExactOnQuadratics) {
  const Mesh_data m = cube_mesh(5, 0.2, 7);
  Matrix_3 a;
  a << 1.5, -0.7, 0.3, -0.7, -2.0, 0.9, 0.3, 0.9, 0.4;
  const Vector_3 b(0.3, -1.1, 2.0);
  std::vector<double> u;
  for (Index v = 0; v < m.points.size(); ++v) {
    const Vector_3 x = point(m, v);
    u.push_back(3.0 + b.dot(x) + 0.5 * x.dot(a * x));
  }
  const Vertex_adjacency adj = Vertex_adjacency::build(m);
  const std::vector<Symmetric_3> h = recover_hessian(m, u, Hessian_method::least_squares);
  for (Index v = 0; v < m.points.size(); ++v) {
    const double e = (h[v].matrix() - a).norm() / a.norm();
    if (!adj.on_boundary[v]) {
      EXPECT_LT(e, 1e-8) << "interior vertex " << v;
    } else {
      EXPECT_LT(e, 1e-7) << "boundary vertex " << v;  // full-rank 2-ring fit: exact as well
    }
  }
}

TEST(HessianRecovery, DoubleL2ProjectionIsExactOnQuadraticsOnTheSymmetricMesh) {
  // Unjittered Kuhn mesh: every interior ball is centrally symmetric, so the
  // O(h) errors of the tet gradients cancel; vertices two layers in see only
  // interior (exact) gradients.
  const Mesh_data m = cube_mesh(6, 0.0);
  std::vector<double> u;
  for (Index v = 0; v < m.points.size(); ++v) {
    const Vector_3 x = point(m, v);
    u.push_back(x[0] * x[0] - 2 * x[1] * x[2] + 0.5 * x[2] * x[2]);
  }
  Matrix_3 a;
  a << 2, 0, 0, 0, 0, -2, 0, -2, 1;
  const std::vector<Symmetric_3> h = recover_hessian(m, u, Hessian_method::double_l2_projection);
  for (Index v = 0; v < m.points.size(); ++v) {
    const Vector_3 x = point(m, v);
    const bool deep = x.minCoeff() > 1.5 / 6 && x.maxCoeff() < 1 - 1.5 / 6;
    if (deep) {
      EXPECT_LT((h[v].matrix() - a).norm(), 1e-9) << v;
    }
  }
}

// Least squares on meshes jittered by ±0.2 h: interior and boundary RMS
// errors fall as O(h) (measured rates 1.1 and 1.0 for n = 6, 12, 24).
TEST(HessianRecovery, LeastSquaresConvergesAtFirstOrder) {
  const Errors e6 = hessian_errors(6, 0.2, Hessian_method::least_squares);
  const Errors e12 = hessian_errors(12, 0.2, Hessian_method::least_squares);
  const Errors e24 = hessian_errors(24, 0.2, Hessian_method::least_squares);
  std::printf("least squares: interior RMS %.4g %.4g %.4g, boundary RMS %.4g %.4g %.4g\n", e6.interior_rms,
              e12.interior_rms, e24.interior_rms, e6.boundary_rms, e12.boundary_rms, e24.boundary_rms);
  EXPECT_GT(rate(e6.interior_rms, e12.interior_rms, 2), 0.9);
  EXPECT_GT(rate(e12.interior_rms, e24.interior_rms, 2), 0.9);
  EXPECT_GT(rate(e6.boundary_rms, e24.boundary_rms, 4), 0.9);
  EXPECT_LT(e24.interior_rms, 0.5);  // |H| is up to ~25 here
}

// The double L2 projection is only consistent on (asymptotically) symmetric
// balls: on meshes jittered by a fixed fraction of h its pointwise error
// stalls at O(jitter) (measured RMS 2.3, 1.2, 0.97 for n = 6, 12, 24 at
// ±0.2 h). With the jitter shrinking like h (±0.2·(6/n)·h) it converges:
// measured interior rate 1.5, boundary rate 0.95. Asserted: > 1.2 and > 0.8.
TEST(HessianRecovery, DoubleL2ProjectionConvergesOnAsymptoticallyRegularMeshes) {
  const Errors e6 = hessian_errors(6, 0.2, Hessian_method::double_l2_projection);
  const Errors e12 = hessian_errors(12, 0.1, Hessian_method::double_l2_projection);
  const Errors e24 = hessian_errors(24, 0.05, Hessian_method::double_l2_projection);
  std::printf("double L2 projection: interior RMS %.4g %.4g %.4g, boundary RMS %.4g %.4g %.4g\n", e6.interior_rms,
              e12.interior_rms, e24.interior_rms, e6.boundary_rms, e12.boundary_rms, e24.boundary_rms);
  EXPECT_GT(rate(e6.interior_rms, e12.interior_rms, 2), 1.2);
  EXPECT_GT(rate(e12.interior_rms, e24.interior_rms, 2), 1.2);
  EXPECT_GT(rate(e6.boundary_rms, e24.boundary_rms, 4), 0.8);
  // Fixed jitter: bounded, not growing.
  const Errors f24 = hessian_errors(24, 0.2, Hessian_method::double_l2_projection);
  EXPECT_LT(f24.interior_rms, e6.interior_rms);
}

TEST(HessianRecovery, BoundaryVerticesAreNotLeftAtZero) {
  const Mesh_data m = cube_mesh(4, 0.2);
  std::vector<double> u;
  for (Index v = 0; v < m.points.size(); ++v) {
    const Vector_3 x = point(m, v);
    u.push_back(x.squaredNorm());
  }
  const Vertex_adjacency adj = Vertex_adjacency::build(m);
  for (Hessian_method method : {Hessian_method::least_squares, Hessian_method::double_l2_projection}) {
    const std::vector<Symmetric_3> h = recover_hessian(m, u, method);
    for (Index v = 0; v < m.points.size(); ++v) {
      if (!adj.on_boundary[v]) continue;
      // u = |x|²: H = 2 I everywhere; allow the double projection's O(jitter) error.
      EXPECT_NEAR(h[v].xx(), 2.0, 0.5) << v;
      EXPECT_NEAR(h[v].zz(), 2.0, 0.5) << v;
      EXPECT_NEAR(h[v].xy(), 0.0, 0.5) << v;
    }
  }
}

TEST(HessianRecovery, BadInputIsAnError) {
  const Mesh_data m = cube_mesh(2, 0.0);
  std::vector<double> u(m.points.size(), 1.0);
  std::vector<double> short_u(u.begin(), u.end() - 1);
  EXPECT_THROW(recover_hessian(m, short_u), Error);
  u[2] = std::nan("");
  try {
    recover_hessian(m, u);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3"), std::string::npos) << e.what();
  }
}

TEST(HessianRecovery, ConstantFieldHasZeroHessian) {
  const Mesh_data m = cube_mesh(3, 0.2);
  const std::vector<double> u(m.points.size(), 4.0);
  for (Hessian_method method : {Hessian_method::least_squares, Hessian_method::double_l2_projection})
    for (const Symmetric_3& h : recover_hessian(m, u, method))
      for (double c : h.c) EXPECT_NEAR(c, 0.0, 1e-9);
}
