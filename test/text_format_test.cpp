// Tests of text_format.h: extensions, JSON numbers (shortest text that reads
// back exactly; null for NaN and Inf), JSON strings and XML escaping.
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

TEST(Text_format, JsonStringEscapesQuotesBackslashesAndControls) {
  EXPECT_EQ(text::json_string("plain"), "\"plain\"");
  EXPECT_EQ(text::json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(text::json_string("line\nnext\t\x01"), "\"line\\u000anext\\u0009\\u0001\"");
  EXPECT_EQ(text::json_string("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // UTF-8 passes through
}

TEST(Text_format, XmlEscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(text::xml_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
  EXPECT_EQ(text::xml_escape("wall 1"), "wall 1");
}

}  // namespace text_format_test
