// Tests of io/vtu.h: the VTK XML UnstructuredGrid writer. The files are
// parsed back here (ASCII and appended raw binary) to check counts and values.
#include <Anisotropic_remeshing_3/io/vtu.h>

#include <gtest/gtest.h>

#include "test_files.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace Anisotropic_remeshing_3;

namespace {

class Vtu_io : public ar3_test::Temp_dir_test {};

using ar3_test::error_of;

using ar3_test::slurp;

/// Reads back what write_vtu wrote: enough XML to find an array by name,
/// in either encoding. Values are returned as doubles (exact for the
/// integers and doubles written here).
class Vtu_file {
 public:
  explicit Vtu_file(const std::string& p) : text(slurp(p)) {
    std::size_t appended = text.find("<AppendedData encoding=\"raw\">");
    if (appended != std::string::npos) base_ = text.find('_', appended) + 1;
  }

  std::uint64_t attribute(const std::string& name, std::size_t from = 0) const {
    std::size_t at = text.find(name + "=\"", from);
    EXPECT_NE(at, std::string::npos) << name;
    return std::stoull(text.substr(at + name.size() + 2));
  }
  std::string string_attribute(const std::string& name, std::size_t from) const {
    std::size_t at = text.find(name + "=\"", from) + name.size() + 2;
    return text.substr(at, text.find('"', at) - at);
  }

  std::size_t header_of(const std::string& array) const {
    std::size_t at = text.find("Name=\"" + array + "\"");
    EXPECT_NE(at, std::string::npos) << "no array " << array;
    return text.rfind("<DataArray", at);
  }

  int components(const std::string& array) const {
    std::size_t h = header_of(array);
    std::size_t end = text.find('>', h);
    std::size_t c = text.find("NumberOfComponents=\"", h);
    return c < end ? int(attribute("NumberOfComponents", h)) : 1;
  }

  std::vector<double> values(const std::string& array) const {
    std::size_t h = header_of(array);
    std::string type = string_attribute("type", h);
    std::string format = string_attribute("format", h);
    std::vector<double> out;
    if (format == "ascii") {
      const char* p = text.data() + text.find('>', h) + 1;
      const char* end = text.data() + text.find("</DataArray>", h);
      while (p < end) {
        while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
        if (p == end) break;
        double v;
        auto r = std::from_chars(p, end, v);
        EXPECT_EQ(r.ec, std::errc());
        out.push_back(v);
        p = r.ptr;
      }
      return out;
    }
    EXPECT_EQ(format, "appended");
    std::size_t at = base_ + attribute("offset", h);
    std::uint64_t bytes;
    std::memcpy(&bytes, text.data() + at, 8);
    at += 8;
    auto read = [&](auto sample) {
      using T = decltype(sample);
      for (std::uint64_t i = 0; i < bytes / sizeof(T); ++i) {
        T v;
        std::memcpy(&v, text.data() + at + i * sizeof(T), sizeof(T));
        out.push_back(static_cast<double>(v));
      }
    };
    if (type == "Float64") read(double());
    else if (type == "Int64") read(std::int64_t());
    else if (type == "Int32") read(std::int32_t());
    else if (type == "UInt8") read(std::uint8_t());
    else ADD_FAILURE() << "unknown type " << type;
    return out;
  }

  std::string text;

 private:
  std::size_t base_ = 0;
};

Mesh_data two_tets() {
  Mesh_data m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 1.0 / 3.0, -1e-300}};
  m.point_refs = {1, 2, 3, 4, 5};
  m.tetrahedra = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.tetrahedron_refs = {7, 8};
  m.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 2, 4}};
  m.triangle_refs = {11, 12, 13};
  return m;
}

io::Vtu_fields some_fields() {
  io::Vtu_fields f;
  Field_data metric{"metric", Field_kind::symmetric_tensor, {}};
  Field_data speed{"speed", Field_kind::vector, {}};
  Field_data unnamed{"", Field_kind::scalar, {}};
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 6; ++k) metric.values.push_back(10 * i + k);  // xx xy yy xz yz zz
    for (int k = 0; k < 3; ++k) speed.values.push_back(i + 0.25 * k);
    unnamed.values.push_back(i * 0.1);
  }
  f.point_fields = {metric, speed, unnamed};
  f.cell_fields = {{"quality", {0.5, 0.75}}};
  f.int_cell_fields = {{"color", {3, 4}}};
  return f;
}

}  // namespace

TEST_F(Vtu_io, AsciiHoldsTheMeshAndFields) {
  Mesh_data m = two_tets();
  io::write_vtu(path("a.vtu"), m, some_fields(), {.binary = false});
  Vtu_file f(path("a.vtu"));
  EXPECT_EQ(f.text.rfind("<?xml", 0), 0u);
  EXPECT_HAS(f.text, "</VTKFile>\n");
  EXPECT_EQ(f.attribute("NumberOfPoints"), 5u);
  EXPECT_EQ(f.attribute("NumberOfCells"), 2u);
  EXPECT_EQ(f.values("connectivity"), (std::vector<double>{0, 1, 2, 3, 1, 2, 3, 4}));
  EXPECT_EQ(f.values("offsets"), (std::vector<double>{4, 8}));
  EXPECT_EQ(f.values("types"), (std::vector<double>{10, 10}));
  std::vector<double> points = f.values("Points");
  ASSERT_EQ(points.size(), 15u);
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(points[3 * i + k]), std::bit_cast<std::uint64_t>(m.points[i][k]));
  EXPECT_EQ(f.values("quality"), (std::vector<double>{0.5, 0.75}));
  EXPECT_EQ(f.values("color"), (std::vector<double>{3, 4}));
  EXPECT_EQ(f.components("speed"), 3);
  EXPECT_EQ(f.values("field_3").size(), 5u);  // unnamed field gets a name
}

TEST_F(Vtu_io, RefsArePointAndCellData) {
  io::write_vtu(path("a.vtu"), two_tets(), {}, {.binary = false});
  Vtu_file f(path("a.vtu"));
  std::size_t point_data = f.text.find("<PointData>"), cell_data = f.text.find("<CellData>");
  std::size_t first_ref = f.text.find("Name=\"ref\""), second_ref = f.text.find("Name=\"ref\"", first_ref + 1);
  EXPECT_LT(point_data, first_ref);
  EXPECT_LT(first_ref, cell_data);
  EXPECT_LT(cell_data, second_ref);
  EXPECT_EQ(f.values("ref"), (std::vector<double>{1, 2, 3, 4, 5}));  // the first: point data
}

TEST_F(Vtu_io, TensorsBecomeNineComponents) {
  io::write_vtu(path("a.vtu"), two_tets(), some_fields(), {.binary = false});
  Vtu_file f(path("a.vtu"));
  EXPECT_EQ(f.components("metric"), 9);
  std::vector<double> t = f.values("metric");
  ASSERT_EQ(t.size(), 45u);
  // Vertex 1: Medit xx xy yy xz yz zz = 10 11 12 13 14 15.
  std::vector<double> row_major(t.begin() + 9, t.begin() + 18);
  EXPECT_EQ(row_major, (std::vector<double>{10, 11, 13, 11, 12, 14, 13, 14, 15}));
}

TEST_F(Vtu_io, BinaryMatchesAscii) {
  Mesh_data m = two_tets();
  io::write_vtu(path("a.vtu"), m, some_fields(), {.binary = false, .boundary_triangles = true});
  io::write_vtu(path("b.vtu"), m, some_fields(), {.binary = true, .boundary_triangles = true});
  Vtu_file a(path("a.vtu")), b(path("b.vtu"));
  EXPECT_HAS(b.text, "format=\"appended\"");
  EXPECT_HAS(b.text, "header_type=\"UInt64\"");
  for (const char* name : {"Points", "connectivity", "offsets", "types", "metric", "speed", "field_3", "color"})
    EXPECT_EQ(a.values(name), b.values(name)) << name;
  std::vector<double> qa = a.values("quality"), qb = b.values("quality");
  ASSERT_EQ(qa.size(), 5u);
  ASSERT_EQ(qb.size(), 5u);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(qa[i], qb[i]);
  for (int i = 2; i < 5; ++i) EXPECT_TRUE(std::isnan(qb[i]));  // triangles: no quality
}

TEST_F(Vtu_io, BoundaryTrianglesAsCells) {
  Mesh_data m = two_tets();
  io::Vtu_fields fields;
  fields.cell_fields = {{"per_cell", {1, 2, 3, 4, 5}}};
  io::write_vtu(path("b.vtu"), m, fields, {.boundary_triangles = true});
  Vtu_file f(path("b.vtu"));
  EXPECT_EQ(f.attribute("NumberOfCells"), 5u);
  EXPECT_EQ(f.values("types"), (std::vector<double>{10, 10, 5, 5, 5}));
  EXPECT_EQ(f.values("offsets"), (std::vector<double>{4, 8, 11, 14, 17}));
  std::vector<double> c = f.values("connectivity");
  EXPECT_EQ(std::vector<double>(c.begin() + 8, c.end()), (std::vector<double>{0, 1, 2, 0, 1, 3, 1, 2, 4}));
  EXPECT_EQ(f.values("per_cell"), (std::vector<double>{1, 2, 3, 4, 5}));
}

TEST_F(Vtu_io, RejectsFieldsOfTheWrongSize) {
  io::Vtu_fields fields;
  fields.point_fields = {{"bad", Field_kind::vector, {1, 2, 3}}};
  std::string e = error_of([&] { io::write_vtu(path("x.vtu"), two_tets(), fields); });
  EXPECT_HAS(e, "x.vtu: cannot write: point field 'bad' has 3 values, expected 15 (5 points of vector)");
  fields.point_fields.clear();
  fields.cell_fields = {{"q", {1, 2, 3}}};
  e = error_of([&] { io::write_vtu(path("x.vtu"), two_tets(), fields); });
  EXPECT_HAS(e, "cell field 'q' has 3 values, expected 2 (one per tetrahedron)");
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(Vtu_io, EscapesNames) {
  io::Vtu_fields fields;
  fields.cell_fields = {{"a<b&\"c\"", {1, 2}}};
  io::write_vtu(path("a.vtu"), two_tets(), fields, {.binary = false});
  EXPECT_HAS(slurp(path("a.vtu")), "Name=\"a&lt;b&amp;&quot;c&quot;\"");
}

TEST_F(Vtu_io, EmptyMesh) {
  io::write_vtu(path("e.vtu"), Mesh_data{});
  Vtu_file f(path("e.vtu"));
  EXPECT_EQ(f.attribute("NumberOfPoints"), 0u);
  EXPECT_EQ(f.attribute("NumberOfCells"), 0u);
}
