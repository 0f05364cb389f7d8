// Anisotropic_remeshing_3 — the small text helpers every writer and report
// shares: a file's extension, numbers as JSON writes them, the text of a JSON
// document (the reports are nlohmann::ordered_json values), XML escaping.
// One copy each (there were three json_number, five lower_extension and two
// XML escapers that disagreed on ').
#ifndef ANISOTROPIC_REMESHING_3_TEXT_FORMAT_H
#define ANISOTROPIC_REMESHING_3_TEXT_FORMAT_H

#include <nlohmann/json.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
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

/// The text of a report: `j` indented by 2, keys in their order (an
/// ordered_json keeps the order they were set in), reals in their shortest
/// round-trip form, NaN and infinities as null (JSON has neither), bytes of
/// a string that are not UTF-8 (a file name) replaced by U+FFFD instead of
/// throwing.
inline std::string json_text(const nlohmann::ordered_json& j) {
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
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
