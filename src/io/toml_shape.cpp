// toml_shape.cpp - the parts of every dotted key counted in one pass over the text,
// outside strings and comments, before toml++ recurses into them (toml_shape.hpp).
#include "io/toml_shape.hpp"

#include <fmt/format.h>

#include "jibsim/util/error.hpp"

namespace jibsim::io {

namespace {

constexpr std::size_t kKeyExcerpt = 40;  // characters of an overlong key quoted [-]

enum class Lexeme { code, comment, basic, literal, ml_basic, ml_literal };

bool starts(std::string_view text, std::size_t i, std::string_view what) {
  return text.substr(i, what.size()) == what;
}

}  // namespace

void check_toml_shape(std::string_view text, const std::string& source) {
  Lexeme state = Lexeme::code;
  std::size_t line = 1;
  std::size_t dots = 0;         // dots outside strings since the last '=', ',', bracket or newline
  std::size_t chain_start = 0;  // where that run began
  std::size_t chain_line = 1;

  // a run of more dots than a key may have parts is refused at its end
  const auto close_chain = [&](std::size_t end) {
    if (dots + 1 > kMaxKeyParts) {
      std::string_view key = text.substr(chain_start, end - chain_start);
      while (!key.empty() && (key.front() == ' ' || key.front() == '\t')) key.remove_prefix(1);
      const std::string shown =
          key.size() > kKeyExcerpt ? std::string(key.substr(0, kKeyExcerpt)) + "..." : std::string(key);
      throw InputError(source, shown, "",
                       fmt::format("a dotted key of {} parts at line {}; a key has at most {} parts",
                                   dots + 1, chain_line, kMaxKeyParts));
    }
    dots = 0;
    chain_start = end + 1;
    chain_line = line;
  };

  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    switch (state) {
      case Lexeme::code:
        // keys: parts separated by dots; these characters end a key or a value
        if (c == '.') {
          ++dots;
        } else if (c == '=' || c == ',' || c == '[' || c == ']' || c == '{' || c == '}' || c == '\n') {
          close_chain(i);
        } else if (c == '#') {
          state = Lexeme::comment;
        } else if (starts(text, i, "\"\"\"")) {
          state = Lexeme::ml_basic;
          i += 2;
        } else if (starts(text, i, "'''")) {
          state = Lexeme::ml_literal;
          i += 2;
        } else if (c == '"') {
          state = Lexeme::basic;
        } else if (c == '\'') {
          state = Lexeme::literal;
        }
        break;
      case Lexeme::comment:
        if (c == '\n') {
          state = Lexeme::code;
          close_chain(i);
        }
        break;
      case Lexeme::basic:
      case Lexeme::literal:
        // one-line strings: an escape skips a character; a newline ends a broken one
        if (state == Lexeme::basic && c == '\\') {
          if (i + 1 < text.size() && text[i + 1] == '\n') ++line;
          ++i;
        } else if ((state == Lexeme::basic && c == '"') || (state == Lexeme::literal && c == '\'')) {
          state = Lexeme::code;
        } else if (c == '\n') {
          state = Lexeme::code;
          close_chain(i);
        }
        break;
      case Lexeme::ml_basic:
      case Lexeme::ml_literal: {
        // multi-line strings end at three quotes, which may follow one or two more
        const char quote = state == Lexeme::ml_basic ? '"' : '\'';
        if (state == Lexeme::ml_basic && c == '\\') {
          if (i + 1 < text.size() && text[i + 1] == '\n') ++line;
          ++i;
        } else if (c == quote && starts(text, i, std::string(3, quote))) {
          i += 2;
          for (int extra = 0; extra < 2 && i + 1 < text.size() && text[i + 1] == quote; ++extra) ++i;
          state = Lexeme::code;
        }
        break;
      }
    }
  }
  close_chain(text.size());
}

}  // namespace jibsim::io
