// Text in error messages (errors.hpp): UTF-8 checks and escaping, digits that tell a value from a bound.
#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <locale>
#include <sstream>
#include <string>

#include "evoik/errors.hpp"
#include "evoik/detail/text_stream.hpp"

namespace evoik {
namespace {

/// The length of the UTF-8 sequence at s[i] (its code point in *cp), or 0 if
/// it is not one: a stray or missing continuation byte, an overlong form, a
/// surrogate or a code point above U+10FFFF.
size_t utf8_at(const std::string& s, size_t i, char32_t* cp) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  if (c < 0x80) {
    *cp = c;
    return 1;
  }
  const size_t n = (c & 0xe0) == 0xc0 ? 2 : (c & 0xf0) == 0xe0 ? 3 : (c & 0xf8) == 0xf0 ? 4 : 0;
  if (n == 0) return 0;
  const char32_t min = n == 2 ? 0x80 : n == 3 ? 0x800 : 0x10000;
  char32_t v = c & (0x7f >> n);
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xc0) != 0x80) return 0;
    v = (v << 6) | (b(k) & 0x3f);
  }
  if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff)) return 0;
  *cp = v;
  return n;
}

/// C0, DEL, C1, and the invisible format characters that change how text
/// around them reads: the byte order mark, the zero-width space, line and
/// paragraph separators, bidirectional marks, embeddings, overrides and
/// isolates (a name with U+202E shows reversed), the word joiner and its kin.
/// Not the zero-width non-joiner and joiner (U+200C, U+200D), which Persian
/// spelling and emoji sequences need.
bool is_control(char32_t c) {
  return c < 0x20 || (c >= 0x7f && c < 0xa0) || c == 0xfeff || c == 0x200b || c == 0x200e || c == 0x200f || c == 0x061c ||
         (c >= 0x2028 && c <= 0x202e) || (c >= 0x2060 && c <= 0x2069);
}

}  // namespace

std::string shortest_text(double value) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, value).ptr);
}

std::size_t first_non_utf8(const std::string& s) {
  char32_t cp;
  for (size_t i = 0, n; i < s.size(); i += n)
    if ((n = utf8_at(s, i, &cp)) == 0) return i;
  return std::string::npos;
}

bool utf8_without_controls(const std::string& s) {
  char32_t cp;
  for (size_t i = 0, n; i < s.size(); i += n)
    if ((n = utf8_at(s, i, &cp)) == 0 || is_control(cp)) return false;
  return true;
}

std::string printable(const std::string& s, std::size_t max_bytes, bool* cut) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  char32_t cp;
  if (cut) *cut = false;
  for (size_t i = 0, n; i < s.size(); i += n) {
    if (out.size() >= max_bytes) {
      if (cut) *cut = true;
      return out + "...";
    }
    n = utf8_at(s, i, &cp);
    if (n == 0 || is_control(cp)) {
      for (size_t k = 0; k < std::max<size_t>(n, 1); ++k) {
        const auto c = static_cast<unsigned char>(s[i + k]);
        out += {'\\', 'x', hex[c >> 4], hex[c & 15]};
      }
      n = std::max<size_t>(n, 1);
    } else if (cp == '\\') {
      out += "\\\\";
    } else {
      out.append(s, i, n);
    }
  }
  return out;
}


std::string one_line(const std::string& message) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char ch : message) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) out += {'\\', 'x', hex[c >> 4], hex[c & 15]};
    else out += ch;
  }
  return out;
}

int digits_apart(double bound, double value) {
  detail::TextStream a, b;
  for (int p = 6; p < 17; ++p) {
    a.str("");
    b.str("");
    a << std::setprecision(p) << bound;
    b << std::setprecision(p) << value;
    if (a.str() != b.str()) return p;
  }
  return 17;
}

std::string unopenable_file(const std::string& path, int err) {
  std::error_code ec;
  if (err == ENOENT || err == ENOTDIR || (err == 0 && !std::filesystem::exists(path, ec))) return "no such file";
  return "a file that cannot be opened" + (err != 0 ? ": " + std::string(std::strerror(err)) : std::string());
}

}  // namespace evoik
