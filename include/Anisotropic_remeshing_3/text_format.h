// Anisotropic_remeshing_3 — the small text helpers every writer and report
// shares: a file's extension, JSON numbers and strings, XML escaping. One copy
// each (there were three json_number, five lower_extension and two XML
// escapers that disagreed on ').
#ifndef ANISOTROPIC_REMESHING_3_TEXT_FORMAT_H
#define ANISOTROPIC_REMESHING_3_TEXT_FORMAT_H

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace Anisotropic_remeshing_3::text_format {

/// Lower-case extension with its dot (".meshb"), "" when there is none.
inline std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// The shortest decimal text that reads back to exactly x (at most 17
/// significant digits); JSON has no NaN or infinity, so those become null.
inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, x);
  return std::string(text, r.ptr);
}

/// s as a JSON string: quoted, with " and \ escaped and control characters
/// as \u00XX.
inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += b;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// s with &, <, >, " and ' escaped for XML (attribute values and text).
inline std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace Anisotropic_remeshing_3::text_format

#endif
