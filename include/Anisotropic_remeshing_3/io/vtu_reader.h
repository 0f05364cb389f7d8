// Anisotropic_remeshing_3 — VTK XML UnstructuredGrid (.vtu) input: a mesh
// written by ParaView, VTK, meshio or ar3 itself comes back.
//
// Encodings of the DataArrays: format="ascii", format="binary" (base64, also
// with the header and the data encoded apart, as meshio does) and
// format="appended" (AppendedData encoding="raw" or "base64"); byte_order
// LittleEndian or BigEndian; header_type UInt32 or UInt64; every scalar type
// (Int8 ... UInt64, Float32, Float64). zlib-compressed files
// (compressor="vtkZLibDataCompressor", the default of ParaView and meshio)
// are read when the program is built with zlib (AR3_HAVE_ZLIB, CMake's
// ar3_zlib target): each binary or appended array is then a blocks header
// (number of blocks, block size, last block's size, the compressed size of
// each block, in header_type words) and the zlib streams of the blocks.
// Without zlib, and for the other compressors (LZ4, LZMA), the file is
// refused with a message: write it uncompressed (ParaView: Data Mode binary
// or ascii, no compressor; meshio: compression=None).
//
// What Mesh_data takes from it (one Piece): the points; the cells of VTK type
// 10 (tetrahedron), 13 (wedge, as a prism: VTK's first triangle turned to
// Mesh_data's order, see mesh_data.h), 5 (triangle) and 3 (line, as edges); VTK_VERTEX (1) cells
// are skipped; any other type is refused with a message, as Mesh_data holds
// none. The refs are the first cell data array found among "ref",
// "medit:ref", "gmsh:physical", "ugrid:ref", "su2:tag", "CellEntityIds",
// "cell_tags" (ar3 writes "ref": subdomains of tetrahedra, patches of
// triangles), and the point data "ref" or "medit:ref"; missing refs are 0.
// Other arrays (quality, metric...) are not read.
//
// VTK has no small XML reader to link, and Debian's libvtk9 would bring all
// of VTK for it: the subset above is read here, with its own small XML
// tag scanner (no DTD, no entities in names; attributes in " or ').
#ifndef ANISOTROPIC_REMESHING_3_IO_VTU_READER_H
#define ANISOTROPIC_REMESHING_3_IO_VTU_READER_H

#include <Anisotropic_remeshing_3/error.h>
#include <Anisotropic_remeshing_3/io/mesh_checks.h>  // check_writable, ref_or_zero
#include <Anisotropic_remeshing_3/io/scanners.h>     // read_file_bytes, scanners, number, quote_token
#include <Anisotropic_remeshing_3/mesh_data.h>

#ifdef AR3_HAVE_ZLIB
#include <zlib.h>
#endif

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace Anisotropic_remeshing_3::io {
namespace detail {

/// One XML start tag: its name, attributes, where it starts and ends.
struct Xml_tag {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::size_t begin = 0, end = 0;  // '<' and one past '>'
  bool closing = false, self_closing = false;
  const std::string* get(const std::string& a) const {
    auto it = attributes.find(a);
    return it == attributes.end() ? nullptr : &it->second;
  }
};

/// A DataArray as declared, and where its values are.
struct Vtu_data_array {
  Xml_tag tag;
  std::string type, name, format;
  std::int64_t components = 1;
  std::size_t content_begin = 0, content_end = 0;  // ascii and binary: the text between the tags
  std::uint64_t offset = 0;                        // appended
};

class Vtu_reader {
 public:
  Vtu_reader(const std::string& path, std::span<const char> bytes) : path_(path), s_(bytes.data(), bytes.size()) {}

  Mesh_data read() {
    if (s_.empty()) fail(0, "the file is empty: expected a VTK XML UnstructuredGrid file");
    parse_structure();
    return assemble();
  }

 private:
  // ------------------------------------------------------------ messages --
  std::string where(std::size_t at) const {
    at = std::min(at, s_.size());
    return path_ + ":" + std::to_string(1 + std::count(s_.begin(), s_.begin() + std::ptrdiff_t(at), '\n'));
  }
  [[noreturn]] void fail(std::size_t at, const std::string& message) const { throw Error(where(at) + ": " + message); }
  [[noreturn]] void fail_bytes(std::size_t at, const std::string& message) const {
    throw Error(path_ + ": byte " + std::to_string(at) + ": " + message);
  }
  std::string array_label(const Vtu_data_array& a) const {
    return "DataArray " + quote_token(a.name.data(), a.name.data() + a.name.size());
  }

  // --------------------------------------------------------- XML scanner --
  /// The next tag from `at` (comments, declarations and text skipped);
  /// false at the end of the text.
  bool next_tag(std::size_t& at, Xml_tag& tag) {
    for (;;) {
      std::size_t lt = s_.find('<', at);
      if (lt == std::string_view::npos) return false;
      if (s_.compare(lt, 4, "<!--") == 0) {
        std::size_t close = s_.find("-->", lt + 4);
        if (close == std::string_view::npos) fail(lt, "expected the end of this comment (-->), found end of file");
        at = close + 3;
        continue;
      }
      if (s_.compare(lt, 2, "<?") == 0 || s_.compare(lt, 2, "<!") == 0) {
        std::size_t close = s_.find('>', lt);
        if (close == std::string_view::npos) fail(lt, "expected '>' to close this declaration, found end of file");
        at = close + 1;
        continue;
      }
      tag = Xml_tag{};
      tag.begin = lt;
      std::size_t p = lt + 1;
      if (p < s_.size() && s_[p] == '/') {
        tag.closing = true;
        ++p;
      }
      std::size_t name_end = p;
      while (name_end < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[name_end])) || s_[name_end] == '_' ||
                                      s_[name_end] == ':' || s_[name_end] == '-'))
        ++name_end;
      if (name_end == p) fail(lt, "expected a tag name after '<', found " + found(p));
      tag.name = std::string(s_.substr(p, name_end - p));
      p = name_end;
      for (;;) {
        while (p < s_.size() && is_blank(s_[p])) ++p;
        if (p >= s_.size()) fail(lt, "expected '>' to close the tag <" + tag.name + ">, found end of file");
        if (s_[p] == '>') {
          tag.end = p + 1;
          break;
        }
        if (s_[p] == '/' && p + 1 < s_.size() && s_[p + 1] == '>') {
          tag.self_closing = true;
          tag.end = p + 2;
          break;
        }
        std::size_t a = p;
        while (p < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p])) || s_[p] == '_' || s_[p] == ':' ||
                                 s_[p] == '-' || s_[p] == '.'))
          ++p;
        if (a == p) fail(p, "in the tag <" + tag.name + ">: expected an attribute name, found " + found(p));
        std::string attribute(s_.substr(a, p - a));
        while (p < s_.size() && is_blank(s_[p])) ++p;
        if (p >= s_.size() || s_[p] != '=')
          fail(p, "in the tag <" + tag.name + ">: expected '=' after the attribute " + attribute + ", found " + found(p));
        ++p;
        while (p < s_.size() && is_blank(s_[p])) ++p;
        if (p >= s_.size() || (s_[p] != '"' && s_[p] != '\''))
          fail(p, "in the tag <" + tag.name + ">: expected a quoted value of " + attribute + ", found " + found(p));
        const char quote = s_[p];
        std::size_t close = s_.find(quote, p + 1);
        if (close == std::string_view::npos)
          fail(p, "in the tag <" + tag.name + ">: expected the closing quote of " + attribute + ", found end of file");
        tag.attributes[attribute] = std::string(s_.substr(p + 1, close - p - 1));
        p = close + 1;
      }
      at = tag.end;
      return true;
    }
  }

  std::string found(std::size_t p) const {
    if (p >= s_.size()) return "end of file";
    std::size_t e = p;
    while (e < s_.size() && e < p + 20 && !is_blank(s_[e])) ++e;
    return quote_token(s_.data() + p, s_.data() + std::max(e, p + 1));
  }

  std::int64_t integer_attribute(const Xml_tag& tag, const std::string& a, bool required, std::int64_t otherwise = 0) {
    const std::string* v = tag.get(a);
    if (v == nullptr) {
      if (required) fail(tag.begin, "the tag <" + tag.name + "> has no " + a + " attribute: expected one");
      return otherwise;
    }
    std::int64_t x;
    auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
    if (ec != std::errc() || end != v->data() + v->size() || x < 0)
      fail(tag.begin, "the tag <" + tag.name + ">: " + a + "=\"" + *v + "\": expected a non-negative integer");
    return x;
  }

  // ------------------------------------------------------------ structure --
  void parse_structure() {
    std::size_t at = 0;
    Xml_tag tag;
    if (!next_tag(at, tag) || tag.name != "VTKFile" || tag.closing)
      fail(tag.begin, "expected <VTKFile ...> at the start of a VTK XML file, found " + found(tag.begin));
    const std::string* type = tag.get("type");
    if (type == nullptr || *type != "UnstructuredGrid")
      fail(tag.begin, "VTKFile type=\"" + (type ? *type : std::string()) +
                          "\": expected type=\"UnstructuredGrid\" (a .vtu file)");
    if (const std::string* c = tag.get("compressor"); c != nullptr && !c->empty()) {
#ifdef AR3_HAVE_ZLIB
      if (*c != "vtkZLibDataCompressor")
        fail(tag.begin, "compressed data (compressor=\"" + *c +
                            "\") is not supported: expected vtkZLibDataCompressor or an uncompressed file "
                            "(ParaView: no compressor; meshio: compression=None)");
      compressed_ = true;
#else
      fail(tag.begin, "compressed data (compressor=\"" + *c +
                          "\") is not supported (this program is built without zlib): expected an uncompressed "
                          "file (ParaView: no compressor; meshio: compression=None)");
#endif
    }
    if (const std::string* b = tag.get("byte_order")) {
      if (*b == "BigEndian") swap_ = std::endian::native != std::endian::big;
      else if (*b == "LittleEndian") swap_ = std::endian::native != std::endian::little;
      else fail(tag.begin, "byte_order=\"" + *b + "\": expected LittleEndian or BigEndian");
    } else {
      swap_ = std::endian::native != std::endian::little;
    }
    if (const std::string* h = tag.get("header_type")) {
      if (*h == "UInt64") header_bytes_ = 8;
      else if (*h != "UInt32") fail(tag.begin, "header_type=\"" + *h + "\": expected UInt32 or UInt64");
    }
    std::string section;  // Points, Cells, PointData, CellData
    int pieces = 0;
    while (next_tag(at, tag)) {
      if (tag.name == "Piece" && !tag.closing) {
        if (++pieces > 1) fail(tag.begin, "a second <Piece>: expected one (merge the pieces first)");
        points_ = integer_attribute(tag, "NumberOfPoints", true);
        cells_ = integer_attribute(tag, "NumberOfCells", true);
        piece_at_ = tag.begin;
      } else if (tag.name == "Points" || tag.name == "Cells" || tag.name == "PointData" || tag.name == "CellData") {
        section = tag.closing || tag.self_closing ? std::string() : tag.name;
      } else if (tag.name == "DataArray" && !tag.closing) {
        Vtu_data_array a;
        a.tag = tag;
        const std::string* t = tag.get("type");
        const std::string* f = tag.get("format");
        if (t == nullptr) fail(tag.begin, "a DataArray without a type attribute: expected one");
        a.type = *t;
        if (value_bytes(a.type) == 0)
          fail(tag.begin, "DataArray type=\"" + a.type + "\": expected Int8, UInt8, Int16, UInt16, Int32, UInt32, "
                                                          "Int64, UInt64, Float32 or Float64");
        a.name = tag.get("Name") ? *tag.get("Name") : std::string();
        a.format = f ? *f : std::string("ascii");
        if (a.format != "ascii" && a.format != "binary" && a.format != "appended")
          fail(tag.begin, "DataArray format=\"" + a.format + "\": expected ascii, binary or appended");
        a.components = integer_attribute(tag, "NumberOfComponents", false, 1);
        if (a.components < 1 || a.components > 1024)
          fail(tag.begin, "DataArray NumberOfComponents=\"" + std::to_string(a.components) + "\": expected 1 to 1024");
        if (a.format == "appended") a.offset = std::uint64_t(integer_attribute(tag, "offset", true));
        if (!tag.self_closing) {
          a.content_begin = tag.end;
          std::size_t close = s_.find("</DataArray", tag.end);
          if (close == std::string_view::npos)
            fail(tag.begin, "expected </DataArray> to close this DataArray, found end of file");
          a.content_end = close;
          at = close;
        } else if (a.format != "appended") {
          fail(tag.begin, "an empty <DataArray .../> in format " + a.format + ": expected its values");
        }
        if (section.empty()) continue;  // FieldData and others: not read
        arrays_[section].push_back(a);
      } else if (tag.name == "AppendedData" && !tag.closing) {
        const std::string* e = tag.get("encoding");
        appended_base64_ = e != nullptr && *e == "base64";
        if (e != nullptr && *e != "raw" && *e != "base64")
          fail(tag.begin, "AppendedData encoding=\"" + *e + "\": expected raw or base64");
        std::size_t underscore = s_.find('_', tag.end);
        if (underscore == std::string_view::npos)
          fail(tag.begin, "expected '_' to start the appended data, found end of file");
        appended_ = underscore + 1;
        have_appended_ = true;
        break;  // what follows may be raw bytes
      }
    }
    if (pieces == 0) fail(s_.size(), "expected a <Piece NumberOfPoints=... NumberOfCells=...>, found end of file");
  }

  static std::size_t value_bytes(const std::string& type) {
    if (type == "Int8" || type == "UInt8") return 1;
    if (type == "Int16" || type == "UInt16") return 2;
    if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
    if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
    return 0;
  }

  // --------------------------------------------------------------- values --
  /// A base64 decoder over [p, end) that keeps its state between reads, so
  /// that a header and its data decode alike whether they were encoded
  /// together or apart (padding '=' ends a block, another may follow).
  struct Base64_stream {
    std::size_t p, end;
    unsigned value = 0;
    int bits = 0;
  };
  std::vector<unsigned char> base64(Base64_stream& in, std::uint64_t count, const Vtu_data_array& a, const char* what) {
    std::vector<unsigned char> out;
    out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(count, (in.end - std::min(in.p, in.end)) / 4 * 3 + 3)));
    while (out.size() < count) {
      while (in.p < in.end && is_blank(s_[in.p])) ++in.p;
      if (in.p >= in.end || s_[in.p] == '<')
        fail(a.tag.begin, array_label(a) + ": expected " + std::to_string(count) + " bytes of " + what +
                              " in base64, found " + std::to_string(out.size()) + " (truncated?)");
      const char c = s_[in.p++];
      if (c == '=') {
        in.value = 0;
        in.bits = 0;
        continue;
      }
      const int d = c >= 'A' && c <= 'Z' ? c - 'A'
                    : c >= 'a' && c <= 'z' ? c - 'a' + 26
                    : c >= '0' && c <= '9' ? c - '0' + 52
                    : c == '+' ? 62
                    : c == '/' ? 63
                               : -1;
      if (d < 0) fail(in.p - 1, array_label(a) + ": expected base64 data, found " + found(in.p - 1));
      in.value = ((in.value << 6) | unsigned(d)) & 0xffffu;
      in.bits += 6;
      if (in.bits >= 8) {
        in.bits -= 8;
        out.push_back(static_cast<unsigned char>((in.value >> in.bits) & 0xff));
      }
    }
    return out;
  }

  std::uint64_t header_value(const unsigned char* b) const {
    unsigned char x[8];
    std::memcpy(x, b, header_bytes_);
    if (swap_) std::reverse(x, x + header_bytes_);
    if (header_bytes_ == 4) {
      std::uint32_t v;
      std::memcpy(&v, x, 4);
      return v;
    }
    std::uint64_t v;
    std::memcpy(&v, x, 8);
    return v;
  }

  /// The raw bytes of an array (binary or appended).
  std::vector<unsigned char> raw_bytes(const Vtu_data_array& a, std::uint64_t expected) {
    if (compressed_) return compressed_bytes(a, expected);
    if (a.format == "binary") {
      Base64_stream in{a.content_begin, a.content_end};
      std::vector<unsigned char> h = base64(in, header_bytes_, a, "header");
      const std::uint64_t n = header_value(h.data());
      check_size(a, n, expected, a.tag.begin);
      return base64(in, n, a, "data");
    }
    std::size_t p = appended_start(a);
    if (appended_base64_) {
      Base64_stream in{p, s_.size()};
      std::vector<unsigned char> h = base64(in, header_bytes_, a, "header");
      const std::uint64_t n = header_value(h.data());
      check_size(a, n, expected, a.tag.begin);
      return base64(in, n, a, "data");
    }
    if (s_.size() - p < header_bytes_)
      fail_bytes(p, array_label(a) + ": expected its " + std::to_string(header_bytes_) +
                        "-byte size header, found end of file (truncated?)");
    const std::uint64_t n = header_value(reinterpret_cast<const unsigned char*>(s_.data() + p));
    p += header_bytes_;
    check_size(a, n, expected, a.tag.begin);
    if (n > s_.size() - p)
      fail_bytes(p, array_label(a) + ": expected " + std::to_string(n) + " bytes of data, found " +
                        std::to_string(s_.size() - p) + " (truncated?)");
    return {reinterpret_cast<const unsigned char*>(s_.data() + p), reinterpret_cast<const unsigned char*>(s_.data() + p + n)};
  }

  /// Where an appended array's bytes start, after checking the file has them.
  std::size_t appended_start(const Vtu_data_array& a) {
    if (!have_appended_) fail(a.tag.begin, array_label(a) + ": format=\"appended\" but the file has no <AppendedData>");
    if (a.offset > s_.size() - appended_)
      fail(a.tag.begin, array_label(a) + ": offset " + std::to_string(a.offset) + " is past the end of the file (the "
                        "appended data has " + std::to_string(s_.size() - appended_) + " bytes; truncated?)");
    return appended_ + static_cast<std::size_t>(a.offset);
  }

  /// The bytes of a compressed array: its blocks header, then each block's
  /// zlib stream inflated. A source of bytes reads the three encodings alike.
  std::vector<unsigned char> compressed_bytes(const Vtu_data_array& a, std::uint64_t expected) {
    if (a.format == "binary") {
      Base64_stream in{a.content_begin, a.content_end};
      return inflate_blocks(a, expected, a.tag.begin, [&](std::uint64_t n, const char* what) { return base64(in, n, a, what); });
    }
    std::size_t p = appended_start(a);
    if (appended_base64_) {
      Base64_stream in{p, s_.size()};
      return inflate_blocks(a, expected, a.tag.begin, [&](std::uint64_t n, const char* what) { return base64(in, n, a, what); });
    }
    return inflate_blocks(a, expected, a.tag.begin, [&](std::uint64_t n, const char* what) {
      if (n > s_.size() - p)
        fail_bytes(p, array_label(a) + ": expected " + std::to_string(n) + " bytes of " + what + ", found " +
                          std::to_string(s_.size() - p) + " (truncated?)");
      std::vector<unsigned char> out(reinterpret_cast<const unsigned char*>(s_.data() + p),
                                     reinterpret_cast<const unsigned char*>(s_.data() + p + n));
      p += static_cast<std::size_t>(n);
      return out;
    });
  }

  template <class Take>
  std::vector<unsigned char> inflate_blocks(const Vtu_data_array& a, std::uint64_t expected, std::size_t at, Take take) {
    const std::vector<unsigned char> h = take(3 * header_bytes_, "compressed-blocks header");
    const std::uint64_t blocks = header_value(h.data()), block_size = header_value(h.data() + header_bytes_),
                        last_size = header_value(h.data() + 2 * header_bytes_);
    const std::uint64_t bytes = expected * value_bytes(a.type);
    // The uncompressed size the header declares, without overflow.
    std::uint64_t total = 0;
    if (blocks > 0) {
      if (block_size == 0 || last_size > block_size || blocks - 1 > bytes / block_size)
        fail(at, array_label(a) + ": compressed-blocks header of " + std::to_string(blocks) + " blocks of " +
                     std::to_string(block_size) + " bytes (last " + std::to_string(last_size) + "): expected " +
                     std::to_string(bytes) + " bytes (" + std::to_string(expected) + " values of " + a.type + ")");
      total = (blocks - 1) * block_size + (last_size == 0 ? block_size : last_size);
    }
    if (total != bytes)
      fail(at, array_label(a) + ": its compressed-blocks header says " + std::to_string(total) +
                   " bytes uncompressed, expected " + std::to_string(bytes) + " (" + std::to_string(expected) +
                   " values of " + a.type + ")");
    if (blocks > s_.size() / header_bytes_)
      fail(at, array_label(a) + ": its compressed-blocks header declares " + std::to_string(blocks) +
                   " blocks, more than the file can hold (" + std::to_string(s_.size()) + " bytes; truncated?)");
    const std::vector<unsigned char> sizes = take(blocks * header_bytes_, "compressed block sizes");
    std::vector<unsigned char> out;
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t c = header_value(sizes.data() + b * header_bytes_);
      const std::uint64_t u = b + 1 == blocks && last_size != 0 ? last_size : block_size;
      const std::string block = "compressed block " + std::to_string(b + 1) + " of " + std::to_string(blocks);
      // zlib expands at most ~1032:1: a larger claim is not a zlib stream
      // (and would allocate for nothing).
      if (u / 1032 > c + 64)
        fail(at, array_label(a) + ": " + block + " of " + std::to_string(c) + " bytes cannot hold " +
                     std::to_string(u) + " bytes: expected a zlib stream (bad blocks header?)");
      const std::vector<unsigned char> z = take(c, block.c_str());
#ifdef AR3_HAVE_ZLIB
      const std::size_t before = out.size();
      out.resize(before + static_cast<std::size_t>(u));
      uLongf length = static_cast<uLongf>(u);
      const int r = uncompress(out.data() + before, &length, z.data(), static_cast<uLong>(z.size()));
      if (r != Z_OK || length != u)
        fail(at, array_label(a) + ": " + block + ": " +
                     (r == Z_OK ? "inflates to " + std::to_string(length) + " bytes, expected " + std::to_string(u)
                      : r == Z_BUF_ERROR ? std::string("inflates to more than ") + std::to_string(u) +
                                               " bytes, or its zlib stream is truncated"
                                         : std::string("bad zlib stream (") + (zError(r) ? zError(r) : "?") + ")"));
#else
      (void)z;
#endif
    }
    return out;
  }

  void check_size(const Vtu_data_array& a, std::uint64_t n, std::uint64_t expected, std::size_t at) const {
    const std::uint64_t bytes = expected * value_bytes(a.type);
    if (n != bytes)
      fail(at, array_label(a) + ": its header says " + std::to_string(n) + " bytes, expected " + std::to_string(bytes) +
                   " (" + std::to_string(expected) + " values of " + a.type + ")");
  }

  /// The `count` values of an array, as doubles (exact for every integer
  /// a mesh needs).
  std::vector<double> values(const Vtu_data_array& a, std::uint64_t count) {
    std::vector<double> out;
    if (a.format == "ascii") {
      out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(count, (a.content_end - a.content_begin) / 2 + 1)));
      std::size_t p = a.content_begin;
      const bool integer_type = a.type.find("Float") == std::string::npos;
      while (out.size() < count) {
        while (p < a.content_end && is_blank(s_[p])) ++p;
        if (p >= a.content_end)
          fail(p, array_label(a) + ": expected " + std::to_string(count) + " values, found " + std::to_string(out.size()));
        std::size_t e = p;
        while (e < a.content_end && !is_blank(s_[e])) ++e;
        double v;
        auto [stop, ec] = std::from_chars(s_.data() + p, s_.data() + e, v);
        if (ec != std::errc() || stop != s_.data() + e)
          fail(p, array_label(a) + ": value " + std::to_string(out.size() + 1) + ": expected a " +
                      (integer_type ? "number" : "real number") + ", found " + found(p));
        out.push_back(v);
        p = e;
      }
      while (p < a.content_end && is_blank(s_[p])) ++p;
      if (p < a.content_end)
        fail(p, array_label(a) + ": expected " + std::to_string(count) + " values, found more: " + found(p));
      return out;
    }
    const std::vector<unsigned char> bytes = raw_bytes(a, count);
    const std::size_t size = value_bytes(a.type);
    out.resize(static_cast<std::size_t>(count));
    for (std::size_t i = 0; i < out.size(); ++i) {
      unsigned char x[8];
      std::memcpy(x, bytes.data() + i * size, size);
      if (swap_) std::reverse(x, x + size);
      out[i] = convert(a.type, x);
    }
    return out;
  }

  static double convert(const std::string& t, const unsigned char* x) {
    auto as = [x](auto sample) {
      decltype(sample) v;
      std::memcpy(&v, x, sizeof v);
      return static_cast<double>(v);
    };
    if (t == "Int8") return as(std::int8_t());
    if (t == "UInt8") return as(std::uint8_t());
    if (t == "Int16") return as(std::int16_t());
    if (t == "UInt16") return as(std::uint16_t());
    if (t == "Int32") return as(std::int32_t());
    if (t == "UInt32") return as(std::uint32_t());
    if (t == "Int64") return as(std::int64_t());
    if (t == "UInt64") return as(std::uint64_t());
    if (t == "Float32") return as(float());
    return as(double());
  }

  const Vtu_data_array* find(const std::string& section, const std::string& name) const {
    auto it = arrays_.find(section);
    if (it == arrays_.end()) return nullptr;
    for (const Vtu_data_array& a : it->second)
      if (a.name == name) return &a;
    return nullptr;
  }
  const Vtu_data_array& require(const std::string& section, const std::string& name) const {
    if (const Vtu_data_array* a = find(section, name)) return *a;
    fail(piece_at_, "expected a DataArray Name=\"" + name + "\" in <" + section + ">, found none");
  }

  /// Integer values (ids, refs): integral and within [lo, hi].
  std::int64_t integral(const Vtu_data_array& a, double v, std::size_t i, double lo, double hi, const std::string& what) {
    if (!(v >= lo && v <= hi) || v != std::floor(v))
      fail(a.tag.begin, array_label(a) + ": value " + std::to_string(i + 1) + " (" + what + ") is " + real_text(v) +
                            ": expected an integer from " + real_text(lo) + " to " + real_text(hi));
    return static_cast<std::int64_t>(v);
  }
  static std::string real_text(double v) {
    char b[32];
    auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
  }

  // ------------------------------------------------------------- assembly --
  Mesh_data assemble() {
    Mesh_data m;
    if (points_ >= std::int64_t(invalid_index))
      fail(piece_at_, "NumberOfPoints=\"" + std::to_string(points_) + "\": expected fewer than 2^32 - 1 (32-bit indices)");
    // Every value takes at least one byte: a larger count is a corrupt header.
    if (std::uint64_t(points_) > s_.size() || std::uint64_t(cells_) > s_.size())
      fail(piece_at_, "NumberOfPoints=\"" + std::to_string(points_) + "\" NumberOfCells=\"" + std::to_string(cells_) +
                          "\": more than the file's " + std::to_string(s_.size()) + " bytes can hold");
    const auto& pa = arrays_["Points"];
    if (points_ > 0 && pa.empty()) fail(piece_at_, "expected a DataArray in <Points>, found none");
    if (!pa.empty()) {
      const Vtu_data_array& a = pa.front();
      if (a.components != 3) fail(a.tag.begin, "the points have " + std::to_string(a.components) + " components: expected 3");
      std::vector<double> xyz = values(a, std::uint64_t(points_) * 3);
      m.points.resize(static_cast<std::size_t>(points_));
      for (std::size_t i = 0; i < xyz.size(); ++i) {
        if (!std::isfinite(xyz[i]))
          fail(a.tag.begin, "point " + std::to_string(i / 3 + 1) + ": the " + "xyz"[i % 3] +
                                std::string(" coordinate is not a finite number (expected a finite real)"));
        m.points[i / 3][i % 3] = xyz[i];
      }
    }
    if (cells_ == 0) {
      m.point_refs = point_refs();
      return m;
    }
    const Vtu_data_array& ca = require("Cells", "connectivity");
    const Vtu_data_array& oa = require("Cells", "offsets");
    const Vtu_data_array& ta = require("Cells", "types");
    const std::vector<double> offsets = values(oa, std::uint64_t(cells_));
    const std::vector<double> types = values(ta, std::uint64_t(cells_));
    // The offsets first: they say how many vertex numbers to read.
    std::int64_t start = 0;
    const double most = 8.0 * double(cells_);  // a wedge, the largest cell read, has 6
    for (std::size_t c = 0; c < offsets.size(); ++c)
      start = integral(oa, offsets[c], c, double(start), std::max(double(start), most), "the end of cell " + std::to_string(c + 1));
    const std::vector<double> connectivity = values(ca, std::uint64_t(start));
    const std::vector<int> refs = cell_refs();
    start = 0;
    for (std::size_t c = 0; c < offsets.size(); ++c) {
      const std::int64_t end = static_cast<std::int64_t>(offsets[c]);
      const std::int64_t type = integral(ta, types[c], c, 0, 255, "a VTK cell type");
      const std::int64_t n = end - start;
      const std::int64_t expected =
          type == 10 ? 4 : type == 13 ? 6 : type == 5 ? 3 : type == 3 ? 2 : type == 1 ? 1 : -1;
      if (expected < 0)
        fail(ta.tag.begin, "cell " + std::to_string(c + 1) + ": VTK type " + std::to_string(type) +
                               " is not supported: expected 10 (tetrahedron), 13 (wedge), 5 (triangle), 3 (line) or 1 "
                               "(vertex); Mesh_data holds no other cell");
      if (n != expected)
        fail(oa.tag.begin, "cell " + std::to_string(c + 1) + " (VTK type " + std::to_string(type) + ") has " +
                               std::to_string(n) + " vertices: expected " + std::to_string(expected));
      std::array<Index, 6> v{};
      for (std::int64_t k = 0; k < n; ++k)
        v[k] = static_cast<Index>(integral(ca, connectivity[std::size_t(start + k)], std::size_t(start + k), 0,
                                           double(points_) - 1, "a vertex of cell " + std::to_string(c + 1)));
      const int ref = refs.empty() ? 0 : refs[c];
      if (type == 10) {
        m.tetrahedra.push_back({v[0], v[1], v[2], v[3]});
        m.tetrahedron_refs.push_back(ref);
      } else if (type == 13) {
        m.prisms.push_back({v[0], v[2], v[1], v[3], v[5], v[4]});  // VTK's order to Mesh_data's
        m.prism_refs.push_back(ref);
      } else if (type == 5) {
        m.triangles.push_back({v[0], v[1], v[2]});
        m.triangle_refs.push_back(ref);
      } else if (type == 3) {
        m.edges.push_back({v[0], v[1]});
        m.edge_refs.push_back(ref);
      }
      start = end;
    }
    m.point_refs = point_refs();
    return m;
  }

  std::vector<int> refs_of(const std::string& section, std::initializer_list<const char*> names, std::int64_t count) {
    for (const char* name : names)
      if (const Vtu_data_array* a = find(section, name)) {
        if (a->components != 1) continue;
        std::vector<double> v = values(*a, std::uint64_t(count));
        std::vector<int> out(v.size());
        for (std::size_t i = 0; i < v.size(); ++i)
          out[i] = static_cast<int>(integral(*a, v[i], i, std::numeric_limits<int>::min(),
                                             std::numeric_limits<int>::max(), "a reference"));
        return out;
      }
    return {};
  }
  std::vector<int> cell_refs() {
    return refs_of("CellData", {"ref", "medit:ref", "gmsh:physical", "ugrid:ref", "su2:tag", "CellEntityIds", "cell_tags"},
                   cells_);
  }
  std::vector<int> point_refs() {
    std::vector<int> r = refs_of("PointData", {"ref", "medit:ref"}, points_);
    r.resize(static_cast<std::size_t>(points_), 0);
    return r;
  }

  std::string path_;
  std::string_view s_;
  bool swap_ = false;
  std::size_t header_bytes_ = 4;
  std::int64_t points_ = 0, cells_ = 0;
  std::size_t piece_at_ = 0;
  std::map<std::string, std::vector<Vtu_data_array>> arrays_;
  bool have_appended_ = false, appended_base64_ = false, compressed_ = false;
  std::size_t appended_ = 0;
};

}  // namespace detail

/// Reads a .vtu file in memory; `name` stands for the file in messages.
inline Mesh_data read_vtu_from_memory(std::span<const char> bytes, const std::string& name) {
  return detail::Vtu_reader(name, bytes).read();
}

/// Reads a .vtu file. Throws Error naming the file, the line (or byte offset
/// in appended raw data) and what was expected.
inline Mesh_data read_vtu(const std::string& path) {
  std::vector<char> bytes = detail::read_file_bytes(path);
  return read_vtu_from_memory(bytes, path);
}

}  // namespace Anisotropic_remeshing_3::io

#endif
