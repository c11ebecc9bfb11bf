// test_text.cpp - the shared text helpers of jibsim/io/text.hpp: the number
// convention (shortest round-trip CSV text, an empty CSV field and a JSON null for
// what does not exist),
// quoted CSV text read back by split_csv, write_general10 against printf's %.10g and
// std::to_chars on random, few-digit, tie and edge numbers, and HTML escaping of the five characters
// HTML gives a meaning.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jibsim/util/text.hpp"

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

// write_general10's text, std::to_chars's with precision 10, and printf's %.10g
std::string general10(double x) {
  char buf[kGeneral10Chars];
  return std::string(buf, write_general10(buf, x));
}
std::string to_chars10(double x) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 10).ptr);
}
std::string printf10(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

TEST(General10, IsPrintfsTenDigitsOnEdgeCases) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double x :
       {0.0, -0.0, 1.0, -1.0, 0.1, 20.0, 2e7, 0.0001, 0.00012345678905, 9.9999999995e-5, 1e-5,
        123456789.0, 1234567890.0, 9999999999.0, 9999999999.5, 9999999999.4999, 12345678905.0,
        12345678915.0, 1e10, 1e15, 1e22, 1e23, 1e31, 1e32, 1e-13, 1e-14, 4.81519787e-11, -0.3,
        std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
        std::numeric_limits<double>::denorm_min(), 2.2250738585072009e-308, inf, -inf})
    EXPECT_EQ(general10(x), printf10(x)) << x;
  EXPECT_EQ(general10(std::numeric_limits<double>::quiet_NaN()),
            to_chars10(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(general10(2e7), "20000000");
  EXPECT_EQ(general10(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(general10(9999999999.7), "1e+10");
}

TEST(General10, IsPrintfsTenDigitsOnRandomNumbers) {
  // every exponent and bit pattern of a finite double; numbers of a run's size
  // (1e-12 ... 1e12, both signs); numbers of few digits (k / 1000, integers)
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> log10_size(-12.0, 12.0);
  std::uniform_int_distribution<long> small(-2000000, 2000000);
  for (int k = 0; k < 200000; ++k) {
    double bits_x = 0.0;
    do {
      const std::uint64_t b = rng();
      std::memcpy(&bits_x, &b, sizeof b);
    } while (!std::isfinite(bits_x));
    const double sized = (k % 2 ? -1.0 : 1.0) * std::pow(10.0, log10_size(rng));
    const double few = double(small(rng)) / 1000.0;
    for (const double x : {bits_x, sized, few, double(small(rng))})
      ASSERT_EQ(general10(x), to_chars10(x)) << x;
  }
  // a sample of the same against printf itself
  for (int k = 0; k < 20000; ++k) {
    const double x = std::pow(10.0, log10_size(rng));
    ASSERT_EQ(general10(x), printf10(x)) << x;
  }
}

TEST(General10, RoundsTiesAndNearTiesAtTheTenthDigitLikePrintf) {
  // d.ddddddddd5 10^e: the doubles nearest to a tie, and a few ulps either side
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<long> digits(1000000000, 9999999999);
  std::uniform_int_distribution<int> exponent(-15, 25);
  for (int k = 0; k < 50000; ++k) {
    const double tie = (double(digits(rng)) + 0.5) * std::pow(10.0, exponent(rng));
    double x = tie;
    for (int ulps = 0; ulps < 4; ++ulps) x = std::nextafter(x, 0.0);
    for (int step = 0; step < 9; ++step, x = std::nextafter(x, HUGE_VAL))
      ASSERT_EQ(general10(x), to_chars10(x)) << x;
  }
  // integers of 11 digits ending in 5 are exact ties
  for (long m = 12345678905; m < 12345678905 + 2000; m += 10)
    ASSERT_EQ(general10(double(m)), printf10(double(m))) << m;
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
