// Tests of text_format.h: extensions, JSON numbers (shortest text that reads
// back exactly; null for NaN and Inf), the text of a JSON document and XML
// escaping.
#include <Anisotropic_remeshing_3/text_format.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <random>

namespace text_format_test {

namespace text = Anisotropic_remeshing_3::text_format;

TEST(Text_format, LowerExtension) {
  EXPECT_EQ(text::lower_extension("a/b/Cube.MESHB"), ".meshb");
  EXPECT_EQ(text::lower_extension("mesh.Vtu"), ".vtu");
  EXPECT_EQ(text::lower_extension("dir.d/mesh"), "");
  EXPECT_EQ(text::lower_extension("a.b.sol"), ".sol");
  EXPECT_EQ(text::lower_extension(""), "");
}

TEST(Text_format, JsonNumberIsShortestAndReadsBackExactly) {
  EXPECT_EQ(text::json_number(0.1), "0.1");
  EXPECT_EQ(text::json_number(-2.0), "-2");
  EXPECT_EQ(text::json_number(1e-300), "1e-300");
  EXPECT_EQ(text::json_number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(text::json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(text::json_number(-std::numeric_limits<double>::infinity()), "null");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double x = std::ldexp(mantissa(rng), exponent(rng));
    const std::string s = text::json_number(x);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), x) << s;
    EXPECT_LE(s.size(), 24u) << s;
  }
}

TEST(Text_format, JsonTextRoundTripsNullsNonFiniteAndEscapes) {
  using Json = nlohmann::ordered_json;
  Json j = Json::object();
  j["b"] = 0.1;  // keys in the order they were set, not sorted
  j["a"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = -std::numeric_limits<double>::infinity();
  j["s"] = "a\"b\\c\nd\x01";
  j["n"] = std::size_t(279);
  const std::string text = text::json_text(j);
  EXPECT_EQ(text,
            "{\n  \"b\": 0.1,\n  \"a\": null,\n  \"inf\": null,\n  \"s\": \"a\\\"b\\\\c\\nd\\u0001\",\n"
            "  \"n\": 279\n}");
  EXPECT_EQ(Json::parse(text)["s"], "a\"b\\c\nd\x01");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double x = std::ldexp(mantissa(rng), exponent(rng));
    const Json back = Json::parse(text::json_text(Json{{"x", x}}));
    EXPECT_EQ(back["x"].get<double>(), x) << text::json_text(Json{{"x", x}});
  }
  // A file name that is not UTF-8 is written (U+FFFD), not thrown on.
  const std::string bad = text::json_text(Json{{"input", std::string("mesh\xff.mesh")}});
  EXPECT_NE(bad.find("mesh\xef\xbf\xbd.mesh"), std::string::npos) << bad;
}

TEST(Text_format, XmlEscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(text::xml_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
  EXPECT_EQ(text::xml_escape("wall 1"), "wall 1");
}

}  // namespace text_format_test
