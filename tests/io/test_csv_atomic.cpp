// CsvWriter and AtomicFile: the table lands only on close(), complete, at full precision.
#include "creepkit/io/atomic_file.hpp"
#include "creepkit/io/csv_writer.hpp"
#include "support/files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using creepkit::test::slurp;
using ::testing::HasSubstr;

namespace {
}  // namespace

TEST(CsvWriter, WritesHeaderAndRoundTripsDoublesExactly) {
  const fs::path p = (creepkit::test::scratch_dir("csv") / "t.csv");
  const double x = 0.1 + 0.2, tiny = 1.2345678901234567e-300;
  {
    creepkit::io::CsvWriter w(p, {"time", "gamma", "flag"});
    EXPECT_FALSE(fs::exists(p));  // nothing at the target until close()
    w.row({x, tiny, std::numeric_limits<double>::quiet_NaN()});
    w.row({-1.0, std::numeric_limits<double>::infinity(), 3.0});
    w.close();
  }
  ASSERT_TRUE(fs::exists(p));
  std::istringstream in(slurp(p));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time,gamma,flag");
  std::getline(in, line);
  std::istringstream row(line);
  std::string a, b, c;
  std::getline(row, a, ',');
  std::getline(row, b, ',');
  std::getline(row, c, ',');
  EXPECT_EQ(std::stod(a), x);  // bitwise round trip at %.17g
  EXPECT_EQ(std::stod(b), tiny);
  EXPECT_EQ(c, "nan");
  std::getline(in, line);
  EXPECT_EQ(line, "-1,inf,3");
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(CsvWriter, WithoutCloseLeavesNoFileAndKeepsThePreviousOne) {
  const fs::path p = (creepkit::test::scratch_dir("csv") / "keep.csv");
  {
    creepkit::io::CsvWriter w(p, {"a"});
    w.row({1.0});
    w.close();
  }
  {
    creepkit::io::CsvWriter w(p, {"a"});
    w.row({2.0});
    // destroyed without close(): a failed run
  }
  EXPECT_EQ(slurp(p), "a\n1\n");
  EXPECT_FALSE(fs::exists(fs::path(p.string() + ".tmp-" + std::to_string(::getpid()))));
}

TEST(CsvWriter, RejectsWrongRowLengthAndBadColumnNames) {
  const fs::path p = (creepkit::test::scratch_dir("csv") / "bad.csv");
  creepkit::io::CsvWriter w(p, {"a", "b"});
  EXPECT_THAT([&] { w.row({1.0}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("row has 1 values, the header 2")));
  EXPECT_THROW(creepkit::io::CsvWriter((creepkit::test::scratch_dir("csv") / "bad2.csv"), {"a,b"}), std::invalid_argument);
  EXPECT_THAT([&] { creepkit::io::CsvWriter(fs::path("/nonexistent-dir/x.csv"), {"a"}); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("/nonexistent-dir/x.csv")));
}

TEST(AtomicFile, CommitRenamesOntoTarget) {
  const fs::path p = (creepkit::test::scratch_dir("csv") / "a.bin");
  creepkit::io::AtomicFile f(p);
  { std::ofstream(f.temp_path()) << "payload"; }
  EXPECT_FALSE(fs::exists(p));
  f.commit();
  EXPECT_EQ(slurp(p), "payload");
  EXPECT_FALSE(fs::exists(f.temp_path()));
}
