// Tests of plot.h: plane sections of tets, and SVG pictures that are
// well-formed XML with one polygon per cut tet (counted here independently).
#include <Anisotropic_remeshing_3/io/medit.h>
#include <Anisotropic_remeshing_3/metric_fields/analytic_metric_field.h>
#include <Anisotropic_remeshing_3/plot.h>
#include <Anisotropic_remeshing_3/statistics.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ar3 = Anisotropic_remeshing_3;
using ar3::Cut_axis;
using ar3::Cut_options;
using ar3::Mesh_data;
using ar3::Metric_3;
using ar3::Vector_3;

namespace {

Mesh_data plot_cube_linear_00() { return ar3::io::read_medit_mesh(AR3_DATA_DIR "/cube-linear-00.mesh"); }

std::vector<Metric_3> linear_metrics(const Mesh_data& mesh) {
  std::vector<Metric_3> m;
  for (const auto& p : mesh.points) m.push_back(ar3::ugawg::linear(Vector_3(p[0], p[1], p[2])));
  return m;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

/// Tets the plane {p[axis] = value} cuts, by the rule documented for
/// tet_plane_section, counted from the coordinates alone: the plane strictly
/// between the lowest and highest vertex, or three vertices on it and the
/// fourth below.
std::size_t tets_cut(const Mesh_data& mesh, int axis, double value) {
  std::size_t n = 0;
  for (const auto& t : mesh.tetrahedra) {
    double lo = 1e300, hi = -1e300;
    int on = 0, below = 0;
    for (auto v : t) {
      const double c = mesh.points[v][axis];
      lo = std::min(lo, c), hi = std::max(hi, c);
      on += c == value;
      below += c < value;
    }
    if ((lo < value && value < hi) || (on == 3 && below == 1)) ++n;
  }
  return n;
}

/// Checks that every tag is closed in order (<a> ... </a>, or <a/>), outside
/// quoted attribute values; text content is not checked. Returns "" or the problem.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> open;
  std::size_t i = 0;
  while ((i = s.find('<', i)) != std::string::npos) {
    std::size_t j = i + 1;
    char quote = 0;
    for (; j < s.size(); ++j) {
      if (quote) {
        if (s[j] == quote) quote = 0;
      } else if (s[j] == '"' || s[j] == '\'') {
        quote = s[j];
      } else if (s[j] == '>') {
        break;
      } else if (s[j] == '<') {
        return "'<' inside a tag at " + std::to_string(j);
      }
    }
    if (j >= s.size()) return "unterminated tag at " + std::to_string(i);
    const std::string tag = s.substr(i + 1, j - i - 1);
    if (tag.empty()) return "empty tag at " + std::to_string(i);
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) return "</" + name + "> closes " + (open.empty() ? "nothing" : open.back());
      open.pop_back();
    } else if (tag.back() != '/' && tag[0] != '?' && tag[0] != '!') {
      open.push_back(tag.substr(0, tag.find_first_of(" \n\t")));
    }
    i = j + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  // No raw '&' outside entities.
  for (std::size_t k = s.find('&'); k != std::string::npos; k = s.find('&', k + 1)) {
    const std::size_t semicolon = s.find(';', k);
    if (semicolon == std::string::npos || semicolon - k > 6) return "raw '&' at " + std::to_string(k);
  }
  return "";
}

void expect_svg_document(const std::string& svg) {
  EXPECT_EQ(svg.rfind("<svg", 0), 0u) << svg.substr(0, 80);
  std::string end = svg;
  while (!end.empty() && std::isspace(static_cast<unsigned char>(end.back()))) end.pop_back();
  EXPECT_TRUE(end.size() >= 6 && end.compare(end.size() - 6, 6, "</svg>") == 0);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
  EXPECT_EQ(count(svg, "<svg"), 1u);
}

double signed_area(const std::vector<std::array<double, 2>>& polygon) {
  double a = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& p = polygon[i];
    const auto& q = polygon[(i + 1) % polygon.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a;
}

/// Converts an SVG to PNG with rsvg-convert when the machine has it (a real
/// SVG parser: it fails on malformed files). Returns false when it is absent.
bool rsvg_available() { return std::system("command -v rsvg-convert > /dev/null 2>&1") == 0; }

}  // namespace

// ---- Plane sections of one tet ------------------------------------------------------

TEST(TetPlaneSection, TriangleOfTheCornerTet) {
  const std::array<Vector_3, 4> p = {Vector_3(0, 0, 0), Vector_3(1, 0, 0), Vector_3(0, 1, 0), Vector_3(0, 0, 1)};
  const auto section = ar3::tet_plane_section(p, Cut_axis::z, 0.5);
  ASSERT_EQ(section.size(), 3u);
  EXPECT_NEAR(signed_area(section), 0.125, 1e-15);  // counter-clockwise, legs 0.5
  // An x-cut, seen in (y, z).
  const auto x_section = ar3::tet_plane_section(p, Cut_axis::x, 0.25);
  ASSERT_EQ(x_section.size(), 3u);
  EXPECT_NEAR(signed_area(x_section), 0.5 * 0.75 * 0.75, 1e-15);
  // A plane missing the tet, or touching it at a vertex only.
  EXPECT_TRUE(ar3::tet_plane_section(p, Cut_axis::z, 1.5).empty());
  EXPECT_TRUE(ar3::tet_plane_section(p, Cut_axis::z, 1.0).empty());
  // Its face z = 0 on the plane, the tet above it: not drawn; mirrored below: the face.
  EXPECT_TRUE(ar3::tet_plane_section(p, Cut_axis::z, 0.0).empty());
  std::array<Vector_3, 4> below = p;
  below[3] = Vector_3(0, 0, -1);
  const auto face = ar3::tet_plane_section(below, Cut_axis::z, 0.0);
  ASSERT_EQ(face.size(), 3u);
  EXPECT_NEAR(signed_area(face), 0.5, 1e-15);
}

TEST(TetPlaneSection, QuadrilateralWhenTwoVerticesAreOnEachSide) {
  // The regular tet of edge √2 inscribed in the unit cube, cut at mid-height:
  // the midpoints of the four edges joining z = 0 to z = 1, (0.5, 0), (0, 0.5),
  // (1, 0.5), (0.5, 1), make a square with unit diagonals: area 0.5.
  const std::array<Vector_3, 4> p = {Vector_3(0, 0, 0), Vector_3(1, 1, 0), Vector_3(1, 0, 1), Vector_3(0, 1, 1)};
  const auto quad = ar3::tet_plane_section(p, Cut_axis::z, 0.5);
  ASSERT_EQ(quad.size(), 4u);
  EXPECT_NEAR(signed_area(quad), 0.5, 1e-15);
  // Elsewhere the section is a rectangle of sides √2·z and √2·(1 − z).
  EXPECT_NEAR(signed_area(ar3::tet_plane_section(p, Cut_axis::z, 0.25)), 2.0 * 0.25 * 0.75, 1e-15);
  // An edge in the plane and the other two vertices on either side: a triangle.
  const std::array<Vector_3, 4> q = {Vector_3(0, 0, 0), Vector_3(1, 0, 0), Vector_3(0, 1, -1), Vector_3(0, 1, 1)};
  const auto triangle = ar3::tet_plane_section(q, Cut_axis::z, 0.0);
  ASSERT_EQ(triangle.size(), 3u);
  EXPECT_NEAR(signed_area(triangle), 0.5, 1e-15);
}

// ---- Cuts of a real mesh ------------------------------------------------------------

TEST(CutSvg, OnePolygonPerCutTet) {
  const Mesh_data mesh = plot_cube_linear_00();
  const std::vector<double> quality = ar3::ugawg_tet_qualities(mesh, linear_metrics(mesh));
  struct Case {
    Cut_axis axis;
    double value;
  };
  // Between grid layers, and exactly on a layer of vertices (the file's 0.333333333333333).
  const double layer = mesh.points[16][2];
  ASSERT_NEAR(layer, 1.0 / 3.0, 1e-12);
  for (const Case c : {Case{Cut_axis::z, 0.41}, Case{Cut_axis::x, 0.5}, Case{Cut_axis::y, 0.2},
                       Case{Cut_axis::z, layer}, Case{Cut_axis::z, 0.0}, Case{Cut_axis::x, 1.0},
                       Case{Cut_axis::z, 7.0}}) {
    Cut_options options;
    options.axis = c.axis;
    options.value = c.value;
    options.title = "cube-linear-00 & <friends>";  // escaped in the picture
    const std::string svg = ar3::cut_svg(mesh, quality, options);
    expect_svg_document(svg);
    const std::size_t expected = tets_cut(mesh, static_cast<int>(c.axis), c.value);
    EXPECT_EQ(count(svg, "<polygon"), expected) << "axis " << static_cast<int>(c.axis) << " value " << c.value;
    EXPECT_NE(svg.find("&amp; &lt;friends&gt;"), std::string::npos);
    if (c.value == 0.41) {
      EXPECT_GT(expected, 0u);
    }
    if (c.value == 7.0) {
      EXPECT_EQ(expected, 0u);
    }
  }
  // The face layer z = 0 (the bottom boundary) has no tet below it: nothing;
  // the layer z = 1/3 shows its faces from the tets below: as many as cut it.
  EXPECT_EQ(tets_cut(mesh, 2, 0.0), 0u);
  EXPECT_GT(tets_cut(mesh, 2, layer), 0u);
}

TEST(CutSvg, WidthAndAspectRatio) {
  const Mesh_data mesh = plot_cube_linear_00();
  const std::vector<double> quality = ar3::ugawg_tet_qualities(mesh, linear_metrics(mesh));
  Cut_options options;
  options.width = 1000;
  const std::string svg = ar3::cut_svg(mesh, quality, options);
  EXPECT_NE(svg.find("width=\"1000\""), std::string::npos);
  // The unit square is drawn as a square: the domain box's rect is as wide as high.
  const std::size_t box = svg.find("fill=\"#f4f4f4\"");
  ASSERT_NE(box, std::string::npos);
  const std::size_t start = svg.rfind("<rect", box);
  const std::string rect = svg.substr(start, box - start);
  auto attribute = [&](const std::string& name) {
    const std::size_t at = rect.find(name + "=\"");
    return std::stod(rect.substr(at + name.size() + 2));
  };
  EXPECT_NEAR(attribute("width"), attribute("height"), 0.02);
  EXPECT_GT(attribute("width"), 500.0);
}

TEST(CutSvg, WindowZoomsAndClips) {
  const Mesh_data mesh = plot_cube_linear_00();
  const std::vector<double> quality = ar3::ugawg_tet_qualities(mesh, linear_metrics(mesh));
  Cut_options options;
  options.value = 0.41;
  const std::string whole = ar3::cut_svg(mesh, quality, options);
  // The lower-left quarter of the square: fewer polygons, clipped, and the
  // axis ticks reach 0.5.
  options.window = std::array<double, 4>{0.0, 0.5, 0.0, 0.5};
  const std::string zoom = ar3::cut_svg(mesh, quality, options);
  expect_svg_document(zoom);
  EXPECT_LT(count(zoom, "<polygon"), count(whole, "<polygon"));
  EXPECT_GT(count(zoom, "<polygon"), 0u);
  EXPECT_NE(zoom.find("clip-path=\"url(#window)\""), std::string::npos);
  EXPECT_EQ(whole.find("clip-path"), std::string::npos);
  EXPECT_NE(zoom.find(">0.5<"), std::string::npos);
  // A window that sees none of the cut: no polygon.
  options.window = std::array<double, 4>{5.0, 6.0, 5.0, 6.0};
  EXPECT_EQ(count(ar3::cut_svg(mesh, quality, options), "<polygon"), 0u);
  // An empty window is refused.
  options.window = std::array<double, 4>{0.5, 0.5, 0.0, 1.0};
  EXPECT_THROW(ar3::cut_svg(mesh, quality, options), ar3::Error);
}

// A long title is squeezed into the picture (textLength no wider than it);
// a short one is left as it is.
TEST(CutSvg, LongTitlesFitThePicture) {
  const Mesh_data mesh = plot_cube_linear_00();
  const std::vector<double> quality = ar3::ugawg_tet_qualities(mesh, linear_metrics(mesh));
  Cut_options options;
  options.title = "short";
  EXPECT_EQ(ar3::cut_svg(mesh, quality, options).find("textLength"), std::string::npos);
  options.width = 500;
  options.title = std::string(200, 'W') + " · the adapted mesh of a long run";
  const std::string svg = ar3::cut_svg(mesh, quality, options);
  expect_svg_document(svg);
  const std::size_t at = svg.find("textLength=\"");
  ASSERT_NE(at, std::string::npos);
  const double fitted = std::stod(svg.substr(at + 12));
  EXPECT_GT(fitted, 100.0);
  EXPECT_LE(fitted, 500.0 - 20.0);
  EXPECT_NE(svg.find("lengthAdjust=\"spacingAndGlyphs\"", at), std::string::npos);
  // The histograms too.
  const ar3::Mesh_statistics stats = ar3::compute_statistics(mesh, linear_metrics(mesh));
  const std::string histogram = ar3::quality_histogram_svg(stats, std::string(300, 'x'));
  EXPECT_NE(histogram.find("textLength=\""), std::string::npos);
  EXPECT_EQ(ar3::quality_histogram_svg(stats, "cube").find("textLength"), std::string::npos);
}

TEST(CutSvg, ColourBySubdomain) {
  Mesh_data mesh = plot_cube_linear_00();
  for (std::size_t k = 0; k < mesh.tetrahedra.size(); ++k) mesh.tetrahedron_refs[k] = k % 2 ? 7 : 3;
  Cut_options options;
  options.colour_by_subdomain = true;
  const std::string svg = ar3::cut_svg(mesh, std::span<const double>{}, options);
  expect_svg_document(svg);
  EXPECT_EQ(count(svg, "<polygon"), tets_cut(mesh, 2, 0.5));
  EXPECT_NE(svg.find("subdomain"), std::string::npos);
  EXPECT_NE(svg.find(">3</text>"), std::string::npos);
  EXPECT_NE(svg.find(">7</text>"), std::string::npos);
}

TEST(CutSvg, MetricOverloadAndErrors) {
  const Mesh_data mesh = plot_cube_linear_00();
  const std::vector<Metric_3> metrics = linear_metrics(mesh);
  const std::string svg = ar3::cut_svg(mesh, metrics, 1, 0.45, "title");
  expect_svg_document(svg);
  EXPECT_EQ(count(svg, "<polygon"), tets_cut(mesh, 1, 0.45));
  EXPECT_THROW(ar3::cut_svg(mesh, metrics, 3, 0.5, "title"), ar3::Error);
  const std::vector<double> too_few(5, 0.5);
  EXPECT_THROW(ar3::cut_svg(mesh, too_few, Cut_options{}), ar3::Error);
}

TEST(CutSvg, InvertedTetsStandOut) {
  Mesh_data mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.tetrahedra = {{0, 1, 2, 3}};
  const std::vector<double> quality = {-0.5};
  const std::string svg = ar3::cut_svg(mesh, quality, Cut_options{});
  expect_svg_document(svg);
  EXPECT_EQ(count(svg, "<polygon"), 1u);
  EXPECT_NE(svg.find(std::string("fill=\"") + ar3::plot_detail::inverted_colour + "\"/>"), std::string::npos);
  EXPECT_NE(svg.find("(inverted): 1"), std::string::npos);
}

TEST(ColourMap, EndsAndInterpolation) {
  namespace pd = ar3::plot_detail;
  EXPECT_EQ(pd::hex(pd::colour_map(0.0)), "#440154");  // viridis ends
  EXPECT_EQ(pd::hex(pd::colour_map(1.0)), "#fde725");
  EXPECT_EQ(pd::hex(pd::colour_map(-3.0)), "#440154");  // clamped
  EXPECT_EQ(pd::hex(pd::colour_map(7.0)), "#fde725");
  EXPECT_EQ(pd::hex(pd::colour_map(std::nan(""))), "#440154");
  // Between the last two samples (0.9 and 1): their mean, not a read past the table.
  const pd::Colour a = pd::colour_map(0.9), b = pd::colour_map(1.0), m = pd::colour_map(0.95);
  EXPECT_NEAR(m.r, 0.5 * (a.r + b.r), 1e-12);
  EXPECT_NEAR(m.g, 0.5 * (a.g + b.g), 1e-12);
  EXPECT_NEAR(m.b, 0.5 * (a.b + b.b), 1e-12);
  // Brightness grows along the map (readable in grey).
  double previous = -1.0;
  for (int i = 0; i <= 100; ++i) {
    const pd::Colour c = pd::colour_map(i / 100.0);
    const double luminance = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(luminance, previous) << i;
    previous = luminance;
  }
}

// ---- Histograms -----------------------------------------------------------------------

TEST(HistogramSvg, QualityAndLength) {
  const Mesh_data mesh = plot_cube_linear_00();
  const ar3::Mesh_statistics s = ar3::compute_statistics(mesh, linear_metrics(mesh));
  const std::string quality = ar3::quality_histogram_svg(s, "cube-linear-00 (linear)");
  expect_svg_document(quality);
  EXPECT_NE(quality.find(">108</text>"), std::string::npos);  // [0.4, 0.5)
  EXPECT_NE(quality.find(">54</text>"), std::string::npos);   // [0.3, 0.4)
  EXPECT_NE(quality.find("&lt; 0"), std::string::npos);
  // One bar slot per bin and one for "< 0": 11 count labels of size 10.
  EXPECT_EQ(count(quality, "font-size=\"10\""), 11u);

  const std::string length = ar3::length_histogram_svg(s, "cube-linear-00 (linear)");
  expect_svg_document(length);
  EXPECT_NE(length.find(">279</text>"), std::string::npos);
  EXPECT_NE(length.find("unit range"), std::string::npos);
  EXPECT_NE(length.find("≥ 3"), std::string::npos);
  EXPECT_EQ(count(length, "font-size=\"10\""), static_cast<std::size_t>(ar3::Mesh_statistics::length_bins));

  // An empty mesh still gives a valid picture.
  const ar3::Mesh_statistics empty = ar3::compute_statistics(Mesh_data{}, std::span<const Metric_3>{});
  expect_svg_document(ar3::quality_histogram_svg(empty, ""));
  expect_svg_document(ar3::length_histogram_svg(empty, ""));
}

// ---- Files ------------------------------------------------------------------------------

TEST(WriteTextFile, WritesAtomically) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "ar3_plot_test";
  std::filesystem::create_directories(folder);
  const std::string path = (folder / "picture.svg").string();
  ar3::write_text_file(path, "<svg></svg>\n");
  ar3::write_text_file(path, "<svg>2</svg>\n");  // replaces
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "<svg>2</svg>\n");
  // Only the target is left, no temporary file.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1u);
  EXPECT_THROW(ar3::write_text_file((folder / "no-such-folder" / "x.svg").string(), "x"), ar3::Error);
  std::filesystem::remove_all(folder);
}

TEST(WriteTextFile, RsvgRendersThePictures) {
  if (!rsvg_available()) GTEST_SKIP() << "rsvg-convert not installed (apt package librsvg2-bin)";
  const Mesh_data mesh = plot_cube_linear_00();
  const std::vector<Metric_3> metrics = linear_metrics(mesh);
  const ar3::Mesh_statistics s = ar3::compute_statistics(mesh, metrics);
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "ar3_plot_rsvg_test";
  std::filesystem::create_directories(folder);
  const std::pair<std::string, std::string> pictures[] = {
      {"quality", ar3::quality_histogram_svg(s, "cube-linear-00")},
      {"length", ar3::length_histogram_svg(s, "cube-linear-00")},
      {"cut", ar3::cut_svg(mesh, metrics, 2, 0.41, "cube-linear-00")}};
  for (const auto& [name, svg] : pictures) {
    const std::string in = (folder / (name + ".svg")).string(), out = (folder / (name + ".png")).string();
    ar3::write_text_file(in, svg);
    EXPECT_EQ(std::system(("rsvg-convert -o '" + out + "' '" + in + "' 2>/dev/null").c_str()), 0) << name;
    EXPECT_GT(std::filesystem::file_size(out), 1000u) << name;
  }
  std::filesystem::remove_all(folder);
}
