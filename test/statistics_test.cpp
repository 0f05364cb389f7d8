// Tests of statistics.h: the UGAWG measures against published numbers for
// the cube-linear-00 benchmark mesh, against brute-force recomputation, and
// the consistency of counts, histograms, text and JSON.
#include <Anisotropic_remeshing_3/io/medit.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/statistics.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;
using ar3::Mesh_data;
using ar3::Mesh_statistics;
using ar3::Metric_3;
using ar3::Vector_3;

namespace {

Mesh_data read_cube_linear_00() { return ar3::io::read_medit_mesh(AR3_DATA_DIR "/cube-linear-00.mesh"); }

std::vector<Metric_3> metrics_at_vertices(const Mesh_data& mesh, Metric_3 (*field)(const Vector_3&)) {
  std::vector<Metric_3> m;
  for (const auto& p : mesh.points) m.push_back(field(Vector_3(p[0], p[1], p[2])));
  return m;
}

/// One regular tetrahedron of edge 1, positively oriented.
Mesh_data regular_unit_tet_mesh() {
  Mesh_data mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2.0, 0}, {0.5, std::sqrt(3.0) / 6.0, std::sqrt(2.0 / 3.0)}};
  mesh.tetrahedra = {{0, 1, 2, 3}};
  mesh.tetrahedron_refs = {1};
  return mesh;
}

template <std::size_t N>
std::size_t sum(const std::array<std::size_t, N>& a) {
  return std::accumulate(a.begin(), a.end(), std::size_t(0));
}

void expect_consistent_counts(const Mesh_statistics& s) {
  EXPECT_EQ(sum(s.quality_histogram) + s.quality_negative + s.quality_undefined, s.tets);
  EXPECT_EQ(sum(s.length_histogram) + s.length_undefined, s.edges);
  EXPECT_EQ(s.edges_short + s.edges_unit + s.edges_long + s.length_undefined, s.edges);
  std::size_t sub_tets = 0;
  double sub_volume = 0.0;
  for (const auto& d : s.subdomains) sub_tets += d.tets, sub_volume += d.volume;
  EXPECT_EQ(sub_tets, s.tets);
  EXPECT_NEAR(sub_volume, s.volume, 1e-12 * std::max(1.0, std::abs(s.volume)));
  EXPECT_LE(s.quality_min, s.quality_mean);
  EXPECT_LE(s.quality_mean, s.quality_max);
  EXPECT_LE(s.length_min, s.length_mean);
  EXPECT_LE(s.length_mean, s.length_max);
}

// ---- A small JSON validator (RFC 8259 grammar), enough to say "it parses" ----

class Json_checker {
 public:
  explicit Json_checker(std::string text) : s_(std::move(text)) {}
  /// True when the whole text is one JSON value; collects object keys.
  bool valid() {
    skip();
    if (!value()) return false;
    skip();
    return i_ == s_.size();
  }
  const std::multiset<std::string>& keys() const { return keys_; }

 private:
  bool value() {
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return string(nullptr);
    if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) return number();
    return literal("true") || literal("false") || literal("null");
  }
  bool object() {
    ++i_;
    skip();
    if (peek('}')) return ++i_, true;
    for (;;) {
      skip();
      std::string key;
      if (!string(&key)) return false;
      keys_.insert(key);
      skip();
      if (!peek(':')) return false;
      ++i_;
      skip();
      if (!value()) return false;
      skip();
      if (peek(',')) {
        ++i_;
        continue;
      }
      if (peek('}')) return ++i_, true;
      return false;
    }
  }
  bool array() {
    ++i_;
    skip();
    if (peek(']')) return ++i_, true;
    for (;;) {
      skip();
      if (!value()) return false;
      skip();
      if (peek(',')) {
        ++i_;
        continue;
      }
      if (peek(']')) return ++i_, true;
      return false;
    }
  }
  bool string(std::string* out) {
    if (!peek('"')) return false;
    ++i_;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (static_cast<unsigned char>(s_[i_]) < 0x20) return false;
      if (s_[i_] == '\\') ++i_;
      if (out) *out += s_[i_];
      ++i_;
    }
    if (i_ >= s_.size()) return false;
    ++i_;
    return true;
  }
  bool number() {
    const std::size_t start = i_;
    if (peek('-')) ++i_;
    if (peek('0')) {
      ++i_;
    } else if (!digits()) {
      return false;
    }
    if (peek('.')) {
      ++i_;
      if (!digits()) return false;
    }
    if (peek('e') || peek('E')) {
      ++i_;
      if (peek('+') || peek('-')) ++i_;
      if (!digits()) return false;
    }
    return i_ > start;
  }
  bool digits() {
    const std::size_t start = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ > start;
  }
  bool literal(const char* word) {
    const std::string w = word;
    if (s_.compare(i_, w.size(), w) != 0) return false;
    i_ += w.size();
    return true;
  }
  bool peek(char c) const { return i_ < s_.size() && s_[i_] == c; }
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }

  std::string s_;
  std::size_t i_ = 0;
  std::multiset<std::string> keys_;
};

}  // namespace

// ---- ugawg_edge_length ----------------------------------------------------------

TEST(UgawgEdgeLength, AbsoluteSwitchTolerance) {
  // |la − lb| > 1e-3: the closed form of eq. 1.
  EXPECT_DOUBLE_EQ(ar3::ugawg_edge_length(3.0, 1.0), 2.0 / std::log(3.0));
  EXPECT_EQ(ar3::ugawg_edge_length(100.0, 100.002), (100.0 - 100.002) / std::log(100.0 / 100.002));
  EXPECT_NEAR(ar3::ugawg_edge_length(100.0, 100.002), 100.001, 1e-8);
  // |la − lb| ≤ 1e-3, however large relatively: the mean (1.5e-3 vs 1e-3 here,
  // where a relative test would use the closed form).
  EXPECT_EQ(ar3::ugawg_edge_length(1e-3, 1.9e-3), 0.5 * (1e-3 + 1.9e-3));
  EXPECT_EQ(ar3::ugawg_edge_length(0.7, 0.7009), 0.5 * (0.7 + 0.7009));
  EXPECT_EQ(ar3::ugawg_edge_length(2.0, 2.0), 2.0);
  // Symmetric and continuous at the switch (the two branches differ by ~δ²/12).
  // (the closed form loses eps/δ ≈ 2e-13 relative in ln(la/lb) this close to the switch)
  EXPECT_NEAR(ar3::ugawg_edge_length(1.0, 1.0011), ar3::ugawg_edge_length(1.0011, 1.0), 1e-12);
  EXPECT_NEAR(ar3::ugawg_edge_length(1.0, 1.0011), 1.00055, 2e-7);
  // Degenerate ends take the mean rather than dividing by ln 0.
  EXPECT_EQ(ar3::ugawg_edge_length(0.0, 2.0), 1.0);
}

// ---- The UGAWG cube-linear-00 benchmark mesh ------------------------------------

TEST(Statistics, CubeLinear00MatchesPublishedNumbers) {
  const Mesh_data mesh = read_cube_linear_00();
  const std::vector<Metric_3> metrics = metrics_at_vertices(mesh, &ar3::ugawg::linear);
  const Mesh_statistics s = ar3::compute_statistics(mesh, metrics);
  EXPECT_EQ(s.vertices, 64u);
  EXPECT_EQ(s.tets, 162u);
  EXPECT_EQ(s.edges, 279u);
  EXPECT_EQ(s.edges_unit, 0u);  // none in [1/√2, √2]
  EXPECT_EQ(s.unit_share, 0.0);
  EXPECT_NEAR(s.quality_mean, 0.443, 5e-4);
  EXPECT_EQ(s.inverted_tets, 0u);
  EXPECT_EQ(s.quality_negative, 0u);
  EXPECT_NEAR(s.volume, 1.0, 1e-12);
  ASSERT_EQ(s.subdomains.size(), 1u);
  EXPECT_EQ(s.subdomains[0].tets, 162u);
  expect_consistent_counts(s);
  // The grid spacing is 1/3 and every size of the linear metric is ≤ 0.1:
  // every edge is long (measured: lengths 3.33 to 10.88, mean 6.0).
  EXPECT_EQ(s.edges_long, 279u);
  EXPECT_NEAR(s.length_min, 10.0 / 3.0, 1e-12);  // an x or y edge, h = 0.1
}

TEST(Statistics, CubeLinear00AgreesWithBruteForce) {
  const Mesh_data mesh = read_cube_linear_00();
  const std::vector<Metric_3> metrics = metrics_at_vertices(mesh, &ar3::ugawg::linear);
  const Mesh_statistics s = ar3::compute_statistics(mesh, metrics);

  // Distinct edges through a std::set of ordered pairs.
  std::set<std::pair<ar3::Index, ar3::Index>> edges;
  for (const auto& t : mesh.tetrahedra)
    for (const auto& ev : ar3::tet_edge_vertices) edges.insert(std::minmax(t[ev[0]], t[ev[1]]));
  ASSERT_EQ(edges.size(), s.edges);
  double length_sum = 0.0, lmin = 1e300, lmax = -1e300;
  std::size_t unit = 0, shorter = 0;
  for (auto [a, b] : edges) {
    const Vector_3 pa(mesh.points[a][0], mesh.points[a][1], mesh.points[a][2]);
    const Vector_3 pb(mesh.points[b][0], mesh.points[b][1], mesh.points[b][2]);
    const double l = ar3::ugawg_edge_length(metrics[a].length(pb - pa), metrics[b].length(pb - pa));
    length_sum += l, lmin = std::min(lmin, l), lmax = std::max(lmax, l);
    if (l < 1.0 / std::sqrt(2.0)) ++shorter;
    else if (l <= std::sqrt(2.0)) ++unit;
  }
  EXPECT_NEAR(s.length_mean, length_sum / edges.size(), 1e-12 * s.length_mean);
  EXPECT_EQ(s.length_min, lmin);
  EXPECT_EQ(s.length_max, lmax);
  EXPECT_EQ(s.edges_short, shorter);
  EXPECT_EQ(s.edges_unit, unit);

  // Qualities through ugawg_quality of Metric_3.h, tet by tet.
  const std::vector<double> q = ar3::ugawg_tet_qualities(mesh, metrics);
  ASSERT_EQ(q.size(), mesh.tetrahedra.size());
  double quality_sum = 0.0, volume = 0.0;
  for (std::size_t k = 0; k < mesh.tetrahedra.size(); ++k) {
    std::array<Vector_3, 4> p;
    std::array<Metric_3, 4> m;
    for (int i = 0; i < 4; ++i) {
      const auto v = mesh.tetrahedra[k][i];
      p[i] = Vector_3(mesh.points[v][0], mesh.points[v][1], mesh.points[v][2]);
      m[i] = metrics[v];
    }
    EXPECT_EQ(q[k], ar3::ugawg_quality(p, m));
    quality_sum += q[k];
    volume += ar3::tet_volume(p[0], p[1], p[2], p[3]);
  }
  EXPECT_NEAR(s.quality_mean, quality_sum / q.size(), 1e-14);
  EXPECT_EQ(s.quality_min, *std::min_element(q.begin(), q.end()));
  EXPECT_EQ(s.quality_max, *std::max_element(q.begin(), q.end()));
  EXPECT_NEAR(s.volume, volume, 1e-14);
}

// ---- Small meshes with known answers --------------------------------------------

TEST(Statistics, RegularUnitTetIsPerfect) {
  const Mesh_data mesh = regular_unit_tet_mesh();
  const std::vector<Metric_3> metrics(4, Metric_3());
  const Mesh_statistics s = ar3::compute_statistics(mesh, metrics);
  EXPECT_EQ(s.vertices, 4u);
  EXPECT_EQ(s.tets, 1u);
  EXPECT_EQ(s.edges, 6u);
  EXPECT_NEAR(s.quality_min, 1.0, 1e-14);
  EXPECT_NEAR(s.quality_mean, 1.0, 1e-14);
  EXPECT_NEAR(s.quality_max, 1.0, 1e-14);
  EXPECT_EQ(s.quality_histogram[9], 1u);  // [0.9, 1]
  EXPECT_EQ(s.edges_unit, 6u);
  EXPECT_EQ(s.unit_share, 1.0);
  EXPECT_NEAR(s.length_min, 1.0, 1e-15);
  EXPECT_NEAR(s.length_max, 1.0, 1e-15);
  EXPECT_EQ(s.length_histogram[3], 6u);  // [0.9, 1.2)
  EXPECT_NEAR(s.volume, 1.0 / (6.0 * std::sqrt(2.0)), 1e-16);
  EXPECT_NEAR(s.metric_volume, s.volume, 1e-16);
  ASSERT_EQ(s.subdomains.size(), 1u);
  EXPECT_EQ(s.subdomains[0].ref, 1);
  expect_consistent_counts(s);

  // The same tet, 100 times smaller, in an isotropic metric of size 0.01:
  // still unit and regular.
  Mesh_data small = mesh;
  for (auto& p : small.points)
    for (double& x : p) x *= 0.01;
  const Mesh_statistics t = ar3::compute_statistics(small, std::vector<Metric_3>(4, Metric_3::isotropic(0.01)));
  EXPECT_NEAR(t.quality_mean, 1.0, 1e-13);
  EXPECT_EQ(t.edges_unit, 6u);
}

TEST(Statistics, SharedFaceEdgesCountedOnce) {
  // Two tets on either side of the face (0, 1, 2): 5 vertices, 9 edges.
  Mesh_data mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.3, 0.3, -1}};
  mesh.tetrahedra = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  mesh.tetrahedron_refs = {1, 2};
  const Mesh_statistics s = ar3::compute_statistics(mesh, std::vector<Metric_3>(5, Metric_3()));
  EXPECT_EQ(s.edges, 9u);
  EXPECT_EQ(s.inverted_tets, 0u);
  ASSERT_EQ(s.subdomains.size(), 2u);
  EXPECT_EQ(s.subdomains[0].ref, 1);
  EXPECT_NEAR(s.subdomains[0].volume, 1.0 / 6.0, 1e-16);
  EXPECT_EQ(s.subdomains[1].ref, 2);
  EXPECT_NEAR(s.subdomains[1].volume, 1.0 / 6.0, 1e-16);
  EXPECT_NEAR(s.volume, 1.0 / 3.0, 1e-16);
  expect_consistent_counts(s);
}

TEST(Statistics, InvertedTetsAreCountedApart) {
  Mesh_data mesh = regular_unit_tet_mesh();
  mesh.points.push_back({0.5, 0.3, -0.8});
  mesh.tetrahedra.push_back({0, 1, 2, 4});  // below the base, orientation wrong: negative
  mesh.tetrahedron_refs.push_back(1);
  const Mesh_statistics s = ar3::compute_statistics(mesh, std::vector<Metric_3>(5, Metric_3()));
  EXPECT_EQ(s.inverted_tets, 1u);
  EXPECT_EQ(s.quality_negative, 1u);
  EXPECT_LT(s.quality_min, 0.0);
  EXPECT_EQ(sum(s.quality_histogram), 1u);
  expect_consistent_counts(s);
}

TEST(Statistics, HistogramBinBounds) {
  // Bounds are the doubles nearest to the decimal values.
  EXPECT_EQ(Mesh_statistics::length_bin_lower(1), 0.3);
  EXPECT_EQ(Mesh_statistics::length_bin_lower(3), 0.9);
  EXPECT_EQ(Mesh_statistics::length_bin_lower(10), 3.0);
  EXPECT_EQ(Mesh_statistics::quality_bin_lower(3), 0.3);
  EXPECT_EQ(Mesh_statistics::quality_bin_lower(7), 0.7);
  // The corner tet of side 0.3 in the identity: three edges of exactly 0.3
  // (bin [0.3, 0.6), not [0, 0.3)) and three of 0.3√2 ≈ 0.42 (same bin).
  Mesh_data mesh;
  mesh.points = {{0, 0, 0}, {0.3, 0, 0}, {0, 0.3, 0}, {0, 0, 0.3}};
  mesh.tetrahedra = {{0, 1, 2, 3}};
  const Mesh_statistics s = ar3::compute_statistics(mesh, std::vector<Metric_3>(4, Metric_3()));
  EXPECT_EQ(s.length_histogram[1], 6u);
  EXPECT_EQ(s.edges_short, 6u);
  // Long edges go to the open last bin.
  mesh.points[3] = {0, 0, 40};
  const Mesh_statistics t = ar3::compute_statistics(mesh, std::vector<Metric_3>(4, Metric_3()));
  EXPECT_EQ(t.length_histogram[Mesh_statistics::length_bins - 1], 3u);
  EXPECT_EQ(t.edges_long, 3u);
  expect_consistent_counts(t);
}

TEST(Statistics, EmptyMeshHasZerosNotNaN) {
  const Mesh_statistics s = ar3::compute_statistics(Mesh_data{}, std::span<const Metric_3>{});
  EXPECT_EQ(s.tets, 0u);
  EXPECT_EQ(s.edges, 0u);
  EXPECT_EQ(s.quality_min, 0.0);
  EXPECT_EQ(s.quality_mean, 0.0);
  EXPECT_EQ(s.length_max, 0.0);
  EXPECT_EQ(s.unit_share, 0.0);
  Json_checker json(ar3::statistics_json(s));
  EXPECT_TRUE(json.valid());
}

TEST(Statistics, BadMetricIsUndefinedNotNaN) {
  Mesh_data mesh = regular_unit_tet_mesh();
  std::vector<Metric_3> metrics(4, Metric_3());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  metrics[0] = Metric_3(ar3::Symmetric_3{{nan, 0, 1, 0, 0, 1}});
  const Mesh_statistics s = ar3::compute_statistics(mesh, metrics);
  EXPECT_EQ(s.quality_undefined, 1u);
  EXPECT_EQ(s.length_undefined, 3u);  // the three edges at vertex 0
  EXPECT_EQ(s.edges_short + s.edges_unit + s.edges_long, 3u);
  EXPECT_EQ(s.quality_min, 0.0);  // no defined quality: zeros, not NaN
  expect_consistent_counts(s);
  EXPECT_TRUE(std::isnan(ar3::ugawg_tet_qualities(mesh, metrics)[0]));
  // An indefinite metric (negative eigenvalue) likewise.
  metrics[0] = Metric_3(ar3::Symmetric_3{{1, 0, -1, 0, 0, 1}});
  const Mesh_statistics t = ar3::compute_statistics(mesh, metrics);
  EXPECT_EQ(t.quality_undefined, 1u);
  EXPECT_EQ(t.length_undefined, 3u);
  expect_consistent_counts(t);
  const std::string json = ar3::statistics_json(s);
  EXPECT_EQ(json.find("nan"), std::string::npos);
  EXPECT_EQ(json.find("inf"), std::string::npos);
  EXPECT_TRUE(Json_checker(json).valid());
}

TEST(Statistics, InputErrorsAreReported) {
  const Mesh_data mesh = regular_unit_tet_mesh();
  try {
    ar3::compute_statistics(mesh, std::vector<Metric_3>(3));
    FAIL() << "no exception";
  } catch (const ar3::Error& e) {
    EXPECT_NE(std::string(e.what()).find("3 metrics given for 4 vertices"), std::string::npos) << e.what();
  }
  Mesh_data broken = mesh;
  broken.tetrahedra[0][2] = 7;
  try {
    ar3::compute_statistics(broken, std::vector<Metric_3>(4));
    FAIL() << "no exception";
  } catch (const ar3::Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 7"), std::string::npos) << e.what();
  }
}

// ---- Text and JSON ----------------------------------------------------------------

TEST(Statistics, TextReport) {
  const Mesh_data mesh = read_cube_linear_00();
  const Mesh_statistics s = ar3::compute_statistics(mesh, metrics_at_vertices(mesh, &ar3::ugawg::linear));
  const std::string text = ar3::format_statistics(s);
  for (const char* expected : {"vertices", "64", "tetrahedra", "162", "edges", "279", "quality", "mean",
                               "[0.9, 1]", "[0, 0.1)", "[3, inf)", "[0.3, 0.6)", "unit", "volume"})
    EXPECT_NE(text.find(expected), std::string::npos) << expected << "\n" << text;
  EXPECT_NE(text.find(ar3::statistics_detail::fixed(s.quality_mean, 4)), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos);
  std::cout << text;  // for the test log: what a user sees
}

TEST(Statistics, JsonParsesAndHasTheKeys) {
  const Mesh_data mesh = read_cube_linear_00();
  const Mesh_statistics s = ar3::compute_statistics(mesh, metrics_at_vertices(mesh, &ar3::ugawg::linear));
  const std::string json = ar3::statistics_json(s);
  Json_checker checker(json);
  ASSERT_TRUE(checker.valid()) << json;
  for (const char* key : {"vertices", "tetrahedra", "edges", "inverted_tetrahedra", "volume", "metric_volume",
                          "subdomains", "quality", "edge_length", "min", "mean", "max", "short", "unit", "long",
                          "unit_share", "histogram", "counts", "lower_bounds", "bin_width"})
    EXPECT_GE(checker.keys().count(key), 1u) << key;
  EXPECT_NE(json.find("\"edges\": 279"), std::string::npos);
  EXPECT_NE(json.find("\"tetrahedra\": 162"), std::string::npos);
  // Reals round-trip: the mean quality reads back to the same double.
  const std::string key = "\"mean\": ";
  const std::size_t at = json.find(key);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(std::stod(json.substr(at + key.size())), s.quality_mean);
  // nlohmann-json: the keys in the order the scripts know, reals that read back.
  const auto parsed = nlohmann::ordered_json::parse(json);
  std::vector<std::string> keys;
  for (const auto& item : parsed.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"vertices", "tetrahedra", "edges", "inverted_tetrahedra", "volume",
                                            "metric_volume", "subdomains", "quality", "edge_length"}));
  EXPECT_EQ(parsed["edge_length"]["unit_share"].get<double>(), s.unit_share);
  EXPECT_EQ(parsed["quality"]["histogram"]["counts"].size(), std::size_t(Mesh_statistics::quality_bins));
  EXPECT_FALSE(Json_checker("{\"a\": [1, 2,]}").valid());  // the checker does reject bad JSON
  EXPECT_FALSE(Json_checker("{\"a\": nan}").valid());
}
