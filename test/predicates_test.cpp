// Tests of predicates.h: the sign convention (the one of the Medit files in
// data/), exactness near and at degeneracy, and the floating point volume.
#include <Anisotropic_remeshing_3/predicates.h>

#include <CGAL/Exact_rational.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace ar3 = Anisotropic_remeshing_3;
using Point = std::array<double, 3>;

// Just enough of an ASCII Medit reader to get points and tetrahedra out of
// the files in data/ (the library's reader is tested on its own).
struct Points_and_tets {
  std::vector<Point> points;
  std::vector<std::array<int, 4>> tets;  // 0-based
};

Points_and_tets read_points_and_tets(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  Points_and_tets m;
  std::string word;
  while (in >> word) {
    if (word == "Vertices") {
      std::size_t n = 0;
      in >> n;
      m.points.resize(n);
      int ref = 0;
      for (auto& p : m.points) in >> p[0] >> p[1] >> p[2] >> ref;
    } else if (word == "Tetrahedra") {
      std::size_t n = 0;
      in >> n;
      m.tets.resize(n);
      int ref = 0;
      for (auto& t : m.tets) {
        in >> t[0] >> t[1] >> t[2] >> t[3] >> ref;
        for (int& v : t) --v;
      }
    }
  }
  return m;
}

// The determinant as a naive program computes it (same formula as
// ar3::orientation_determinant, written out again so the test does not
// trust the code under test).
double naive_determinant(const Point& a, const Point& b, const Point& c, const Point& d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}

// The true sign of det[b - a, c - a, d - a] for the doubles given, in
// rational arithmetic (independent of CGAL's filtered predicate).
CGAL::Orientation exact_sign(const Point& a, const Point& b, const Point& c, const Point& d) {
  using Q = CGAL::Exact_rational;
  auto diff = [](const Point& p, const Point& q) {
    return std::array<Q, 3>{Q(p[0]) - Q(q[0]), Q(p[1]) - Q(q[1]), Q(p[2]) - Q(q[2])};
  };
  const auto u = diff(b, a), v = diff(c, a), w = diff(d, a);
  const Q det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                u[2] * (v[0] * w[1] - v[1] * w[0]);
  return det > 0 ? CGAL::POSITIVE : (det < 0 ? CGAL::NEGATIVE : CGAL::ZERO);
}

CGAL::Orientation sign_of(double x) {
  return x > 0 ? CGAL::POSITIVE : (x < 0 ? CGAL::NEGATIVE : CGAL::ZERO);
}

// Points with x, y multiples of 0.1 and z = 1 - x - y computed in floating
// point, kept only when they lie *exactly* on the plane x + y + z = 1 (checked
// in rationals). Any four of them are exactly coplanar, yet their
// coordinates are the unfriendly binary expansions of 0.1, 0.2, ...
std::vector<Point> exact_points_on_plane_x_plus_y_plus_z_equals_1() {
  using Q = CGAL::Exact_rational;
  std::vector<Point> points;
  for (int i = 1; i < 10; ++i)
    for (int j = 1; j < 10; ++j) {
      const double x = 0.1 * i, y = 0.1 * j, z = 1.0 - x - y;
      if (Q(x) + Q(y) + Q(z) == Q(1)) points.push_back({x, y, z});
    }
  return points;
}

TEST(Predicates, UnitTetrahedronIsPositive) {
  const Point o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  EXPECT_EQ(ar3::orientation(o, x, y, z), CGAL::POSITIVE);
  EXPECT_TRUE(ar3::is_positive(o, x, y, z));
  EXPECT_DOUBLE_EQ(ar3::signed_volume(o, x, y, z), 1.0 / 6.0);
  EXPECT_EQ(ar3::orientation_determinant(o, x, y, z), 1.0);
  // Same as CGAL's own call on Epick points: the convention is CGAL's.
  using P = ar3::Kernel_point_3;
  EXPECT_EQ(CGAL::orientation(P(0, 0, 0), P(1, 0, 0), P(0, 1, 0), P(0, 0, 1)), CGAL::POSITIVE);
}

TEST(Predicates, OddPermutationsAreNegativeEvenOnesPositive) {
  const std::array<Point, 4> p{Point{0.1, 0.2, 0.3}, Point{1.7, 0.1, 0.2}, Point{0.3, 1.9, 0.4},
                               Point{0.2, 0.5, 2.3}};
  ASSERT_EQ(ar3::orientation(p[0], p[1], p[2], p[3]), CGAL::POSITIVE);
  const double volume = ar3::signed_volume(p[0], p[1], p[2], p[3]);
  ASSERT_GT(volume, 0.0);
  std::array<int, 4> perm{0, 1, 2, 3};
  do {
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) inversions += perm[i] > perm[j];
    const auto expected = inversions % 2 == 0 ? CGAL::POSITIVE : CGAL::NEGATIVE;
    const Point &a = p[perm[0]], &b = p[perm[1]], &c = p[perm[2]], &d = p[perm[3]];
    EXPECT_EQ(ar3::orientation(a, b, c, d), expected);
    EXPECT_EQ(ar3::is_positive(a, b, c, d), expected == CGAL::POSITIVE);
    EXPECT_NEAR(ar3::signed_volume(a, b, c, d), expected == CGAL::POSITIVE ? volume : -volume,
                1e-14);
  } while (std::next_permutation(perm.begin(), perm.end()));
}

TEST(Predicates, SignedVolumeIsDeterminantOverSix) {
  const Point a{0.3, -1.2, 2.0}, b{2.5, 0.1, 1.9}, c{-0.4, 1.8, 2.2}, d{0.7, 0.3, 4.1};
  EXPECT_DOUBLE_EQ(ar3::signed_volume(a, b, c, d), ar3::orientation_determinant(a, b, c, d) / 6);
  // A 2 x 3 x 4 corner tetrahedron: volume 24 / 6 = 4.
  EXPECT_DOUBLE_EQ(ar3::signed_volume({1, 1, 1}, {3, 1, 1}, {1, 4, 1}, {1, 1, 5}), 4.0);
}

// The convention must be the one under which the Medit files are positive.
TEST(Predicates, MeditFilesInDataArePositive) {
  for (const char* name : {"cube-linear-00.mesh", "cube-cylinder.mesh"}) {
    const auto m = read_points_and_tets(std::string(AR3_DATA_DIR) + "/" + name);
    ASSERT_FALSE(m.tets.empty()) << name;
    std::size_t positive = 0;
    double volume = 0;
    for (const auto& t : m.tets) {
      const Point &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]],
                  &d = m.points[t[3]];
      positive += ar3::orientation(a, b, c, d) == CGAL::POSITIVE;
      EXPECT_GT(ar3::signed_volume(a, b, c, d), 0.0);
      volume += ar3::signed_volume(a, b, c, d);
    }
    EXPECT_EQ(positive, m.tets.size()) << name;
    EXPECT_GT(volume, 0.0) << name;
    if (std::string(name) == "cube-linear-00.mesh") {
      EXPECT_NEAR(volume, 1.0, 1e-12);
    }
  }
}

TEST(Predicates, ExactlyCoplanarPointsWithDecimalCoordinatesAreZero) {
  const auto points = exact_points_on_plane_x_plus_y_plus_z_equals_1();
  ASSERT_GE(points.size(), 12u);
  std::size_t cases = 0, naive_nonzero = 0;
  for (std::size_t i = 0; i < 12; ++i)
    for (std::size_t j = i + 1; j < 12; ++j)
      for (std::size_t k = j + 1; k < 12; ++k)
        for (std::size_t l = k + 1; l < 12; ++l) {
          const Point &a = points[i], &b = points[j], &c = points[k], &d = points[l];
          ASSERT_EQ(exact_sign(a, b, c, d), CGAL::ZERO);  // the construction is right
          EXPECT_EQ(ar3::orientation(a, b, c, d), CGAL::ZERO)
              << "points " << i << " " << j << " " << k << " " << l;
          EXPECT_FALSE(ar3::is_positive(a, b, c, d));
          ++cases;
          naive_nonzero += naive_determinant(a, b, c, d) != 0.0;
        }
  // The test means something: floating point calls many of these non-flat.
  EXPECT_GT(naive_nonzero, 0u) << "out of " << cases;
  std::printf("exactly coplanar: %zu cases, naive determinant nonzero in %zu\n", cases,
              naive_nonzero);
}

// One explicit case, for the reader: all four points lie exactly on
// x + y + z = 1, but the naive determinant is -8.67e-19, i.e. "inverted".
TEST(Predicates, OneExplicitCoplanarCase) {
  const Point a{0.1 * 3, 0.1 * 2, 1.0 - 0.1 * 3 - 0.1 * 2};
  const Point b{0.1 * 3, 0.1 * 3, 1.0 - 0.1 * 3 - 0.1 * 3};
  const Point c{0.1 * 4, 0.1 * 2, 1.0 - 0.1 * 4 - 0.1 * 2};
  const Point d{0.1 * 4, 0.1 * 6, 1.0 - 0.1 * 4 - 0.1 * 6};
  ASSERT_EQ(exact_sign(a, b, c, d), CGAL::ZERO);
  EXPECT_NE(naive_determinant(a, b, c, d), 0.0);
  EXPECT_EQ(ar3::orientation(a, b, c, d), CGAL::ZERO);
}

// Move the fourth point off the plane by one unit in the last place: the
// true determinant is ~1e-19 (relative 1e-17 to 1e-16 of the terms it is made
// of), and floating point gets the sign wrong in many cases. orientation()
// must agree with rational arithmetic every time.
TEST(Predicates, NearlyCoplanarSignIsExact) {
  const auto points = exact_points_on_plane_x_plus_y_plus_z_equals_1();
  std::size_t cases = 0, naive_wrong = 0;
  for (std::size_t i = 0; i < 12; ++i)
    for (std::size_t j = i + 1; j < 12; ++j)
      for (std::size_t k = j + 1; k < 12; ++k)
        for (std::size_t l = k + 1; l < 12; ++l)
          for (double direction : {+INFINITY, -INFINITY}) {
            const Point &a = points[i], &b = points[j], &c = points[k];
            const Point d{points[l][0], points[l][1], std::nextafter(points[l][2], direction)};
            const CGAL::Orientation truth = exact_sign(a, b, c, d);
            EXPECT_EQ(ar3::orientation(a, b, c, d), truth);
            ++cases;
            naive_wrong += sign_of(naive_determinant(a, b, c, d)) != truth;
          }
  EXPECT_GT(naive_wrong, 0u) << "out of " << cases;
  std::printf("nearly coplanar: %zu cases, naive sign wrong in %zu\n", cases, naive_wrong);
}

}  // namespace
