#pragma once
// The library's own (not installed): the one reader of a decimal number that
// robot files, the CLI's flags and lists, CSV fields and the bench share, and
// the one of a decimal integer that the CLI's integer flags and --seed share.
#include <charconv>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace evoik::detail {

enum class DecimalStatus {
  Number,      ///< value holds it (a subnormal included: it is not 0)
  NotDecimal,  ///< not [+-]digits[.digits][e[+-]digits] (hex, blanks, a comma, empty, ...)
  NonFinite,   ///< inf, infinity or nan in any case, signed or not
  Overflow,    ///< a decimal number past a double's range (1e400)
  Underflow,   ///< a decimal number other than 0 that a double would hold as 0 (1e-400)
};

struct DecimalRead {
  double value = 0;
  DecimalStatus status = DecimalStatus::NotDecimal;
};

/// `s` whole as a plain decimal number: an optional sign, digits with an optional
/// point (".5" and "5." too), an optional exponent. No blanks (callers trim what
/// their format allows), no hex, in the "C" locale whatever the program's (a
/// decimal comma is no point). strtod alone read 0x10 as 16, skipped leading
/// blanks, and took 1e-400 to 0 without a word.
inline DecimalRead read_decimal(std::string_view s) {
  DecimalRead r;
  size_t i = 0;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) ++i;
  const std::string_view body = s.substr(i);
  const auto lower_is = [&body](std::string_view word) {
    if (body.size() != word.size()) return false;
    for (size_t k = 0; k < word.size(); ++k)
      if ((body[k] | 0x20) != word[k]) return false;
    return true;
  };
  if (lower_is("inf") || lower_is("infinity") || lower_is("nan")) {
    r.status = DecimalStatus::NonFinite;
    return r;
  }
  // the grammar, and the power of ten of the first digit other than 0 (for a
  // range error's side: 1e-400 underflows, 1e400 overflows)
  long long leading = 0;
  bool nonzero = false;
  size_t digits = 0;
  const auto digit = [&](char c, long long place) {
    ++digits;
    if (c != '0' && !nonzero) {
      nonzero = true;
      leading = place;
    }
  };
  size_t k = i;
  size_t before_point = 0;
  while (k < s.size() && s[k] >= '0' && s[k] <= '9') ++before_point, ++k;
  for (size_t d = 0; d < before_point; ++d) digit(s[i + d], static_cast<long long>(before_point - d) - 1);
  if (k < s.size() && s[k] == '.') {
    ++k;
    for (long long place = -1; k < s.size() && s[k] >= '0' && s[k] <= '9'; ++k, --place) digit(s[k], place);
  }
  if (digits == 0) return r;  // (".", "e5", "", "+")
  long long exponent = 0;
  if (k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
    ++k;
    const bool negative = k < s.size() && s[k] == '-';
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    const size_t first = k;
    for (; k < s.size() && s[k] >= '0' && s[k] <= '9'; ++k)
      if (exponent < 1000000000) exponent = exponent * 10 + (s[k] - '0');  // (saturates: past any double either way)
    if (k == first) return r;  // ("1e", "1e+")
    if (negative) exponent = -exponent;
  }
  if (k != s.size()) return r;
  // from_chars: locale-free, and it refuses what it would round to 0 or infinity (no leading '+' taken)
  const char* begin = s.data() + (s[0] == '+' ? 1 : 0);
  double v = 0;
  const auto [at, ec] = std::from_chars(begin, s.data() + s.size(), v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    r.status = nonzero && leading + exponent < 0 ? DecimalStatus::Underflow : DecimalStatus::Overflow;
    return r;
  }
  if (ec != std::errc() || at != s.data() + s.size()) return r;  // (not reached: the grammar is from_chars')
  r.value = v;
  r.status = DecimalStatus::Number;
  return r;
}

enum class IntegerStatus { Number, NotInteger, OutOfRange };

/// `s` whole as a decimal integer of type T: an optional sign, then digits
/// (leading zeros are no octal: 010 is ten); "-0" is 0 for an unsigned T too.
/// No blanks (callers trim), no hex, no exponent or point. *out is set where
/// the status is Number.
template <typename T>
IntegerStatus read_integer(std::string_view s, T* out) {
  const bool minus = !s.empty() && s[0] == '-';
  const std::string_view digits = s.substr(!s.empty() && (s[0] == '+' || s[0] == '-') ? 1 : 0);
  if (digits.empty()) return IntegerStatus::NotInteger;
  for (const char c : digits)
    if (c < '0' || c > '9') return IntegerStatus::NotInteger;
  if (minus && digits.find_first_not_of('0') == std::string_view::npos) {
    *out = 0;
    return IntegerStatus::Number;
  }
  if (minus && !std::is_signed<T>::value) return IntegerStatus::OutOfRange;
  T v = 0;
  // (from the sign for a negative: from_chars reads '-', not '+')
  const char* begin = minus ? s.data() : digits.data();
  const auto [at, ec] = std::from_chars(begin, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) return IntegerStatus::OutOfRange;
  if (ec != std::errc() || at != s.data() + s.size()) return IntegerStatus::NotInteger;
  *out = v;
  return IntegerStatus::Number;
}

/// Why a read that is not a Number is none, as messages end: ", which is past a
/// double's range (about 1.8e308 in magnitude)"; empty for Number and NotDecimal.
inline std::string decimal_range_note(DecimalStatus status) {
  switch (status) {
    case DecimalStatus::Overflow: return ", which is past a double's range (about 1.8e308 in magnitude)";
    case DecimalStatus::Underflow: return ", which underflows a double to 0 (write 0 for zero)";
    case DecimalStatus::NonFinite: return ", which is not finite";
    default: return "";
  }
}

}  // namespace evoik::detail
