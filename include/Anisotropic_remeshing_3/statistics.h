// Anisotropic_remeshing_3 — mesh statistics in a metric, as the UGAWG
// benchmarks report them (the measures of the UGAWG adapt-benchmarks), so the numbers
// compare with published results of refine, Omega_h, mmg, EPIC, Feflo.a:
//
// - edge length: the end lengths l_a = √(eᵀM_a e), l_b = √(eᵀM_b e) combined
//   by ugawg_edge_length (eq. 1 with an *absolute* switch tolerance of 1e-3),
// - quality: ugawg_quality of Metric_3.h, the mean ratio in the corner metric
//   of largest determinant (1 for a regular tet that is unit in it),
// - the unit range [1/√2, √2] of edge lengths, and the share of edges in it.
//
// compute_statistics() gathers counts, extremes, means and histograms;
// format_statistics() prints them as a block like the one mmg prints at the
// end of a run; statistics_json() gives the same as JSON for scripts.
#ifndef ANISOTROPIC_REMESHING_3_STATISTICS_H
#define ANISOTROPIC_REMESHING_3_STATISTICS_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The UGAWG edge length from the two end lengths: (l_a − l_b)/ln(l_a/l_b)
/// when |l_a − l_b| > 1e-3, else (l_a + l_b)/2. The tolerance is absolute, as
/// in the UGAWG measures and Omega_h (edge_length_from_ends of Metric_3.h uses a
/// relative one); the two agree to ~1e-7 relative on unit-range edges.
/// A zero end length (degenerate metric or edge) takes the mean.
inline double ugawg_edge_length(double la, double lb) {
  if (std::abs(la - lb) > 1e-3 && la > 0.0 && lb > 0.0) return (la - lb) / std::log(la / lb);
  return 0.5 * (la + lb);
}

/// Volume and tet count of one subdomain (tetrahedron reference).
struct Subdomain_volume {
  int ref = 0;
  std::size_t tets = 0;
  double volume = 0.0;  // Σ signed Euclidean volumes
};

/// What compute_statistics() measures. Qualities and lengths are in the
/// vertex metrics, with the UGAWG formulas (see the head of this file).
struct Mesh_statistics {
  /// Quality histogram: 10 bins of width 0.1, [0, 0.1), ..., [0.8, 0.9),
  /// [0.9, 1] (a quality rounded just above 1 goes in the last bin).
  /// Negative qualities (inverted tets) are counted apart, in quality_negative.
  static constexpr int quality_bins = 10;
  static constexpr double quality_bin_width = 0.1;
  /// Length histogram: 10 bins of width 0.3 from 0 to 3 — [0, 0.3), [0.3, 0.6),
  /// [0.6, 0.9), [0.9, 1.2), ..., [2.7, 3) — and an open last bin [3, ∞).
  /// Width 0.3 as in mmg's and Omega_h's reports; the unit range
  /// [1/√2, √2] does not fall on bin edges, so its exact counts are kept in
  /// edges_short / edges_unit / edges_long.
  static constexpr int length_bins = 11;
  static constexpr double length_bin_width = 0.3;

  /// Lower bound of quality bin i, the double nearest to i/10 (i·0.1 is not:
  /// 3·0.1 = 0.30000000000000004).
  static constexpr double quality_bin_lower(int i) { return i / 10.0; }
  /// Lower bound of length bin i, the double nearest to 0.3·i (the last bin
  /// has no upper bound).
  static constexpr double length_bin_lower(int i) { return (3.0 * i) / 10.0; }

  std::size_t vertices = 0;
  std::size_t tets = 0;
  std::size_t edges = 0;  // distinct edges of the tets

  // Quality (ugawg_quality), over the tets whose quality is a number.
  double quality_min = 0.0;
  double quality_mean = 0.0;
  double quality_max = 0.0;
  std::array<std::size_t, quality_bins> quality_histogram{};
  std::size_t quality_negative = 0;   // Q < 0: not in the bins (in min and mean)
  std::size_t quality_undefined = 0;  // a corner metric not SPD: in nothing else

  // Edge length (ugawg_edge_length), over the edges whose length is a number.
  double length_min = 0.0;
  double length_mean = 0.0;
  double length_max = 0.0;
  std::size_t edges_short = 0;  // l < 1/√2
  std::size_t edges_unit = 0;   // 1/√2 ≤ l ≤ √2
  std::size_t edges_long = 0;   // l > √2
  double unit_share = 0.0;      // edges_unit / edges (0 without edges)
  std::array<std::size_t, length_bins> length_histogram{};
  std::size_t length_undefined = 0;  // an end metric not SPD: in nothing else

  double volume = 0.0;         // Σ signed Euclidean volumes
  double metric_volume = 0.0;  // Σ |K|_M; divided by 1/(6√2) ≈ the tet count of a unit mesh
  std::vector<Subdomain_volume> subdomains;  // ascending ref
  std::size_t inverted_tets = 0;             // signed Euclidean volume ≤ 0
};

namespace statistics_detail {

inline std::array<Vector_3, 4> tet_points(const Mesh_data& mesh, const std::array<Index, 4>& t) {
  std::array<Vector_3, 4> p;
  for (int i = 0; i < 4; ++i) {
    const auto& x = mesh.points[t[i]];
    p[i] = Vector_3(x[0], x[1], x[2]);
  }
  return p;
}

inline void check_input(const Mesh_data& mesh, std::span<const Metric_3> vertex_metrics, const char* who) {
  if (vertex_metrics.size() != mesh.points.size())
    throw Error(std::string(who) + ": " + std::to_string(vertex_metrics.size()) + " metrics given for " +
                std::to_string(mesh.points.size()) + " vertices (one metric per vertex expected)");
  const std::size_t n = mesh.points.size();
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t)
    for (Index v : mesh.tetrahedra[t])
      if (v >= n)
        throw Error(std::string(who) + ": tetrahedron " + std::to_string(t) + " (0-based) has vertex " +
                    std::to_string(v) + ", but the mesh has " + std::to_string(n) + " vertices");
}

/// Per-vertex data computed once: det M, and whether M is SPD (a broken
/// metric makes the qualities and lengths that use it undefined, NaN, rather
/// than quietly 0 or a number computed from garbage).
struct Vertex_metric_data {
  std::vector<double> det;
  std::vector<char> spd;
};

inline Vertex_metric_data vertex_metric_data(std::span<const Metric_3> metrics) {
  Vertex_metric_data d;
  d.det.resize(metrics.size());
  d.spd.resize(metrics.size());
  for (std::size_t v = 0; v < metrics.size(); ++v) {
    d.det[v] = metrics[v].determinant();
    d.spd[v] = metrics[v].is_spd();
  }
  return d;
}

/// ugawg_quality with the corner determinants computed once per vertex;
/// NaN when a corner metric is not SPD.
inline double tet_quality(const std::array<Vector_3, 4>& p, const std::array<Index, 4>& t,
                          std::span<const Metric_3> metrics, const Vertex_metric_data& data) {
  const std::vector<double>& det = data.det;
  for (Index v : t)
    if (!data.spd[v]) return std::numeric_limits<double>::quiet_NaN();
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (det[t[i]] > det[t[best]]) best = i;  // first of equal ones, as ugawg_quality
  return mean_ratio_quality(p, metrics[t[best]].tensor(), std::sqrt(std::max(0.0, det[t[best]])));
}

/// The bin of x among bins [lower(0), lower(1)), ..., [lower(n−1), ∞), by
/// comparison with the bounds (dividing by the width misplaces values on
/// bounds, e.g. 0.3/0.1 = 2.9999999999999996). x below lower(0) gives 0.
template <class Lower>
int bin_index(double x, int n, Lower lower) {
  for (int i = 1; i < n; ++i)
    if (x < lower(i)) return i - 1;
  return n - 1;
}

/// √(eᵀMe), or NaN when that is not a real number (M not SPD or not finite):
/// Metric_3::length clamps at 0, which would hide a broken metric here.
inline double end_length(const Metric_3& m, const Vector_3& e) {
  const double squared = m.squared_length(e);
  return squared >= 0.0 ? std::sqrt(squared) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace statistics_detail

/// The UGAWG quality (ugawg_quality) of every tet of `mesh`, in the order of
/// mesh.tetrahedra, from one metric per vertex; NaN for a tet with a corner
/// metric that is not SPD. Throws Error when the counts do not match or a
/// tet names a missing vertex.
inline std::vector<double> ugawg_tet_qualities(const Mesh_data& mesh, std::span<const Metric_3> vertex_metrics) {
  statistics_detail::check_input(mesh, vertex_metrics, "ugawg_tet_qualities");
  const statistics_detail::Vertex_metric_data det = statistics_detail::vertex_metric_data(vertex_metrics);
  std::vector<double> q(mesh.tetrahedra.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    const auto& t = mesh.tetrahedra[k];
    q[k] = statistics_detail::tet_quality(statistics_detail::tet_points(mesh, t), t, vertex_metrics, det);
  }
  return q;
}

/// Counts, qualities, edge lengths, histograms and volumes of `mesh` in the
/// metric given at its vertices (vertex_metrics[i] at mesh.points[i]).
/// Throws Error when the counts do not match or a tet names a missing vertex.
/// O(n log n): the distinct edges come from sorting the tets' edge keys.
inline Mesh_statistics compute_statistics(const Mesh_data& mesh, std::span<const Metric_3> vertex_metrics) {
  using namespace statistics_detail;
  check_input(mesh, vertex_metrics, "compute_statistics");
  Mesh_statistics s;
  s.vertices = mesh.points.size();
  s.tets = mesh.tetrahedra.size();
  const Vertex_metric_data data = vertex_metric_data(vertex_metrics);

  // ---- tets: quality, volumes -------------------------------------------------
  std::map<int, Subdomain_volume> subdomains;
  double quality_sum = 0.0;
  std::size_t quality_count = 0;
  s.quality_min = std::numeric_limits<double>::infinity();
  s.quality_max = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < mesh.tetrahedra.size(); ++k) {
    const auto& t = mesh.tetrahedra[k];
    const std::array<Vector_3, 4> p = tet_points(mesh, t);
    const double v = tet_volume(p[0], p[1], p[2], p[3]);
    s.volume += v;
    if (!(v > 0.0)) ++s.inverted_tets;
    const int ref = k < mesh.tetrahedron_refs.size() ? mesh.tetrahedron_refs[k] : 0;
    Subdomain_volume& sub = subdomains[ref];
    sub.ref = ref;
    ++sub.tets;
    sub.volume += v;
    const std::array<Metric_3, 4> m = {vertex_metrics[t[0]], vertex_metrics[t[1]], vertex_metrics[t[2]],
                                       vertex_metrics[t[3]]};
    const double mv = Anisotropic_remeshing_3::metric_volume(p, m);
    if (std::isfinite(mv)) s.metric_volume += mv;

    const double q = tet_quality(p, t, vertex_metrics, data);
    if (std::isnan(q)) {
      ++s.quality_undefined;
      continue;
    }
    quality_sum += q;
    ++quality_count;
    s.quality_min = std::min(s.quality_min, q);
    s.quality_max = std::max(s.quality_max, q);
    if (q < 0.0) {
      ++s.quality_negative;
    } else {
      ++s.quality_histogram[bin_index(q, Mesh_statistics::quality_bins, Mesh_statistics::quality_bin_lower)];
    }
  }
  if (quality_count > 0) {
    s.quality_mean = quality_sum / static_cast<double>(quality_count);
  } else {
    s.quality_min = s.quality_max = 0.0;
  }
  for (const auto& [ref, sub] : subdomains) s.subdomains.push_back(sub);

  // ---- edges: distinct keys (smaller vertex in the high half), sorted ----------
  std::vector<std::uint64_t> keys;
  keys.reserve(6 * mesh.tetrahedra.size());
  for (const auto& t : mesh.tetrahedra)
    for (const auto& ev : tet_edge_vertices) {
      const std::uint64_t a = std::min(t[ev[0]], t[ev[1]]), b = std::max(t[ev[0]], t[ev[1]]);
      keys.push_back((a << 32) | b);
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  s.edges = keys.size();

  double length_sum = 0.0;
  std::size_t length_count = 0;
  s.length_min = std::numeric_limits<double>::infinity();
  s.length_max = -std::numeric_limits<double>::infinity();
  for (const std::uint64_t key : keys) {
    const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
    const auto& pa = mesh.points[a];
    const auto& pb = mesh.points[b];
    const Vector_3 e(pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]);
    const double l = data.spd[a] && data.spd[b]
                         ? ugawg_edge_length(end_length(vertex_metrics[a], e), end_length(vertex_metrics[b], e))
                         : std::numeric_limits<double>::quiet_NaN();
    if (std::isnan(l)) {
      ++s.length_undefined;
      continue;
    }
    length_sum += l;
    ++length_count;
    s.length_min = std::min(s.length_min, l);
    s.length_max = std::max(s.length_max, l);
    if (l < unit_length_min) ++s.edges_short;
    else if (l > unit_length_max) ++s.edges_long;
    else ++s.edges_unit;
    ++s.length_histogram[bin_index(l, Mesh_statistics::length_bins, Mesh_statistics::length_bin_lower)];
  }
  if (length_count > 0) {
    s.length_mean = length_sum / static_cast<double>(length_count);
  } else {
    s.length_min = s.length_max = 0.0;
  }
  s.unit_share = s.edges > 0 ? static_cast<double>(s.edges_unit) / static_cast<double>(s.edges) : 0.0;
  return s;
}

// ---- Text -------------------------------------------------------------------------

namespace statistics_detail {

/// x with `digits` decimals, locale-independent ("nan"/"inf" spelled out).
inline std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  char text[64];
  const auto r = std::to_chars(text, text + sizeof text, x, std::chars_format::fixed, digits);
  if (r.ec != std::errc()) {  // |x| too large for fixed notation in 64 chars
    const auto g = std::to_chars(text, text + sizeof text, x, std::chars_format::general, digits + 1);
    return std::string(text, g.ptr);
  }
  return std::string(text, r.ptr);
}

/// x in about `digits` significant digits, plain or scientific as fits.
inline std::string general(double x, int digits) {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  char text[64];
  const auto r = std::to_chars(text, text + sizeof text, x, std::chars_format::general, digits);
  return std::string(text, r.ptr);
}

inline std::string pad_left(std::string s, std::size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

inline std::string pad_right(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

inline std::string trim_right(std::string s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

inline std::string percent(std::size_t count, std::size_t total) {
  return fixed(total > 0 ? 100.0 * static_cast<double>(count) / static_cast<double>(total) : 0.0, 2) + " %";
}

/// A bar of '#' proportional to count/largest, at most `width` characters
/// (at least one for a non-zero count, so rare bins stay visible).
inline std::string bar(std::size_t count, std::size_t largest, int width = 40) {
  if (count == 0 || largest == 0) return "";
  const int n = std::max(1, static_cast<int>(std::lround(width * static_cast<double>(count) / static_cast<double>(largest))));
  return std::string(static_cast<std::size_t>(n), '#');
}

/// "[0.3, 0.6)", "[0.9, 1]", "[3, inf)".
inline std::string range_label(double lo, double hi, bool closed_right) {
  // Appended piece by piece: "[" + string makes GCC 12 warn (-Wrestrict, a false positive).
  std::string s = "[";
  s += general(lo, 3);
  s += ", ";
  s += std::isinf(hi) ? std::string("inf") : general(hi, 3);
  s += std::isinf(hi) || !closed_right ? ")" : "]";
  return s;
}

}  // namespace statistics_detail

/// A readable report: counts, volumes, quality and edge-length extremes, the
/// UGAWG unit-range counts, and both histograms with counts, percentages and
/// bars (in the spirit of mmg's end-of-run report).
inline std::string format_statistics(const Mesh_statistics& s) {
  using namespace statistics_detail;
  std::string out;
  auto line = [&out](const std::string& text) { out += text + "\n"; };
  line("  vertices      " + std::to_string(s.vertices));
  line("  tetrahedra    " + std::to_string(s.tets) + (s.inverted_tets > 0 ? "  (" + std::to_string(s.inverted_tets) + " inverted or flat)" : ""));
  line("  edges         " + std::to_string(s.edges));
  line("  volume        " + general(s.volume, 10));
  // |K|_M / V_eq: how many regular unit tets the metric asks for.
  line("  metric volume " + general(s.metric_volume, 6) + "  (~" + fixed(s.metric_volume / 0.11785113019775792, 0) +
       " regular unit tets)");
  if (s.subdomains.size() > 1)
    for (const Subdomain_volume& d : s.subdomains)
      line("    subdomain " + pad_left(std::to_string(d.ref), 4) + ": " + pad_left(std::to_string(d.tets), 9) +
           " tets, volume " + general(d.volume, 10));

  line("  quality (UGAWG mean ratio)  min " + fixed(s.quality_min, 4) + "   mean " + fixed(s.quality_mean, 4) +
       "   max " + fixed(s.quality_max, 4));
  const std::size_t quality_total = s.tets - s.quality_undefined;
  std::size_t largest = s.quality_negative;
  for (std::size_t c : s.quality_histogram) largest = std::max(largest, c);
  auto quality_row = [&](const std::string& label, std::size_t count) {
    line(trim_right("    " + pad_right(label, 22) + pad_left(std::to_string(count), 10) +
                    pad_left(percent(count, quality_total), 10) + "  " + bar(count, largest)));
  };
  if (s.quality_negative > 0) quality_row("< 0", s.quality_negative);
  for (int i = Mesh_statistics::quality_bins - 1; i >= 0; --i) {
    const double lo = Mesh_statistics::quality_bin_lower(i), hi = Mesh_statistics::quality_bin_lower(i + 1);
    quality_row(range_label(lo, hi, i == Mesh_statistics::quality_bins - 1), s.quality_histogram[i]);
  }
  if (s.quality_undefined > 0) line("    " + std::to_string(s.quality_undefined) + " tets of undefined quality (metric not SPD)");

  line("  edge length (UGAWG)         min " + fixed(s.length_min, 4) + "   mean " + fixed(s.length_mean, 4) +
       "   max " + fixed(s.length_max, 4));
  auto unit_row = [&](const std::string& label, std::size_t count) {
    line("    " + pad_right(label, 22) + pad_left(std::to_string(count), 10) + pad_left(percent(count, s.edges), 10));
  };
  unit_row("short: l < 0.7071", s.edges_short);
  unit_row("unit:  0.7071..1.4142", s.edges_unit);
  unit_row("long:  l > 1.4142", s.edges_long);
  largest = 0;
  for (std::size_t c : s.length_histogram) largest = std::max(largest, c);
  for (int i = 0; i < Mesh_statistics::length_bins; ++i) {
    const double lo = Mesh_statistics::length_bin_lower(i);
    const double hi = i + 1 < Mesh_statistics::length_bins ? Mesh_statistics::length_bin_lower(i + 1)
                                                           : std::numeric_limits<double>::infinity();
    const std::size_t count = s.length_histogram[i];
    line(trim_right("    " + pad_right(range_label(lo, hi, false), 22) + pad_left(std::to_string(count), 10) +
                    pad_left(percent(count, s.edges - s.length_undefined), 10) + "  " + bar(count, largest)));
  }
  if (s.length_undefined > 0) line("    " + std::to_string(s.length_undefined) + " edges of undefined length (metric not SPD)");
  return out;
}

// ---- JSON -------------------------------------------------------------------------

/// The statistics as one JSON object (nlohmann-json: `nlohmann::ordered_json
/// j = s;`): keys in snake_case, counts as integers, reals in their shortest
/// round-trip form, NaN and infinities as null. Histograms give their bin
/// lower bounds next to the counts.
inline void to_json(nlohmann::ordered_json& j, const Mesh_statistics& s) {
  using Json = nlohmann::ordered_json;
  Json lengths_lower = Json::array(), quality_lower = Json::array(), subdomains = Json::array();
  for (int i = 0; i < Mesh_statistics::length_bins; ++i) lengths_lower.push_back(Mesh_statistics::length_bin_lower(i));
  for (int i = 0; i < Mesh_statistics::quality_bins; ++i)
    quality_lower.push_back(Mesh_statistics::quality_bin_lower(i));
  for (const Subdomain_volume& d : s.subdomains)
    subdomains.push_back(Json{{"ref", d.ref}, {"tetrahedra", d.tets}, {"volume", d.volume}});
  j = Json::object();
  j["vertices"] = s.vertices;
  j["tetrahedra"] = s.tets;
  j["edges"] = s.edges;
  j["inverted_tetrahedra"] = s.inverted_tets;
  j["volume"] = s.volume;
  j["metric_volume"] = s.metric_volume;
  j["subdomains"] = std::move(subdomains);
  Json& q = j["quality"];
  q["measure"] = "ugawg_mean_ratio";
  q["min"] = s.quality_min;
  q["mean"] = s.quality_mean;
  q["max"] = s.quality_max;
  q["negative"] = s.quality_negative;
  q["undefined"] = s.quality_undefined;
  q["histogram"] = Json{{"bin_width", Mesh_statistics::quality_bin_width},
                        {"lower_bounds", std::move(quality_lower)},
                        {"counts", s.quality_histogram}};
  Json& l = j["edge_length"];
  l["measure"] = "ugawg";
  l["min"] = s.length_min;
  l["mean"] = s.length_mean;
  l["max"] = s.length_max;
  l["unit_range"] = Json::array({unit_length_min, unit_length_max});
  l["short"] = s.edges_short;
  l["unit"] = s.edges_unit;
  l["long"] = s.edges_long;
  l["unit_share"] = s.unit_share;
  l["undefined"] = s.length_undefined;
  l["histogram"] = Json{{"bin_width", Mesh_statistics::length_bin_width},
                        {"lower_bounds", std::move(lengths_lower)},
                        {"last_bin_open", true},
                        {"counts", s.length_histogram}};
}

/// The text of to_json(s) (text_format::json_text: indented by 2).
inline std::string statistics_json(const Mesh_statistics& s) {
  return text_format::json_text(nlohmann::ordered_json(s));
}

}  // namespace Anisotropic_remeshing_3

#endif
