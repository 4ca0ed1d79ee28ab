// ResultFile: atomic creation, N-d datasets, appendable rows, attributes, units, JSON; the readers.
#include "creepkit/io/result_file.hpp"
#include "io_test_util.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

namespace ck = creepkit;
using ck::test::temp_path;
using testing::HasSubstr;

TEST(ResultFile, DatasetsAppearOnlyAfterCloseAndReadBack) {
  const auto p = temp_path("result.h5");
  {
    ck::io::ResultFile rf(p);
    std::vector<double> f(2 * 3 * 3 * 3);
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = 0.25 * static_cast<double>(k) - 3.0;
    rf.write("/grains/F", std::span<const double>(f), {2, 3, 3, 3});
    rf.write_vector("/grains/id", std::vector<std::int64_t>{5, 7, 9});
    const std::vector<std::uint8_t> valid = {1, 0, 1, 1, 1, 0};
    rf.write("/grains/valid", std::span<const std::uint8_t>(valid), {2, 3});
    rf.write_vector("/macro/time", std::vector<double>{0.0, 1.5}, "t_0");
    const double scalar = 2.5;
    rf.write("/stats/scalar", std::span<const double>(&scalar, 1), {});
    rf.set_attribute("/", "creepkit_version", std::string("0.1.0"));
    rf.set_attribute("/stats", "n_bins", std::int64_t{40});
    rf.set_attribute("/stats/scalar", "weight", 0.5);
    rf.set_unit("/grains/F", "1");
    rf.write_json("/parameters_json", nlohmann::json{{"cutoff", 1.25}, {"mode", "contacts"}});
    EXPECT_FALSE(std::filesystem::exists(p)) << "target must not exist before close()";
    rf.close();
  }
  ASSERT_TRUE(std::filesystem::exists(p));
  const auto F = ck::io::read_double_dataset(p, "/grains/F");
  EXPECT_EQ(F.dims, (std::vector<std::int64_t>{2, 3, 3, 3}));
  EXPECT_EQ(F.data[17], 0.25 * 17 - 3.0);
  EXPECT_EQ(ck::io::read_int_dataset(p, "/grains/id").data, (std::vector<std::int64_t>{5, 7, 9}));
  const auto v = ck::io::read_int_dataset(p, "/grains/valid");
  EXPECT_EQ(v.dims, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(v.data[1], 0);
  EXPECT_EQ(ck::io::read_double_dataset(p, "/stats/scalar").data, (std::vector<double>{2.5}));
  EXPECT_TRUE(ck::io::read_double_dataset(p, "/stats/scalar").dims.empty());
  EXPECT_EQ(ck::io::read_string_attribute(p, "/macro/time", "creepkit_unit"), "t_0");
  EXPECT_EQ(ck::io::read_string_attribute(p, "/grains/F", "creepkit_unit"), "1");
  EXPECT_EQ(ck::io::read_string_attribute(p, "/", "creepkit_version"), "0.1.0");
  const auto j = nlohmann::json::parse(ck::io::read_string_dataset(p, "/parameters_json"));
  EXPECT_EQ(j["cutoff"].get<double>(), 1.25);
  EXPECT_TRUE(ck::io::has_object(p, "/stats"));
  EXPECT_FALSE(ck::io::has_object(p, "/nothing"));
  // no temporary left behind
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().string().find("result.h5.tmp"), std::string::npos) << e.path();
}

TEST(ResultFile, RowsAppendIncrementally) {
  const auto p = temp_path("rows.h5");
  ck::io::ResultFile rf(p);
  const std::size_t g = rf.create_rows("/grains/gamma", ck::io::ResultType::kFloat64, {4}, "1");
  const std::size_t t = rf.create_rows("/pairs/frame_a", ck::io::ResultType::kInt64, {});
  const std::size_t m = rf.create_rows("/grains/valid", ck::io::ResultType::kUInt8, {2, 2});
  for (int k = 0; k < 5; ++k) {
    const std::vector<double> row = {1.0 * k, 2.0 * k, 3.0 * k, 4.0 * k};
    rf.append_rows(g, std::span<const double>(row));
    const std::int64_t a = 10 + k;
    rf.append_rows(t, std::span<const std::int64_t>(&a, 1));
    const std::vector<std::uint8_t> vm = {1, 0, 0, static_cast<std::uint8_t>(k % 2)};
    rf.append_rows(m, std::span<const std::uint8_t>(vm));
  }
  const std::vector<double> two_rows = {-1, -2, -3, -4, -5, -6, -7, -8};
  rf.append_rows(g, std::span<const double>(two_rows));
  EXPECT_EQ(rf.rows(g), 7);
  EXPECT_THROW(rf.append_rows(g, std::span<const double>(two_rows.data(), 3)), std::invalid_argument);
  EXPECT_THROW(rf.append_rows(t, std::span<const double>(two_rows.data(), 1)), std::invalid_argument);
  rf.close();
  const auto gamma = ck::io::read_double_dataset(p, "/grains/gamma");
  EXPECT_EQ(gamma.dims, (std::vector<std::int64_t>{7, 4}));
  EXPECT_EQ(gamma.data[4 * 3 + 2], 9.0);
  EXPECT_EQ(gamma.data[4 * 6 + 3], -8.0);
  EXPECT_EQ(ck::io::read_int_dataset(p, "/pairs/frame_a").data, (std::vector<std::int64_t>{10, 11, 12, 13, 14}));
  const auto valid = ck::io::read_int_dataset(p, "/grains/valid");
  EXPECT_EQ(valid.dims, (std::vector<std::int64_t>{5, 2, 2}));
  EXPECT_EQ(valid.data[4 * 3 + 3], 1);
}

TEST(ResultFile, WithoutCloseNothingIsLeftAndAnOldResultSurvives) {
  const auto p = temp_path("keep.h5");
  {
    ck::io::ResultFile rf(p);
    rf.write_vector("/x", std::vector<double>{1.0});
    rf.close();
  }
  {
    ck::io::ResultFile rf(p);
    rf.write_vector("/x", std::vector<double>{2.0});
    // destroyed without close(), as after an exception
  }
  EXPECT_EQ(ck::io::read_double_dataset(p, "/x").data, (std::vector<double>{1.0}));
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().string().find("keep.h5.tmp"), std::string::npos) << e.path();
}

TEST(ResultFile, BadWritesAndReadsNameTheDataset) {
  const auto p = temp_path("bad.h5");
  ck::io::ResultFile rf(p);
  const std::vector<double> d = {1, 2, 3};
  try {
    rf.write("/a/b", std::span<const double>(d), {2, 2});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("/a/b: 3 values for a shape of 4"));
  }
  rf.write("/a/b", std::span<const double>(d), {3});
  EXPECT_THROW(rf.write("/a/b", std::span<const double>(d), {3}), std::invalid_argument);  // exists
  rf.close();
  try {
    ck::io::read_double_dataset(p, "/a/c");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(p.string() + ": missing dataset /a/c"));
  }
  EXPECT_THROW(ck::io::read_double_dataset(temp_path("none.h5"), "/x"), std::runtime_error);
}
