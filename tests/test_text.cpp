// test_text.cpp - the shared text helpers of jibsim/io/text.hpp: the number
// convention (shortest round-trip CSV text, an empty CSV field and a JSON null for
// what does not exist),
// quoted CSV text read back by split_csv, and HTML escaping of the five characters
// HTML gives a meaning.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/io/text.hpp"

namespace jibsim::io {
namespace {

TEST(CsvNumber, NotFiniteIsAnEmptyField) {
  EXPECT_EQ(csv_number(std::numeric_limits<double>::quiet_NaN()), "");
  EXPECT_EQ(csv_number(std::numeric_limits<double>::infinity()), "");
  EXPECT_EQ(csv_number(-std::numeric_limits<double>::infinity()), "");
}

TEST(CsvNumber, ReadsBackToTheSameDouble) {
  for (const double x : {0.1, 1.0 / 3.0, -2.5e-7, 1.1591748e7, 6.02214076e23, 5e-324}) {
    const std::string t = csv_number(x);
    double back = 0.0;
    ASSERT_TRUE(parse_double(t, back)) << t;
    EXPECT_EQ(back, x) << t;
  }
  EXPECT_EQ(csv_number(20.0), "20");  // integral values have no point
}

TEST(JsonNumber, NotFiniteIsNull) {
  EXPECT_TRUE(json_number(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_TRUE(json_number(std::numeric_limits<double>::infinity()).is_null());
  EXPECT_EQ(json_number(0.1).get<double>(), 0.1);
  EXPECT_EQ(json_number(-3.0).dump(), "-3.0");
}

TEST(CsvQuoted, SplitCsvReadsTheTextBack) {
  const std::string text = "a valve of stage 2, \"cylinder 3\", did not close";
  std::vector<std::string> fields;
  ASSERT_TRUE(split_csv("x," + csv_quoted(text) + "," + csv_number(std::nan("")), fields));
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_EQ(fields[1], text);
  EXPECT_EQ(fields[2], "");
}

TEST(HtmlEscape, EscapesTheFiveSpecialCharacters) {
  EXPECT_EQ(html_escape("&"), "&amp;");
  EXPECT_EQ(html_escape("<"), "&lt;");
  EXPECT_EQ(html_escape(">"), "&gt;");
  EXPECT_EQ(html_escape("\""), "&quot;");
  EXPECT_EQ(html_escape("'"), "&#39;");
  EXPECT_EQ(html_escape("k_i' <b>\"R&D\"</b>"), "k_i&#39; &lt;b&gt;&quot;R&amp;D&quot;&lt;/b&gt;");
  // the rest, UTF-8 included, as it is; an escaped text is escaped again as text
  EXPECT_EQ(html_escape("ν = 0.3 rad"), "ν = 0.3 rad");
  EXPECT_EQ(html_escape("&amp;"), "&amp;amp;");
}

}  // namespace
}  // namespace jibsim::io
