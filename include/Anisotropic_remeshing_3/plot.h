// Anisotropic_remeshing_3 — pictures of a mesh and of its statistics, as
// plain SVG text (no library; any browser, Inkscape or rsvg-convert shows them):
//
// - quality_histogram_svg, length_histogram_svg: bar charts of the
//   histograms of a Mesh_statistics (statistics.h), with axes, counts and,
//   for lengths, the unit range [1/√2, √2] shaded;
// - cut_svg: the section of the mesh by an axis-aligned plane, every tet the
//   plane crosses drawn as its exact polygon of intersection, coloured by its
//   quality (or subdomain), with a colour bar.
//
// write_text_file() (io/text_file.h, included here) writes any of them (or
// JSON) atomically: a temporary file renamed onto the target, as every output
// of the library.
#ifndef ANISOTROPIC_REMESHING_3_PLOT_H
#define ANISOTROPIC_REMESHING_3_PLOT_H

#include <Anisotropic_remeshing_3/Metric_3.h>
#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/text_file.h>
#include <Anisotropic_remeshing_3/mesh_data.h>
#include <Anisotropic_remeshing_3/statistics.h>
#include <Anisotropic_remeshing_3/text_format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace Anisotropic_remeshing_3 {

/// The coordinate axis a cutting plane is normal to.
enum class Cut_axis { x = 0, y = 1, z = 2 };

/// What cut_svg draws. The plane is {p : p[axis] = value}; it is seen from the
/// positive side of the axis, with the in-plane axes (y, z) for an x-cut,
/// (x, z) for a y-cut and (x, y) for a z-cut, the second one pointing up.
struct Cut_options {
  Cut_axis axis = Cut_axis::z;
  double value = 0.5;
  double width = 800.0;  // picture width in px; the height keeps the aspect ratio
  bool colour_by_subdomain = false;
  double quality_min = 0.0;  // quality at the bottom of the colour scale
  double quality_max = 1.0;  // quality at its top
  std::string title;
  std::string scale_name = "quality";  // what the per-tet values are (legend, subtitle): "quality", a field's name
  bool negative_is_inverted = true;    // a negative value is an inverted tet (magenta); false for a field
  /// A zoom: the picture shows the plane's coordinates [u0, u1] x [v0, v1]
  /// (u, v: the two other axes in order) instead of the whole mesh.
  std::optional<std::array<double, 4>> window;
};

/// The polygon in which the plane {p[axis] = value} cuts the tet p[0..3],
/// in the plane's 2D coordinates (see Cut_options), counter-clockwise.
/// Empty unless the plane goes through the tet's interior, or contains one of
/// its faces with the tet below the plane (p[axis] < value): so a plane along
/// a layer of faces shows each of those faces once, from the tets under it.
/// Otherwise 3 or 4 points.
inline std::vector<std::array<double, 2>> tet_plane_section(const std::array<Vector_3, 4>& p, Cut_axis axis,
                                                           double value) {
  const int a = static_cast<int>(axis);
  const int u = a == 0 ? 1 : 0, v = a == 2 ? 1 : 2;
  std::array<double, 4> s;
  int below = 0, on = 0;
  for (int i = 0; i < 4; ++i) {
    s[i] = p[i][a] - value;
    below += s[i] < 0.0;
    on += s[i] == 0.0;
  }
  const bool crosses = below > 0 && below + on < 4;
  const bool face_on_plane = on == 3 && below == 1;
  std::vector<std::array<double, 2>> polygon;
  if (!crosses && !face_on_plane) return polygon;
  // Vertices on the plane, then the crossing point of every edge with its
  // ends strictly on opposite sides.
  for (int i = 0; i < 4; ++i)
    if (s[i] == 0.0) polygon.push_back({p[i][u], p[i][v]});
  for (const auto& ev : tet_edge_vertices) {
    const double si = s[ev[0]], sj = s[ev[1]];
    if ((si < 0.0 && sj > 0.0) || (si > 0.0 && sj < 0.0)) {
      const double t = si / (si - sj);
      const Vector_3 x = p[ev[0]] + t * (p[ev[1]] - p[ev[0]]);
      polygon.push_back({x[u], x[v]});
    }
  }
  // Convex: order by angle around the centroid.
  double cu = 0.0, cv = 0.0;
  for (const auto& q : polygon) cu += q[0], cv += q[1];
  cu /= polygon.size();
  cv /= polygon.size();
  std::sort(polygon.begin(), polygon.end(), [&](const auto& l, const auto& r) {
    return std::atan2(l[1] - cv, l[0] - cu) < std::atan2(r[1] - cv, r[0] - cu);
  });
  return polygon;
}

namespace plot_detail {

struct Colour {
  double r, g, b;  // in [0, 1]
};

inline std::string hex(const Colour& c) {
  auto byte = [](double x) { return static_cast<int>(std::lround(255.0 * std::clamp(x, 0.0, 1.0))); };
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return text;
}

/// A viridis-like map of t in [0, 1] (dark blue-violet → teal → yellow):
/// perceptually ordered and readable by colour-blind people and in grey.
/// Linear between samples at the tenths.
inline Colour colour_map(double t) {
  static constexpr std::array<Colour, 11> stops = {{{0.267, 0.005, 0.329},
                                                    {0.283, 0.141, 0.458},
                                                    {0.254, 0.265, 0.530},
                                                    {0.207, 0.372, 0.553},
                                                    {0.164, 0.471, 0.558},
                                                    {0.128, 0.567, 0.551},
                                                    {0.135, 0.659, 0.518},
                                                    {0.267, 0.749, 0.441},
                                                    {0.478, 0.821, 0.318},
                                                    {0.741, 0.873, 0.150},
                                                    {0.993, 0.906, 0.144}}};
  if (!(t > 0.0)) return stops.front();  // also NaN
  if (t >= 1.0) return stops.back();
  const double x = 10.0 * t;
  const int i = std::min(9, static_cast<int>(x));
  const double f = x - i;
  const Colour lo = stops[i], hi = stops[i + 1];
  return {lo.r + f * (hi.r - lo.r), lo.g + f * (hi.g - lo.g), lo.b + f * (hi.b - lo.b)};
}

/// Colour of negative qualities (inverted tets): outside the map, on purpose.
inline const char* inverted_colour = "#e4007c";

/// Colour of undefined qualities (a corner metric not SPD).
inline const char* undefined_colour = "#000000";

/// Distinct colours for subdomains (Okabe–Ito, colour-blind safe), cycled.
inline const char* subdomain_colour(std::size_t k) {
  static constexpr const char* palette[] = {"#0072b2", "#e69f00", "#009e73", "#cc79a7",
                                            "#56b4e9", "#d55e00", "#f0e442", "#999999"};
  return palette[k % 8];
}

/// x with `digits` decimals, locale-independent, no "-0".
inline std::string num(double x, int digits = 2) {
  if (!std::isfinite(x)) return "0";
  char text[64];
  auto r = std::to_chars(text, text + sizeof text, x, std::chars_format::fixed, digits);
  std::string s(text, r.ptr);
  if (s.find_first_not_of("-0.") == std::string::npos) return "0";  // no "-0.00"
  return s;
}

/// Axis label of a value: at most 4 significant digits, no trailing zeros.
inline std::string label(double x) {
  if (std::abs(x) < 1e-12) return "0";
  char text[64];
  auto r = std::to_chars(text, text + sizeof text, x, std::chars_format::general, 4);
  return std::string(text, r.ptr);
}

/// The text with &, <, >, " and ' escaped for XML.
inline std::string escape(const std::string& s) { return Anisotropic_remeshing_3::text_format::xml_escape(s); }

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `count` ticks over `range`.
inline double tick_step(double range, int count = 5) {
  if (!(range > 0.0)) return 1.0;
  const double raw = range / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / power;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * power;
}

inline std::string svg_open(double width, double height) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width, 0) + "\" height=\"" + num(height, 0) +
         "\" viewBox=\"0 0 " + num(width, 0) + " " + num(height, 0) +
         "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
         "<rect x=\"0\" y=\"0\" width=\"" + num(width, 0) + "\" height=\"" + num(height, 0) + "\" fill=\"#ffffff\"/>\n";
}

inline std::string text(double x, double y, const std::string& s, const char* anchor = "middle", int size = 12,
                        const char* extra = "") {
  return "<text x=\"" + num(x, 1) + "\" y=\"" + num(y, 1) + "\" text-anchor=\"" + anchor + "\" font-size=\"" +
         std::to_string(size) + "\"" + extra + ">" + escape(s) + "</text>\n";
}

/// Centred text kept within `max_width` pixels: when its estimated width
/// (0.6 em per character, a little more than a sans-serif average, so that
/// bold text fits too) is larger, SVG's textLength squeezes it to fit.
inline std::string fitted_text(double x, double y, const std::string& s, int size, double max_width,
                               const char* extra = "") {
  std::size_t glyphs = 0;
  for (unsigned char c : s) glyphs += (c & 0xC0) != 0x80;  // UTF-8 code points
  const double estimate = 0.6 * size * double(glyphs);
  if (estimate <= max_width) return text(x, y, s, "middle", size, extra);
  const std::string fit = std::string(extra) + " textLength=\"" + num(std::max(1.0, max_width), 1) +
                          "\" lengthAdjust=\"spacingAndGlyphs\"";
  return text(x, y, s, "middle", size, fit.c_str());
}

inline std::string rect(double x, double y, double w, double h, const std::string& fill, const char* extra = "") {
  return "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(std::max(0.0, w)) + "\" height=\"" +
         num(std::max(0.0, h)) + "\" fill=\"" + fill + "\"" + extra + "/>\n";
}

inline std::string line(double x1, double y1, double x2, double y2, const char* stroke = "#333333",
                        double width = 1.0) {
  return "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) + "\" y2=\"" + num(y2) +
         "\" stroke=\"" + stroke + "\" stroke-width=\"" + num(width, 2) + "\"/>\n";
}

/// A label under the horizontal axis, with a tick mark or (bin labels) without.
struct Tick {
  double x;
  std::string label;
  bool mark = true;
};

/// One bar of a chart.
struct Bar {
  double x0, x1;  // in chart units along the horizontal axis
  std::size_t count;
  std::string fill;
};

/// A bar chart on [x_min, x_max] × [0, largest count]: axes, ticks, grid
/// lines, bars with their counts on top, labels under the axis;
/// `under_bars` is SVG drawn behind the bars, in the chart's pixel frame
/// (to shade a range, say), made by the callback from the x → px map.
struct Chart_frame {
  double left = 70, right = 20, top = 58, bottom = 62;
  double width = 720, height = 420;
  double plot_width() const { return width - left - right; }
  double plot_height() const { return height - top - bottom; }
};

template <class Under>
std::string bar_chart(const Chart_frame& f, const std::string& title, const std::string& subtitle,
                      const std::string& x_title, const std::string& y_title, double x_min, double x_max,
                      const std::vector<Bar>& bars, const std::vector<Tick>& x_ticks,
                      Under under_bars) {
  std::size_t largest = 0;
  for (const Bar& b : bars) largest = std::max(largest, b.count);
  const double step = std::max(1.0, tick_step(std::max<double>(largest, 1.0), 5));  // counts are integers
  const double y_max = std::max(1.0, std::ceil(std::max<double>(largest, 1.0) / step) * step);
  const double pw = f.plot_width(), ph = f.plot_height();
  auto px = [&](double x) { return f.left + (x - x_min) / (x_max - x_min) * pw; };
  auto py = [&](double c) { return f.top + ph - c / y_max * ph; };

  std::string svg = svg_open(f.width, f.height);
  svg += fitted_text(f.width / 2, 24, title, 15, f.width - 20, " font-weight=\"bold\"");
  svg += fitted_text(f.width / 2, 43, subtitle, 12, f.width - 20, " fill=\"#444444\"");
  // Horizontal grid lines and count ticks.
  for (double c = 0.0; c <= y_max + 0.5 * step; c += step) {
    svg += line(f.left, py(c), f.left + pw, py(c), c == 0.0 ? "#333333" : "#e3e3e3", 1.0);
    svg += text(f.left - 6, py(c) + 4, label(c), "end", 11);
  }
  svg += under_bars(px, f.top, ph);
  for (const Bar& b : bars) {
    const double x0 = px(b.x0) + 1.0, x1 = px(b.x1) - 1.0;
    if (b.count > 0) svg += rect(x0, py(static_cast<double>(b.count)), x1 - x0, ph - (py(b.count) - f.top), b.fill,
                                 " stroke=\"#222222\" stroke-width=\"0.6\"");
    svg += text(0.5 * (x0 + x1), py(static_cast<double>(b.count)) - 4, std::to_string(b.count), "middle", 10);
  }
  // Axes, ticks, titles.
  svg += line(f.left, f.top, f.left, f.top + ph);
  svg += line(f.left, f.top + ph, f.left + pw, f.top + ph);
  for (const Tick& t : x_ticks) {
    if (t.mark) svg += line(px(t.x), f.top + ph, px(t.x), f.top + ph + 5);
    svg += text(px(t.x), f.top + ph + 18, t.label, "middle", 11);
  }
  svg += text(f.left + pw / 2, f.height - 14, x_title, "middle", 13);
  svg += "<text x=\"16\" y=\"" + num(f.top + ph / 2, 1) + "\" text-anchor=\"middle\" font-size=\"13\" transform=\"rotate(-90 16 " +
         num(f.top + ph / 2, 1) + ")\">" + escape(y_title) + "</text>\n";
  svg += "</svg>\n";
  return svg;
}

inline std::string percent_text(std::size_t count, std::size_t total) {
  return num(total > 0 ? 100.0 * static_cast<double>(count) / static_cast<double>(total) : 0.0, 1) + " %";
}

}  // namespace plot_detail

/// Bar chart of the quality histogram: a bar per tenth of [0, 1], coloured
/// as in cut_svg, and a bar "< 0" for inverted tets; counts on the bars.
inline std::string quality_histogram_svg(const Mesh_statistics& s, const std::string& title) {
  using namespace plot_detail;
  std::vector<Bar> bars;
  // The "< 0" slot sits left of 0, one bin wide, apart from the others.
  bars.push_back({-0.15, -0.05, s.quality_negative, inverted_colour});
  for (int i = 0; i < Mesh_statistics::quality_bins; ++i) {
    const double lo = Mesh_statistics::quality_bin_lower(i), hi = Mesh_statistics::quality_bin_lower(i + 1);
    bars.push_back({lo, hi, s.quality_histogram[i], hex(colour_map(0.5 * (lo + hi)))});
  }
  std::vector<Tick> ticks = {{-0.1, "< 0", false}};
  for (int i = 0; i <= 10; ++i) ticks.push_back({i / 10.0, label(i / 10.0)});
  const std::string subtitle = std::to_string(s.tets) + " tetrahedra · quality min " + num(s.quality_min, 3) +
                               ", mean " + num(s.quality_mean, 3) + ", max " + num(s.quality_max, 3) +
                               (s.quality_negative ? " · " + std::to_string(s.quality_negative) + " inverted" : "");
  return bar_chart(Chart_frame{}, title, subtitle, "quality (UGAWG mean ratio in the metric)", "tetrahedra", -0.2,
                   1.0, bars, ticks, [](auto, double, double) { return std::string(); });
}

/// Bar chart of the edge-length histogram (bins of 0.3, the last one "≥ 3"),
/// with the unit range [1/√2, √2] shaded and its exact counts in the subtitle.
inline std::string length_histogram_svg(const Mesh_statistics& s, const std::string& title) {
  using namespace plot_detail;
  std::vector<Bar> bars;
  const int n = Mesh_statistics::length_bins;
  const double last_hi = Mesh_statistics::length_bin_lower(n - 1) + Mesh_statistics::length_bin_width;
  for (int i = 0; i < n; ++i) {
    const double lo = Mesh_statistics::length_bin_lower(i);
    const double hi = i + 1 < n ? Mesh_statistics::length_bin_lower(i + 1) : last_hi;
    bars.push_back({lo, hi, s.length_histogram[i], "#6d8fb3"});
  }
  // Bin edges 0, 0.3, ..., 3, and the open last bin labelled "≥ 3" under its middle.
  std::vector<Tick> ticks;
  for (int i = 0; i < n; ++i) ticks.push_back({Mesh_statistics::length_bin_lower(i), label(Mesh_statistics::length_bin_lower(i))});
  ticks.push_back({0.5 * (Mesh_statistics::length_bin_lower(n - 1) + last_hi), "≥ 3", false});
  const std::string subtitle =
      std::to_string(s.edges) + " edges · unit range [0.71, 1.41]: " + std::to_string(s.edges_unit) + " (" +
      percent_text(s.edges_unit, s.edges) + ") · shorter " + std::to_string(s.edges_short) + " (" +
      percent_text(s.edges_short, s.edges) + ") · longer " + std::to_string(s.edges_long) + " (" +
      percent_text(s.edges_long, s.edges) + ")";
  return bar_chart(Chart_frame{}, title, subtitle, "edge length in the metric (UGAWG)", "edges", 0.0, last_hi, bars,
                   ticks, [&](auto px, double top, double height) {
                     std::string band = rect(px(unit_length_min), top, px(unit_length_max) - px(unit_length_min),
                                             height, "#d9f0d3");
                     band += text(0.5 * (px(unit_length_min) + px(unit_length_max)), top + 14, "unit range",
                                  "middle", 11, " fill=\"#2f7d32\"");
                     return band;
                   });
}

/// The section of `mesh` by the plane of `options` (see tet_plane_section for
/// which tets are drawn): one <polygon> per cut tet, filled by its quality
/// (tet_quality[k] for mesh.tetrahedra[k], on the colour scale
/// [quality_min, quality_max], negative in magenta, NaN in black) or by its subdomain,
/// with thin dark edges, the mesh's bounding box, axes and a legend.
/// The picture is options.width wide; its height follows the aspect ratio.
inline std::string cut_svg(const Mesh_data& mesh, std::span<const double> tet_quality, const Cut_options& options) {
  using namespace plot_detail;
  if (!options.colour_by_subdomain && tet_quality.size() != mesh.tetrahedra.size())
    throw Error("cut_svg: " + std::to_string(tet_quality.size()) + " qualities given for " +
                std::to_string(mesh.tetrahedra.size()) + " tetrahedra");
  const int a = static_cast<int>(options.axis);
  if (a < 0 || a > 2) throw Error("cut_svg: the cut axis must be x, y or z");
  const int iu = a == 0 ? 1 : 0, iv = a == 2 ? 1 : 2;
  const char* axis_names = "xyz";

  // Frame: the bounding box of the whole mesh in the plane's coordinates, so
  // cuts at different values of one mesh share their scale.
  double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
  for (const auto& p : mesh.points) {
    u0 = std::min(u0, p[iu]), u1 = std::max(u1, p[iu]);
    v0 = std::min(v0, p[iv]), v1 = std::max(v1, p[iv]);
  }
  if (mesh.points.empty()) u0 = v0 = 0.0, u1 = v1 = 1.0;
  if (options.window) {
    const auto& w = *options.window;
    if (!(w[1] > w[0]) || !(w[3] > w[2]) || !std::isfinite(w[0] + w[1] + w[2] + w[3]))
      throw Error("cut_svg: the window needs u0 < u1 and v0 < v1, got " + label(w[0]) + ", " + label(w[1]) + ", " +
                  label(w[2]) + ", " + label(w[3]));
    u0 = w[0], u1 = w[1], v0 = w[2], v1 = w[3];
  }
  if (!(u1 > u0)) u0 -= 0.5, u1 += 0.5;
  if (!(v1 > v0)) v0 -= 0.5, v1 += 0.5;

  const double left = 64, right = 190, top = 56, bottom = 56;
  const double width = std::max(300.0, options.width);
  const double plot_width = width - left - right;
  // Keep the aspect ratio; a very tall domain is drawn narrower instead of
  // making a picture many screens high.
  double scale = plot_width / (u1 - u0);
  if ((v1 - v0) * scale > 2.0 * plot_width) scale = 2.0 * plot_width / (v1 - v0);
  const double drawn_width = (u1 - u0) * scale, drawn_height = (v1 - v0) * scale;
  const double height = top + std::max(drawn_height, 260.0) + bottom;
  auto sx = [&](double u) { return left + (u - u0) * scale; };
  auto sy = [&](double v) { return top + drawn_height - (v - v0) * scale; };

  std::string polygons;
  std::size_t cut_count = 0, inverted = 0, undefined = 0;
  std::map<int, std::size_t> subdomain_index;  // ref → palette slot, in ascending ref order
  if (options.colour_by_subdomain) {
    for (std::size_t k = 0; k < mesh.tetrahedra.size(); ++k)
      subdomain_index.emplace(k < mesh.tetrahedron_refs.size() ? mesh.tetrahedron_refs[k] : 0, 0);
    std::size_t slot = 0;
    for (auto& [ref, index] : subdomain_index) index = slot++;
  }
  std::set<int> subdomains_seen;
  double q_seen_min = std::numeric_limits<double>::infinity(), q_seen_max = -q_seen_min;
  const double q_range = options.quality_max > options.quality_min ? options.quality_max - options.quality_min : 1.0;
  for (std::size_t k = 0; k < mesh.tetrahedra.size(); ++k) {
    const auto& t = mesh.tetrahedra[k];
    std::array<Vector_3, 4> p;
    for (int i = 0; i < 4; ++i) {
      if (t[i] >= mesh.points.size())
        throw Error("cut_svg: tetrahedron " + std::to_string(k) + " has vertex " + std::to_string(t[i]) +
                    ", but the mesh has " + std::to_string(mesh.points.size()) + " vertices");
      const auto& x = mesh.points[t[i]];
      p[i] = Vector_3(x[0], x[1], x[2]);
    }
    const auto section = tet_plane_section(p, options.axis, options.value);
    if (section.empty()) continue;
    if (options.window) {  // sections wholly outside the zoom are left out
      bool left_of = true, right_of = true, below = true, above = true;
      for (const auto& q : section)
        left_of = left_of && q[0] < u0, right_of = right_of && q[0] > u1, below = below && q[1] < v0, above = above && q[1] > v1;
      if (left_of || right_of || below || above) continue;
    }
    ++cut_count;
    std::string fill;
    if (options.colour_by_subdomain) {
      const int ref = k < mesh.tetrahedron_refs.size() ? mesh.tetrahedron_refs[k] : 0;
      subdomains_seen.insert(ref);
      fill = subdomain_colour(subdomain_index[ref]);
    } else {
      const double q = tet_quality[k];
      if (std::isfinite(q)) q_seen_min = std::min(q_seen_min, q), q_seen_max = std::max(q_seen_max, q);
      if (!std::isfinite(q)) {
        fill = undefined_colour;
        ++undefined;
      } else if (q < 0.0 && options.negative_is_inverted) {
        fill = inverted_colour;
        ++inverted;
      } else {
        fill = hex(colour_map(std::clamp((q - options.quality_min) / q_range, 0.0, 1.0)));
      }
    }
    polygons += "<polygon points=\"";
    for (std::size_t i = 0; i < section.size(); ++i) {
      if (i) polygons += ' ';
      polygons += num(sx(section[i][0]));
      polygons += ',';
      polygons += num(sy(section[i][1]));
    }
    polygons += "\" fill=\"" + fill + "\"/>\n";
  }

  std::string svg = svg_open(width, height);
  std::string title = options.title.empty() ? std::string() : options.title + " · ";
  title += std::string("cut ") + axis_names[a] + " = " + label(options.value);
  // Centred over the drawing, within the picture.
  const double centre = left + drawn_width / 2, room = 2 * std::min(centre, double(width) - centre) - 20;
  svg += fitted_text(centre, 24, title, 15, room, " font-weight=\"bold\"");
  std::string subtitle = std::to_string(cut_count) + " of " + std::to_string(mesh.tetrahedra.size()) + " tetrahedra cut";
  if (!options.colour_by_subdomain && q_seen_min <= q_seen_max)
    subtitle += " · " + options.scale_name + " of those " + num(q_seen_min, 3) + " to " + num(q_seen_max, 3);
  svg += fitted_text(centre, 43, subtitle, 12, room, " fill=\"#444444\"");
  // The domain's box, then the cut tets over it.
  svg += rect(sx(u0), sy(v1), drawn_width, drawn_height, "#f4f4f4", " stroke=\"#999999\" stroke-width=\"1\"");
  if (options.window)
    svg += "<defs><clipPath id=\"window\"><rect x=\"" + num(sx(u0)) + "\" y=\"" + num(sy(v1)) + "\" width=\"" +
           num(drawn_width) + "\" height=\"" + num(drawn_height) + "\"/></clipPath></defs>\n";
  svg += std::string("<g stroke=\"#1a1a1a\" stroke-width=\"0.5\" stroke-linejoin=\"round\"") +
         (options.window ? " clip-path=\"url(#window)\"" : "") + ">\n" + polygons + "</g>\n";
  // Axes: ticks along the bottom and left sides of the box.
  const double du = tick_step(u1 - u0), dv = tick_step(v1 - v0);
  for (double u = std::ceil(u0 / du - 1e-9) * du; u <= u1 + 1e-9 * du; u += du) {
    svg += line(sx(u), sy(v0), sx(u), sy(v0) + 5);
    svg += text(sx(u), sy(v0) + 18, label(u), "middle", 11);
  }
  for (double v = std::ceil(v0 / dv - 1e-9) * dv; v <= v1 + 1e-9 * dv; v += dv) {
    svg += line(sx(u0) - 5, sy(v), sx(u0), sy(v));
    svg += text(sx(u0) - 8, sy(v) + 4, label(v), "end", 11);
  }
  svg += text(left + drawn_width / 2, sy(v0) + 38, std::string(1, axis_names[iu]), "middle", 13, " font-style=\"italic\"");
  svg += text(sx(u0) - 44, sy(0.5 * (v0 + v1)), std::string(1, axis_names[iv]), "middle", 13, " font-style=\"italic\"");

  // Legend, right of the picture.
  const double lx = left + drawn_width + 40;
  if (options.colour_by_subdomain) {
    svg += text(lx, top + 6, "subdomain", "start", 13);
    double y = top + 20;
    std::size_t shown = 0;
    for (int ref : subdomains_seen) {
      if (shown++ == 20) {
        svg += text(lx, y + 10, "…", "start", 12);
        break;
      }
      svg += rect(lx, y, 16, 12, subdomain_colour(subdomain_index[ref]), " stroke=\"#1a1a1a\" stroke-width=\"0.5\"");
      svg += text(lx + 24, y + 10, std::to_string(ref), "start", 12);
      y += 18;
    }
  } else {
    // A vertical colour bar, quality_min at the bottom.
    const double bar_top = top + 20, bar_height = std::min(std::max(drawn_height, 260.0) - 60.0, 320.0);
    svg += "<defs><linearGradient id=\"quality_scale\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
    for (int i = 0; i <= 20; ++i)
      svg += "<stop offset=\"" + num(i / 20.0, 2) + "\" stop-color=\"" + hex(colour_map(i / 20.0)) + "\"/>";
    svg += "</linearGradient></defs>\n";
    svg += text(lx, top + 6, escape(options.scale_name), "start", 13);
    svg += rect(lx, bar_top, 20, bar_height, "url(#quality_scale)", " stroke=\"#1a1a1a\" stroke-width=\"0.5\"");
    for (int i = 0; i <= 5; ++i) {
      const double q = options.quality_min + i / 5.0 * q_range;
      const double y = bar_top + bar_height - i / 5.0 * bar_height;
      svg += line(lx + 20, y, lx + 25, y);
      svg += text(lx + 29, y + 4, label(q), "start", 11);
    }
    if (options.negative_is_inverted) {
      svg += rect(lx, bar_top + bar_height + 16, 20, 12, inverted_colour, " stroke=\"#1a1a1a\" stroke-width=\"0.5\"");
      svg += text(lx + 29, bar_top + bar_height + 26, "< 0 (inverted): " + std::to_string(inverted), "start", 11);
    }
    if (undefined > 0)
      svg += text(lx + 29, bar_top + bar_height + 42, "undefined: " + std::to_string(undefined), "start", 11);
  }
  svg += "</svg>\n";
  return svg;
}

/// cut_svg coloured by the UGAWG quality of each tet in the given vertex
/// metrics, cutting at p[axis] = value (axis 0, 1, 2 for x, y, z).
inline std::string cut_svg(const Mesh_data& mesh, std::span<const Metric_3> vertex_metrics, int axis, double value,
                           const std::string& title, std::optional<std::array<double, 4>> window = std::nullopt) {
  if (axis < 0 || axis > 2) throw Error("cut_svg: the cut axis must be 0, 1 or 2 (x, y or z), got " + std::to_string(axis));
  const std::vector<double> quality = ugawg_tet_qualities(mesh, vertex_metrics);
  Cut_options options;
  options.axis = static_cast<Cut_axis>(axis);
  options.value = value;
  options.title = title;
  options.window = window;
  return cut_svg(mesh, quality, options);
}

}  // namespace Anisotropic_remeshing_3

#endif
