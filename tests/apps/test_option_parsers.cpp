// Option values from the command line: numbers are checked before any conversion, errors quote the
// value as one printable line.
#include "checkpoint_every.hpp"
#include "parse_numbers.hpp"

#include <boost/program_options/errors.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

using namespace creepkit;
using ::testing::HasSubstr;

namespace {

std::string checkpoint_error(const std::string& text) {
  try {
    app::parse_checkpoint_every(text);
  } catch (const boost::program_options::error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(CheckpointEvery, IntervalsParse) {
  EXPECT_EQ(app::parse_checkpoint_every("10min").seconds, 600.0);
  EXPECT_EQ(app::parse_checkpoint_every("90s").seconds, 90.0);
  const app::CheckpointEvery c = app::parse_checkpoint_every("5000steps");
  EXPECT_EQ(c.steps, 5000);
  EXPECT_EQ(c.seconds, 0.0);
}

TEST(CheckpointEvery, StepCountsMustBeWholeNumbersAnInt64Holds) {
  EXPECT_THAT(checkpoint_error("1e300steps"), HasSubstr("--checkpoint-every 1e300steps: expected e.g."));
  EXPECT_THAT(checkpoint_error("0.5steps"), HasSubstr("--checkpoint-every 0.5steps: expected"));
  EXPECT_THAT(checkpoint_error("infs"), HasSubstr("--checkpoint-every infs: expected"));
  EXPECT_THAT(checkpoint_error("1e308min"), HasSubstr("--checkpoint-every 1e308min: expected"));
}

TEST(CheckpointEvery, BinaryValueIsEscapedInTheMessage) {
  EXPECT_THAT(checkpoint_error(std::string("1\n\x02s", 4)), HasSubstr("--checkpoint-every 1\\n\\x02s: expected"));
}

TEST(NumberList, BadTokenIsQuotedOnOneLine) {
  try {
    app::parse_number_list("1,\x01\n2", "--origin");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--origin: '\\x01\\n2' is not a finite number"));
  }
}
