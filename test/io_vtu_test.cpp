// Tests of io/vtu.h and io/vtu_reader.h: the VTK XML UnstructuredGrid writer
// and reader. The written files are parsed back here too (ASCII and appended
// raw binary) to check counts and values independently of the reader, and
// meshio reads them and writes files for the reader.
#include <Anisotropic_remeshing_3/io/vtu.h>
#include <Anisotropic_remeshing_3/io/vtu_reader.h>

#include <gtest/gtest.h>

#include "meshio_helper.h"
#include "test_files.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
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

TEST_F(Vtu_io, TriangleValuesFromTheirTets) {
  Mesh_data m = two_tets();
  io::Vtu_fields fields;
  fields.cell_fields = {{"quality", {0.5, 0.75}}};
  fields.int_cell_fields = {{"subdomain", {7, 8}}};
  io::write_vtu(path("a.vtu"), m, fields, {.binary = false, .boundary_triangles = true, .triangle_values_from_tets = true});
  Vtu_file f(path("a.vtu"));
  // Triangles 0 1 2 and 0 1 3 are faces of tet 1; 1 2 4 of tet 2.
  EXPECT_EQ(f.values("quality"), (std::vector<double>{0.5, 0.75, 0.5, 0.5, 0.75}));
  EXPECT_EQ(f.values("subdomain"), (std::vector<double>{7, 8, 7, 7, 8}));
  std::vector<double> refs;
  std::size_t cell_data = f.text.find("<CellData>");
  EXPECT_NE(f.text.find("Name=\"ref\"", cell_data), std::string::npos);
}

// ---- reading ----------------------------------------------------------------

namespace {

std::string base64_of(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[v & 63] : '=';
  }
  return out;
}

template <class T>
std::string bytes_of(const std::vector<T>& v, bool big_endian = false) {
  std::string out;
  for (T x : v) {
    char b[sizeof(T)];
    std::memcpy(b, &x, sizeof(T));
    if (big_endian) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
  }
  return out;
}

/// One tetrahedron and one triangle in a hand-made file: `array(type, name,
/// components, values...)` renders each DataArray in the encoding under test.
struct Hand_made {
  explicit Hand_made(std::string e, bool big = false, bool h64 = false)
      : encoding(std::move(e)), big_endian(big), header64(h64) {}
  std::string encoding;  // ascii, binary, binary-apart, appended-raw, appended-base64
  bool big_endian = false;
  bool header64 = false;
  std::string appended;
  std::size_t zlib_block = 0;  // > 0: compressor="vtkZLibDataCompressor", blocks of this many bytes

  template <class W>
  std::string words(const std::vector<std::uint64_t>& v) const {
    std::vector<W> w(v.begin(), v.end());
    return bytes_of(w, big_endian);
  }
#ifdef AR3_HAVE_ZLIB
  /// VTK's compressed layout: the blocks header, then the blocks' zlib streams.
  std::pair<std::string, std::string> compressed(const std::string& data) const {
    std::vector<std::uint64_t> header{(data.size() + zlib_block - 1) / zlib_block, zlib_block, data.size() % zlib_block};
    std::string blocks;
    for (std::size_t at = 0; at < data.size(); at += zlib_block) {
      const std::size_t n = std::min(zlib_block, data.size() - at);
      std::vector<unsigned char> z(compressBound(uLong(n)));
      uLongf length = uLongf(z.size());
      EXPECT_EQ(compress(z.data(), &length, reinterpret_cast<const Bytef*>(data.data() + at), uLong(n)), Z_OK);
      blocks.append(reinterpret_cast<const char*>(z.data()), length);
      header.push_back(length);
    }
    return {header64 ? words<std::uint64_t>(header) : words<std::uint32_t>(header), blocks};
  }
#endif

  template <class T>
  std::string array(const std::string& type, const std::string& name, int components, const std::vector<T>& v) {
    std::string head = "<DataArray type=\"" + type + "\" Name=\"" + name + "\" NumberOfComponents=\"" +
                       std::to_string(components) + "\"";
    std::string data = bytes_of(v, big_endian);
    std::string size = header64 ? bytes_of(std::vector<std::uint64_t>{data.size()}, big_endian)
                                : bytes_of(std::vector<std::uint32_t>{std::uint32_t(data.size())}, big_endian);
#ifdef AR3_HAVE_ZLIB
    if (zlib_block > 0 && encoding != "ascii") std::tie(size, data) = compressed(data);
#endif
    if (encoding == "ascii") {
      std::ostringstream text;
      for (T x : v) text << +x << ' ';
      return head + " format=\"ascii\">\n" + text.str() + "\n</DataArray>\n";
    }
    if (encoding == "binary") return head + " format=\"binary\">" + base64_of(size + data) + "</DataArray>\n";
    if (encoding == "binary-apart")
      return head + " format=\"binary\">\n  " + base64_of(size) + base64_of(data) + "\n</DataArray>\n";
    std::string offset = std::to_string(appended.size());
    appended += encoding == "appended-raw" ? size + data : base64_of(size) + base64_of(data);
    return head + " format=\"appended\" offset=\"" + offset + "\"/>\n";
  }

  std::string file() {
    std::string body = "<Piece NumberOfPoints=\"4\" NumberOfCells=\"2\">\n<PointData>" +
                       array<std::int32_t>("Int32", "medit:ref", 1, {5, 6, 7, 8}) + "</PointData>\n<CellData>" +
                       array<double>("Float64", "quality", 1, {0.5, 0.5}) +
                       array<std::int64_t>("Int64", "gmsh:physical", 1, {3, 11}) + "</CellData>\n<Points>" +
                       array<float>("Float32", "Points", 3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}) +
                       "</Points>\n<Cells>" + array<std::int64_t>("Int64", "connectivity", 1, {0, 1, 2, 3, 0, 2, 1}) +
                       array<std::uint32_t>("UInt32", "offsets", 1, {4, 7}) +
                       array<std::uint8_t>("UInt8", "types", 1, {10, 5}) + "</Cells>\n</Piece>\n";
    std::string out = std::string("<?xml version=\"1.0\"?>\n<!-- hand made -->\n<VTKFile type='UnstructuredGrid' "
                                  "version=\"1.0\" byte_order=\"") +
                      (big_endian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
                      (header64 ? "UInt64" : "UInt32") + "\"" +
                      (zlib_block > 0 ? " compressor=\"vtkZLibDataCompressor\"" : "") + ">\n<UnstructuredGrid>\n" +
                      body + "</UnstructuredGrid>\n";
    if (!appended.empty())
      out += std::string("<AppendedData encoding=\"") + (encoding == "appended-raw" ? "raw" : "base64") + "\">\n _" +
             appended + "\n</AppendedData>\n";
    return out + "</VTKFile>\n";
  }
};

}  // namespace

TEST_F(Vtu_io, ReadsEveryEncoding) {
  for (const char* encoding : {"ascii", "binary", "binary-apart", "appended-raw", "appended-base64"})
    for (bool big : {false, true})
      for (bool h64 : {false, true}) {
        SCOPED_TRACE(std::string(encoding) + (big ? " big-endian" : " little-endian") + (h64 ? " UInt64" : " UInt32"));
        Hand_made h{encoding, big, h64};
        const Mesh_data m = io::read_vtu(write_file("h.vtu", h.file()));
        EXPECT_EQ(m.points, (std::vector<std::array<double, 3>>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
        EXPECT_EQ(m.tetrahedra, (std::vector<std::array<Index, 4>>{{0, 1, 2, 3}}));
        EXPECT_EQ(m.tetrahedron_refs, (std::vector<int>{3}));
        EXPECT_EQ(m.triangles, (std::vector<std::array<Index, 3>>{{0, 2, 1}}));
        EXPECT_EQ(m.triangle_refs, (std::vector<int>{11}));
        EXPECT_EQ(m.point_refs, (std::vector<int>{5, 6, 7, 8}));
      }
}

#ifdef AR3_HAVE_ZLIB
TEST_F(Vtu_io, ReadsZlibCompressedData) {
  // Blocks of 16 bytes: several blocks per array, a partial last block or a
  // full one (the header's last size 0), and a one-block array (types).
  for (const char* encoding : {"binary", "binary-apart", "appended-raw", "appended-base64"})
    for (bool big : {false, true})
      for (bool h64 : {false, true})
        for (std::size_t block : {16, 32768}) {
          SCOPED_TRACE(std::string(encoding) + (big ? " big-endian" : " little-endian") + (h64 ? " UInt64" : " UInt32") +
                       " blocks of " + std::to_string(block));
          Hand_made h{encoding, big, h64};
          h.zlib_block = block;
          const std::string text = h.file();
          ASSERT_NE(text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
          const Mesh_data m = io::read_vtu(write_file("z.vtu", text));
          EXPECT_EQ(m.points, (std::vector<std::array<double, 3>>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
          EXPECT_EQ(m.tetrahedra, (std::vector<std::array<Index, 4>>{{0, 1, 2, 3}}));
          EXPECT_EQ(m.tetrahedron_refs, (std::vector<int>{3}));
          EXPECT_EQ(m.triangles, (std::vector<std::array<Index, 3>>{{0, 2, 1}}));
          EXPECT_EQ(m.triangle_refs, (std::vector<int>{11}));
          EXPECT_EQ(m.point_refs, (std::vector<int>{5, 6, 7, 8}));
        }
}

TEST_F(Vtu_io, RefusesBadCompressedData) {
  auto read = [&](const std::string& text) { return error_of([&] { io::read_vtu(write_file("bad.vtu", text)); }); };
  Hand_made h{"appended-raw"};
  h.zlib_block = 16;
  const std::string good = h.file();
  // The array 'types' (2 bytes of UInt8); its header: 1 block of 16 bytes, last 2, compressed
  // size c; then the stream.
  const std::size_t tag = good.find("Name=\"types\"");
  const std::size_t offset = std::stoul(good.substr(good.find("offset=\"", tag) + 8));
  const std::size_t data = good.find('_', good.find("<AppendedData")) + 1 + offset;
  std::uint32_t c;
  std::memcpy(&c, good.data() + data + 12, 4);
  std::string s = good;
  s[data + 16 + 2] ^= 0x55;  // inside the zlib stream
  EXPECT_HAS(read(s), "bad.vtu:15: DataArray 'types': compressed block 1 of 1: bad zlib stream");
  s = good;
  s[data + 8] = 3;  // the last block's size: 3 bytes, not 2
  EXPECT_HAS(read(s), "its compressed-blocks header says 3 bytes uncompressed, expected 2 (2 values of UInt8)");
  s = good;
  s[data + 3] = 1;  // 16M + 1 blocks
  EXPECT_HAS(read(s), "compressed-blocks header of 16777217 blocks of 16 bytes (last 2): expected 2 bytes");
  s = good;
  s[data + 12] = char(c - 3);  // the stream cut short
  EXPECT_HAS(read(s), "DataArray 'types': compressed block 1 of 1: inflates to more than 2 bytes, or its zlib stream is truncated");
  s = good;
  s[data + 14] = 1;  // the compressed size + 65536: more than the file has
  EXPECT_HAS(read(s), "bad.vtu: byte " + std::to_string(data + 16) + ": DataArray 'types': expected " +
                          std::to_string(c + 65536) + " bytes of compressed block 1 of 1, found");
  std::string lz4 = good;
  lz4.replace(lz4.find("vtkZLibDataCompressor"), 21, "vtkLZ4DataCompressor");
  EXPECT_HAS(read(lz4), "compressed data (compressor=\"vtkLZ4DataCompressor\") is not supported: expected vtkZLibDataCompressor");
}
#endif

TEST_F(Vtu_io, ReadsWhatItWrites) {
  Mesh_data m = two_tets();
  m.edges = {{0, 1}};
  m.edge_refs = {4};
  for (bool binary : {false, true}) {
    io::write_vtu(path("a.vtu"), m, some_fields(), {.binary = binary, .boundary_triangles = true});
    const Mesh_data r = io::read_vtu(path("a.vtu"));
    EXPECT_EQ(r.points, m.points);  // bit for bit, ASCII too
    EXPECT_EQ(r.point_refs, m.point_refs);
    EXPECT_EQ(r.tetrahedra, m.tetrahedra);
    EXPECT_EQ(r.tetrahedron_refs, m.tetrahedron_refs);
    EXPECT_EQ(r.triangles, m.triangles);
    EXPECT_EQ(r.triangle_refs, m.triangle_refs);
    EXPECT_TRUE(r.edges.empty());  // the writer does not write edges
  }
  io::write_vtu(path("e.vtu"), Mesh_data{});
  EXPECT_TRUE(io::read_vtu(path("e.vtu")).points.empty());
}

TEST_F(Vtu_io, BadInput) {
  auto read = [&](const std::string& text) {
    const std::string p = write_file("bad.vtu", text);
    return error_of([&] { io::read_vtu(p); });
  };
  Hand_made ascii{"ascii"};
  const std::string good = ascii.file();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  EXPECT_HAS(read(""), "bad.vtu:1: the file is empty");
  EXPECT_HAS(read("hello"), "bad.vtu:1: expected <VTKFile ...> at the start");
  EXPECT_HAS(read("<VTKFile type=\"PolyData\">"), "bad.vtu:1: VTKFile type=\"PolyData\": expected type=\"UnstructuredGrid\"");
#ifndef AR3_HAVE_ZLIB
  EXPECT_HAS(read("<VTKFile type=\"UnstructuredGrid\" compressor=\"vtkZLibDataCompressor\">"),
             "compressed data (compressor=\"vtkZLibDataCompressor\") is not supported (this program is built without zlib)");
#endif
  EXPECT_HAS(read("<VTKFile type=\"UnstructuredGrid\" compressor=\"vtkLZMADataCompressor\">"),
             "compressed data (compressor=\"vtkLZMADataCompressor\") is not supported");
  EXPECT_HAS(read("<VTKFile type=\"UnstructuredGrid\" byte_order=\"Middle\">"), "byte_order=\"Middle\": expected");
  EXPECT_HAS(read("<VTKFile type=\"UnstructuredGrid\" header_type=\"UInt16\">"), "header_type=\"UInt16\": expected");
  EXPECT_HAS(read("<VTKFile type=\"UnstructuredGrid\">"), "expected a <Piece NumberOfPoints=... NumberOfCells=...>, found end of file");
  EXPECT_HAS(read("<VTKFile type=\"UnstructuredGrid"), "bad.vtu:1: in the tag <VTKFile>: expected the closing quote");
  EXPECT_HAS(read("<VTKFile type=\"UnstructuredGrid\" <"), "expected an attribute name");
  EXPECT_HAS(read("<VTKFile type"), "expected '=' after the attribute type");
  EXPECT_HAS(read("<!-- x"), "expected the end of this comment");
  EXPECT_HAS(read(with("NumberOfCells=\"2\"", "")), "bad.vtu:5: the tag <Piece> has no NumberOfCells attribute");
  EXPECT_HAS(read(with("NumberOfCells=\"2\"", "NumberOfCells=\"-2\"")), "NumberOfCells=\"-2\": expected a non-negative integer");
  EXPECT_HAS(read(with("NumberOfPoints=\"4\"", "NumberOfPoints=\"4000\"")), "NumberOfPoints=\"4000\" NumberOfCells=\"2\": more than the file's");
  EXPECT_HAS(read(with("<Piece", "<Piece NumberOfPoints=\"4\" NumberOfCells=\"2\"></Piece><Piece")), "a second <Piece>");
  EXPECT_HAS(read(with("type=\"Float32\"", "type=\"Float128\"")), "DataArray type=\"Float128\": expected Int8");
  EXPECT_HAS(read(with("format=\"ascii\"", "format=\"zip\"")), "DataArray format=\"zip\": expected ascii, binary or appended");
  EXPECT_HAS(read(with("0 0 0 1 0 0", "0 0 nan 1 0 0")), "point 1: the z coordinate is not a finite number");
  EXPECT_HAS(read(with("0 0 0 1 0 0", "0 0 zero 1 0 0")), "DataArray 'Points': value 3: expected a real number, found 'zero'");
  EXPECT_HAS(read(with("0 0 0 1 0 0 0 1 0 0 0 1", "0 0 0 1 0 0 0 1 0 0 0")), "DataArray 'Points': expected 12 values, found 11");
  EXPECT_HAS(read(with("0 0 0 1 0 0 0 1 0 0 0 1", "0 0 0 1 0 0 0 1 0 0 0 1 9")), "expected 12 values, found more: '9'");
  EXPECT_HAS(read(with("NumberOfComponents=\"3\"", "NumberOfComponents=\"2\"")), "the points have 2 components: expected 3");
  EXPECT_HAS(read(with("Name=\"offsets\"", "Name=\"ends\"")), "expected a DataArray Name=\"offsets\" in <Cells>, found none");
  EXPECT_HAS(read(with("10 5", "12 5")), "cell 1: VTK type 12 is not supported: expected 10 (tetrahedron), 13 (wedge)");
  EXPECT_HAS(read(with("10 5", "13 5")), "cell 1 (VTK type 13) has 4 vertices: expected 6");
  EXPECT_HAS(read(with("10 5", "10 5.5")), "DataArray 'types': value 2 (a VTK cell type) is 5.5: expected an integer");
  EXPECT_HAS(read(with("4 7", "3 7")), "cell 1 (VTK type 10) has 3 vertices: expected 4");
  EXPECT_HAS(read(with("4 7", "4 2")), "DataArray 'offsets': value 2 (the end of cell 2) is 2: expected an integer from 4 to 16");
  EXPECT_HAS(read(with("0 1 2 3 0 2 1", "0 1 2 4 0 2 1")), "DataArray 'connectivity': value 4 (a vertex of cell 1) is 4: expected an integer from 0 to 3");
  EXPECT_HAS(read(with("3 11", "3 1e10")), "DataArray 'gmsh:physical': value 2 (a reference) is 1e+10: expected an integer from -2147483648");
  EXPECT_HAS(read(with("</DataArray>\n</Cells>", "</Cells>")), "expected </DataArray>");

  Hand_made raw{"appended-raw"};
  std::string r = raw.file();
  EXPECT_HAS(read(r.substr(0, r.size() - 40)), "bad.vtu: byte ");
  EXPECT_HAS(read(r.substr(0, r.find("<AppendedData"))), "DataArray 'Points': format=\"appended\" but the file has no <AppendedData>");
  std::string off = r;
  off.replace(off.find("offset=\"0\""), 10, "offset=\"99999\"");
  EXPECT_HAS(read(off), "offset 99999 is past the end of the file (the appended data has");
  std::string size = r;
  size[size.find('_', size.find("<AppendedData")) + 1] = 17;  // the byte count of the array at offset 0
  EXPECT_HAS(read(size), "its header says 17 bytes, expected");
  Hand_made b64{"binary"};
  std::string b = b64.file();
  b.replace(b.find("format=\"binary\">") + 16, 4, "!!!!");
  EXPECT_HAS(read(b), "DataArray 'medit:ref': expected base64 data, found '!!!!");
  b = b64.file();
  std::size_t at = b.find("format=\"binary\">") + 16;
  b.erase(at + 8, b.find("</DataArray>", at) - at - 8);
  EXPECT_HAS(read(b), "DataArray 'medit:ref': expected 16 bytes of data in base64, found 2 (truncated?)");
  EXPECT_HAS(error_of([&] { io::read_vtu(path("none.vtu")); }), "none.vtu: cannot open");
}

TEST_F(Vtu_io, MeshioReadsWhatWeWriteAndWeReadWhatMeshioWrites) {
  AR3_SKIP_WITHOUT_MESHIO();
  io::write_vtu(path("ours.vtu"), two_tets(), some_fields(), {.boundary_triangles = true});
  io::write_vtu(path("ours-ascii.vtu"), two_tets(), some_fields(), {.binary = false, .boundary_triangles = true});
  int status = 0;
  const std::string out = ar3_test::run_python(dir_, R"PY(
import meshio, numpy as np
for name in ["ours.vtu", "ours-ascii.vtu"]:
    m = meshio.read(name)
    print(name, len(m.points), len(m.cells_dict["tetra"]), len(m.cells_dict["triangle"]),
          [int(t) for t in m.cell_data_dict["ref"]["tetra"]], [int(t) for t in m.cell_data_dict["ref"]["triangle"]],
          m.point_data["metric"].shape)
points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
cells = [("tetra", np.array([[0, 1, 2, 3]])), ("triangle", np.array([[0, 2, 1], [0, 1, 3]]))]
m = meshio.Mesh(points, cells, cell_data={"medit:ref": [np.array([4]), np.array([7, 9])]})
meshio.write("theirs-ascii.vtu", m, binary=False)
meshio.write("theirs-binary.vtu", m, binary=True, compression=None)
meshio.write("theirs-zlib.vtu", m)
)PY",
                                               status);
  ASSERT_EQ(status, 0) << out;
  for (const char* name : {"ours.vtu", "ours-ascii.vtu"})
    EXPECT_HAS(out, std::string(name) + " 5 2 3 [7, 8] [11, 12, 13] (5, 9)");
  std::vector<std::string> theirs{"theirs-ascii.vtu", "theirs-binary.vtu"};
#ifdef AR3_HAVE_ZLIB
  theirs.push_back("theirs-zlib.vtu");  // meshio's default: binary, zlib-compressed
  EXPECT_NE(slurp(path("theirs-zlib.vtu")).find("vtkZLibDataCompressor"), std::string::npos);
#endif
  for (const std::string& name : theirs) {
    SCOPED_TRACE(name);
    const Mesh_data m = io::read_vtu(path(name));
    EXPECT_EQ(m.points.size(), 4u);
    EXPECT_EQ(m.tetrahedra, (std::vector<std::array<Index, 4>>{{0, 1, 2, 3}}));
    EXPECT_EQ(m.tetrahedron_refs, (std::vector<int>{4}));
    EXPECT_EQ(m.triangle_refs, (std::vector<int>{7, 9}));
  }
#ifndef AR3_HAVE_ZLIB
  EXPECT_HAS(error_of([&] { io::read_vtu(path("theirs-zlib.vtu")); }), "compressed data (compressor=\"vtkZLibDataCompressor\")");
#endif
}
