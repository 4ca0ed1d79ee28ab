// core::excerpt: untrusted text quoted in a one-line error message.
#include "creepkit/core/excerpt.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ck = creepkit;

TEST(Excerpt, PrintableTextIsKeptAsItIs) {
  EXPECT_EQ(ck::core::excerpt("ITEM: TIMESTEP 12"), "ITEM: TIMESTEP 12");
  EXPECT_EQ(ck::core::excerpt(""), "");
}

TEST(Excerpt, ControlAndNonAsciiBytesAreEscaped) {
  EXPECT_EQ(ck::core::excerpt(std::string("a\nb\rc\td\x01\x7f\xff", 10)), "a\\nb\\rc\\td\\x01\\x7f\\xff");
  EXPECT_EQ(ck::core::excerpt(std::string("\0z", 2)), "\\x00z");
}

TEST(Excerpt, LongTextIsCutAfterMaxCharsInputBytes) {
  const std::string line(500, 'x');
  const std::string e = ck::core::excerpt(line);
  // Built in place: GCC 12 at -O1 and above falsely reports -Warray-bounds in the move of the temporary
  // std::string that operator+(std::string&&, const char*) returns (a known GCC 12 false positive).
  std::string expected(ck::core::kExcerptChars, 'x');
  expected += "...";
  EXPECT_EQ(e, expected);
  EXPECT_EQ(ck::core::excerpt("abcdef", 3), "abc...");
  EXPECT_EQ(ck::core::excerpt("abc", 3), "abc");
  const std::string binary(300, '\x02');
  EXPECT_EQ(ck::core::excerpt(binary).size(), 4 * ck::core::kExcerptChars + 3);
}
