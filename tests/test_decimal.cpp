// The one decimal reader (evoik/detail/decimal.hpp) against glibc's strtod,
// an independent, correctly rounding reader, and its statuses by example.
#include <gtest/gtest.h>

#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "evoik/detail/decimal.hpp"

namespace {

using evoik::detail::DecimalStatus;
using evoik::detail::read_decimal;

const char* status_name(DecimalStatus s) {
  switch (s) {
    case DecimalStatus::Number: return "Number";
    case DecimalStatus::NotDecimal: return "NotDecimal";
    case DecimalStatus::NonFinite: return "NonFinite";
    case DecimalStatus::Overflow: return "Overflow";
    case DecimalStatus::Underflow: return "Underflow";
  }
  return "?";
}

TEST(Decimal, StatusesByExample) {
  const std::pair<const char*, DecimalStatus> cases[] = {
      {"431.8", DecimalStatus::Number},     {"-0", DecimalStatus::Number},        {"+1.5e+3", DecimalStatus::Number},
      {".5", DecimalStatus::Number},        {"5.", DecimalStatus::Number},        {"00012", DecimalStatus::Number},
      {"4.9e-324", DecimalStatus::Number},  {"0e999999999999", DecimalStatus::Number},
      {"1e400", DecimalStatus::Overflow},   {"-1.8e308", DecimalStatus::Overflow}, {"0.001e311", DecimalStatus::Number},
      {"1e-400", DecimalStatus::Underflow}, {"-2.5e-999", DecimalStatus::Underflow}, {"100000e-330", DecimalStatus::Underflow},
      {"1e-99999999999999999999", DecimalStatus::Underflow},
      {"inf", DecimalStatus::NonFinite},    {"-Infinity", DecimalStatus::NonFinite}, {"NaN", DecimalStatus::NonFinite},
      {"", DecimalStatus::NotDecimal},      {"+", DecimalStatus::NotDecimal},     {".", DecimalStatus::NotDecimal},
      {"e5", DecimalStatus::NotDecimal},    {"1e", DecimalStatus::NotDecimal},    {"1e+", DecimalStatus::NotDecimal},
      {"0x10", DecimalStatus::NotDecimal},  {"0x1p-1", DecimalStatus::NotDecimal}, {" 1", DecimalStatus::NotDecimal},
      {"1 ", DecimalStatus::NotDecimal},    {"1,5", DecimalStatus::NotDecimal},   {"1.2.3", DecimalStatus::NotDecimal},
      {"1e5.5", DecimalStatus::NotDecimal}, {"1_000", DecimalStatus::NotDecimal}, {"nan(1)", DecimalStatus::NotDecimal},
      {"--1", DecimalStatus::NotDecimal},   {"infinit", DecimalStatus::NotDecimal},
  };
  for (const auto& [text, want] : cases)
    EXPECT_EQ(status_name(read_decimal(text).status), std::string(status_name(want))) << "text '" << text << "'";
  EXPECT_TRUE(std::signbit(read_decimal("-0").value)) << "-0 keeps its sign";
  EXPECT_EQ(read_decimal("4.9e-324").value, std::nextafter(0.0, 1.0)) << "the smallest subnormal is a number, not 0";
}

// Random decimals of every shape read to the bits strtod gives, and its range
// errors to the statuses: 0 with ERANGE from digits not all 0 underflows,
// HUGE_VAL overflows (a subnormal with ERANGE is a number).
TEST(Decimal, AgreesWithStrtodOnRandomDecimals) {
  std::mt19937_64 rng(20261218);
  const auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  int checked = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    std::string s;
    if (pick(3) == 0) s += pick(2) ? '-' : '+';
    const int before = pick(25), after = pick(4) ? pick(25) : 0;
    for (int i = 0; i < before; ++i) s += static_cast<char>('0' + (pick(4) == 0 ? 0 : pick(10)));
    if (after > 0 || pick(2)) s += '.';
    for (int i = 0; i < after; ++i) s += static_cast<char>('0' + pick(10));
    if (pick(2)) {
      s += pick(2) ? 'e' : 'E';
      if (pick(2)) s += pick(2) ? '-' : '+';
      s += std::to_string(pick(5) == 0 ? pick(1000) : pick(340));
    }
    const bool grammar = before + after > 0;
    errno = 0;
    char* end = nullptr;
    const double want = std::strtod(s.c_str(), &end);
    const bool erange = errno == ERANGE;
    const evoik::detail::DecimalRead got = read_decimal(s);
    if (!grammar) {
      EXPECT_EQ(status_name(got.status), std::string("NotDecimal")) << "text '" << s << "'";
      continue;
    }
    ASSERT_EQ(end, s.c_str() + s.size()) << "strtod stopped early in '" << s << "' (the test's grammar is strtod's)";
    const bool nonzero_digits = s.substr(0, s.find_first_of("eE")).find_first_of("123456789") != std::string::npos;
    DecimalStatus expected = DecimalStatus::Number;
    if (erange && std::isinf(want)) expected = DecimalStatus::Overflow;
    else if (erange && want == 0 && nonzero_digits) expected = DecimalStatus::Underflow;
    ASSERT_EQ(status_name(got.status), std::string(status_name(expected)))
        << "text '" << s << "': strtod " << want << (erange ? " (ERANGE)" : "") << ", read_decimal " << got.value;
    if (expected == DecimalStatus::Number) {
      ASSERT_EQ(std::memcmp(&got.value, &want, sizeof want), 0)
          << "text '" << s << "': strtod " << std::hexfloat << want << ", read_decimal " << got.value;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000) << "most random texts are numbers";
}

// The integer reader the CLI's integer flags and --seed share, by example and
// against strtoll / strtoull on random texts (their ERANGE for range, and
// strtoull's wrap of "-5" refused: a seed has no sign).
TEST(DecimalInteger, AgreesWithStrtollAndStrtoull) {
  using evoik::detail::IntegerStatus;
  using evoik::detail::read_integer;
  long long s = 7;
  std::uint64_t u = 7;
  EXPECT_EQ(read_integer("010", &s), IntegerStatus::Number);
  EXPECT_EQ(s, 10) << "no octal";
  EXPECT_EQ(read_integer("-0", &u), IntegerStatus::Number);
  EXPECT_EQ(u, 0u) << "-0 is 0, unsigned too";
  EXPECT_EQ(read_integer("+18446744073709551615", &u), IntegerStatus::Number);
  EXPECT_EQ(u, 18446744073709551615u);
  EXPECT_EQ(read_integer("18446744073709551616", &u), IntegerStatus::OutOfRange);
  EXPECT_EQ(read_integer("-1", &u), IntegerStatus::OutOfRange) << "no sign for an unsigned (strtoull wraps it)";
  EXPECT_EQ(read_integer("-9223372036854775808", &s), IntegerStatus::Number);
  EXPECT_EQ(s, std::numeric_limits<long long>::min());
  EXPECT_EQ(read_integer("-9223372036854775809", &s), IntegerStatus::OutOfRange);
  for (const char* bad : {"", "+", "-", "0x10", "1e3", "16.0", " 1", "1 ", "--1", "+-1", "1_0", "\xd9\xa1"})
    EXPECT_EQ(read_integer(bad, &s), IntegerStatus::NotInteger) << "'" << bad << "'";
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100000; ++trial) {
    std::string t;
    const int sign = static_cast<int>(rng() % 3);
    if (sign) t += sign == 1 ? '+' : '-';
    const int n = 1 + static_cast<int>(rng() % 22);
    for (int i = 0; i < n; ++i) t += static_cast<char>('0' + rng() % 10);
    errno = 0;
    const long long want_s = std::strtoll(t.c_str(), nullptr, 10);
    const bool range_s = errno == ERANGE;
    ASSERT_EQ(read_integer(t, &s), range_s ? IntegerStatus::OutOfRange : IntegerStatus::Number) << t;
    if (!range_s) {
      ASSERT_EQ(s, want_s) << t;
    }
    errno = 0;
    const unsigned long long want_u = std::strtoull(t.c_str(), nullptr, 10);
    const bool zero = t.find_first_not_of("+-0") == std::string::npos;
    const bool range_u = errno == ERANGE || (t[0] == '-' && !zero);
    ASSERT_EQ(read_integer(t, &u), range_u ? IntegerStatus::OutOfRange : IntegerStatus::Number) << t;
    if (!range_u) {
      ASSERT_EQ(u, zero ? 0u : want_u) << t;
    }
  }
}

// The CLI hands CLI11 (which reads a double with strtold and a cast: two
// roundings) 17 digits of the double read here: strtold and the cast give it
// back, where the text as written may round twice to another double.
TEST(Decimal, SeventeenDigitsSurviveStrtoldAndACast) {
  const auto via_strtold = [](const std::string& text) { return static_cast<double>(std::strtold(text.c_str(), nullptr)); };
  const auto digits17 = [](double v) {
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17).ptr);
  };
  // just above the halfway point between 1 and the next double: rounds up, once; strtold to 64 bits lands on the
  // halfway point, and the cast rounds it to even (1)
  const std::string above_half = "1.00000000000000011102230246251565404236316680908203126";
  const double once = read_decimal(above_half).value;
  EXPECT_EQ(once, std::nextafter(1.0, 2.0)) << "read_decimal rounds once";
  if (LDBL_MANT_DIG == 64) {
    EXPECT_EQ(via_strtold(above_half), 1.0) << "the double rounding the 17 digits avoid (x87 long double)";
  }
  EXPECT_EQ(via_strtold(digits17(once)), once) << digits17(once);
  std::mt19937_64 rng(17);
  for (int i = 0; i < 100000; ++i) {
    std::uint64_t bits = rng();
    double v = 0;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    ASSERT_EQ(via_strtold(digits17(v)), v) << std::hexfloat << v << " as " << digits17(v);
  }
}

}  // namespace
