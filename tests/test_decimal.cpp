// The one decimal reader (evoik/detail/decimal.hpp) against glibc's strtod,
// an independent, correctly rounding reader, and its statuses by example.
#include <gtest/gtest.h>

#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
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
