// text.cpp - whole-string number parsing, round-trip number text, CSV fields and
// HTML escaping (see jibsim/util/text.hpp for the conventions).
#include "jibsim/util/text.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace jibsim {

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

bool parse_double(const std::string& text, double& x) {
  const std::string t = trim(text);
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
  const auto [end, err] = std::from_chars(first, last, x);
  return first != last && err == std::errc() && end == last && std::isfinite(x);
}

bool parse_long(const std::string& text, long& x) {
  const std::string t = trim(text);
  const auto [end, err] = std::from_chars(t.data(), t.data() + t.size(), x);
  return !t.empty() && err == std::errc() && end == t.data() + t.size();
}

std::string number_text(double x) { return fmt::format("{}", x); }

namespace {

// 10^k for k = 0 ... 22: every one exact in a double
constexpr std::array<double, 23> kExactPowersOf10 = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// "00" "01" ... "99"
constexpr std::array<char, 200> kDigitPairs = [] {
  std::array<char, 200> t{};
  for (int i = 0; i < 100; ++i) t[2 * i] = char('0' + i / 10), t[2 * i + 1] = char('0' + i % 10);
  return t;
}();

// the 10 digits of n < 10^10, leading zeros included
void ten_digits(std::uint64_t n, char* d) {
  const auto pair = [](std::uint32_t v, char* at) { std::memcpy(at, &kDigitPairs[2 * v], 2); };
  const auto hi = static_cast<std::uint32_t>(n / 100000000), lo = static_cast<std::uint32_t>(n % 100000000);
  pair(hi, d);
  pair(lo / 1000000, d + 2);
  pair(lo / 10000 % 100, d + 4);
  pair(lo / 100 % 100, d + 6);
  pair(lo % 100, d + 8);
}

// the slow exact route, for what the fast one leaves: not finite, subnormal, beyond the
// exact powers of ten (|x| below 1e-13 or from 1e32 on), a tie or near-tie at the
// 10th digit
char* general10_exactly(char* first, double x) {
  return std::to_chars(first, first + kGeneral10Chars, x, std::chars_format::general, 10).ptr;
}

}  // namespace

char* write_general10(char* first, double x) {
  // |x| = m 2^b with b its binary exponent; zero at once, subnormal and not finite the
  // slow way
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (x == 0.0) {
    if (bits >> 63) *first++ = '-';
    *first = '0';
    return first + 1;
  }
  if (biased == 0 || biased == 0x7ff) return general10_exactly(first, x);
  const int b = biased - 1023;

  // the decimal exponent X of |x| is floor(b log10 2) or one more (b 78913 / 2^18
  // has the floor of b log10 2 for every exponent of a double); y = |x| 10^(9 - X) then
  // has 10 digits before its point, with a single rounding since the power is exact
  int X = (b * 78913) >> 18;
  const double a = std::fabs(x);
  double y = 0.0;
  const auto scaled = [&](int e10) {
    const int k = 9 - e10;
    if (k > 22 || k < -22) return false;
    y = k >= 0 ? a * kExactPowersOf10[k] : a / kExactPowersOf10[-k];
    return true;
  };
  if (!scaled(X)) return general10_exactly(first, x);
  if (y >= 1e10 && !scaled(++X)) return general10_exactly(first, x);
  if (!(y >= 1e9 && y < 1e10)) return general10_exactly(first, x);

  // round to the nearest integer; y (below 2^34) is within half an ulp, 2^-20, of the
  // exact product, so only a fraction within kNearTie of one half can round the other
  // way: that goes the exact way
  constexpr double kNearTie = 1e-5;
  auto n = static_cast<std::uint64_t>(y);
  const double frac = y - static_cast<double>(n);  // exact
  if (std::fabs(frac - 0.5) < kNearTie) return general10_exactly(first, x);
  if (frac > 0.5) ++n;
  if (n == 10000000000ULL) n = 1000000000ULL, ++X;  // 9.999999999|7 carried to 1.000000000

  // the digits without trailing zeros (at least one); d has room for the fixed-size
  // copies below, which write past the text's end but within kGeneral10Chars
  char d[20]{};
  ten_digits(n, d);
  int nd = 10;
  while (nd > 1 && d[nd - 1] == '0') --nd;

  // %g: fixed notation for -4 <= X < 10, else d.ddde+XX
  char* p = first;
  if (x < 0) *p++ = '-';
  if (X >= 10 || X < -4) {
    p[0] = d[0];
    p[1] = '.';
    std::memcpy(p + 2, d + 1, 9);
    p += nd > 1 ? nd + 1 : 1;
    *p++ = 'e';
    *p++ = X < 0 ? '-' : '+';
    const int e = X < 0 ? -X : X;
    if (e >= 100) *p++ = char('0' + e / 100);
    std::memcpy(p, &kDigitPairs[2 * (e % 100)], 2);
    return p + 2;
  }
  if (X >= 0) {
    std::memcpy(p, d, 10);  // the integer digits, zeros included, and more
    p += X + 1;
    if (nd <= X + 1) return p;
    *p = '.';
    std::memcpy(p + 1, d + X + 1, 9);
    return p + nd - X;
  }
  std::memcpy(p, "0.000", 5);
  p += 1 - X;
  std::memcpy(p, d, 10);
  return p + nd;
}

std::string csv_number(double x) { return std::isfinite(x) ? number_text(x) : std::string(); }

nlohmann::json json_number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

std::string csv_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

bool split_csv(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      // inside quotes: "" is a quote, a lone " ends the field's quoted part
      if (c != '"') field += c;
      else if (i + 1 < line.size() && line[i + 1] == '"') field += '"', ++i;
      else quoted = false;
    } else if (c == '"') {
      if (!field.empty() || was_quoted) return false;
      quoted = was_quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
      was_quoted = false;
    } else {
      if (was_quoted) return false;
      field += c;
    }
  }
  if (quoted) return false;
  fields.push_back(field);
  return true;
}

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace jibsim
