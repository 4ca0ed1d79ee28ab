// Number text for tables and command lines: the shortest decimal that reads back as exactly the double.
#include "creepkit/core/format.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

namespace {

using creepkit::core::format_shortest;

TEST(FormatShortest, DecimalLiteralsComeBackAsTyped) {
  EXPECT_EQ(format_shortest(0.1), "0.1");
  EXPECT_EQ(format_shortest(2e-5), "2e-05");
  EXPECT_EQ(format_shortest(4e-7), "4e-07");
  EXPECT_EQ(format_shortest(1154.0), "1154");
  EXPECT_EQ(format_shortest(-3.25), "-3.25");
  EXPECT_EQ(format_shortest(0.0), "0");
  EXPECT_EQ(format_shortest(-0.0), "-0");
}

TEST(FormatShortest, ComputedValuesKeepTheDigitsThatDistinguishThem) {
  // 0.1 + 0.2 is not the double nearest 0.3: the text must say so, or the round trip would lose it.
  EXPECT_EQ(format_shortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_shortest(57.7 * 23.0), "1327.1000000000001");  // 23 tau_1 of a study, in t_0
}

TEST(FormatShortest, NonFiniteValuesAreNamed) {
  EXPECT_EQ(format_shortest(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_shortest(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_shortest(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(FormatShortest, EveryDoubleReadsBackBitForBitAndIsNoLongerThanItsSeventeenDigitForm) {
  std::mt19937_64 rng(20261213);
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    // Random bit patterns cover every exponent, subnormals included; skip NaN and infinities.
    const double x = std::bit_cast<double>(rng());
    if (!std::isfinite(x)) continue;
    const std::string s = format_shortest(x);
    const double back = std::strtod(s.c_str(), nullptr);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(x)) << s;
    // Never longer than %.17g's form of the same value (shortest means it).
    char longest[40];
    std::snprintf(longest, sizeof longest, "%.17g", x);
    EXPECT_LE(s.size(), std::string(longest).size()) << s << " vs " << longest;
    ++checked;
  }
  EXPECT_GT(checked, 19000);
}

}  // namespace
