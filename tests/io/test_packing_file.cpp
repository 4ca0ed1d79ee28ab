// Packing files: state, model and contacts survive the round trip; files without parameters are refused.
#include "creepkit/core/dynamics/random_sequential_addition.hpp"
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/packing_file.hpp"
#include "support/files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

namespace fs = std::filesystem;
using namespace creepkit;

namespace {
}  // namespace

TEST(PackingFile, RoundTripsStateModelAndContacts) {
  core::ContactModel model = core::ContactModel::octahedra(1.0, 2.5);
  core::RsaParams rp;
  rp.n = 80;
  rp.phi = 0.3;
  rp.seed = 5;
  core::State x = core::random_sequential_addition(model.shapes[0], rp);
  // Compress affinely so that grains overlap and there are contacts to store.
  x.cell = core::Cell::from_metric(x.cell.metric() * 0.55);
  for (std::size_t i = 0; i < x.size(); ++i) x.s_unwrapped[i] += Eigen::Vector3d(1.0, -2.0, 0.0) * static_cast<double>(i % 3);
  const core::Evaluation ev = core::evaluate_configuration(x, model);
  ASSERT_GT(ev.contacts.size(), 10u);
  const fs::path p = (creepkit::test::scratch_dir("packing") / "pack.h5");
  io::write_packing(p, x, ev, io::model_parameters(model, 2e-4, {{"seed", 5}}), "test");
  const io::Packing back = io::read_packing(p);
  EXPECT_EQ(back.pressure, 2e-4);
  EXPECT_EQ(back.model.law.modulus, 2.5);
  EXPECT_EQ(back.model.shapes[0].name(), model.shapes[0].name());
  EXPECT_EQ(back.parameters["seed"].get<int>(), 5);
  ASSERT_EQ(back.state.size(), x.size());
  EXPECT_EQ(back.state.cell.h(), x.cell.h());  // the simulation cell is restored bitwise
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_LT((back.state.s_unwrapped[i] - x.s_unwrapped[i]).norm(), 1e-13) << i;
    EXPECT_LT((back.state.s[i] - x.s[i]).norm(), 1e-13);
    EXPECT_LT(back.state.q[i].angularDistance(x.q[i]), 1e-13);
  }
  // The re-evaluated packing has the same contacts.
  const core::Evaluation ev2 = core::evaluate_configuration(back.state, back.model);
  EXPECT_EQ(ev2.contacts.size(), ev.contacts.size());
  EXPECT_NEAR(ev2.energy, ev.energy, 1e-9 * ev.energy);
}

TEST(PackingFile, RefusesATrajectoryWithoutParameters) {
  const fs::path p = (creepkit::test::scratch_dir("packing") / "plain.h5");
  io::H5mdLayout layout;
  layout.n_grains = 2;
  auto w = io::H5mdWriter::create(p, layout);
  core::Frame f;
  f.cell = core::Cell::from_lammps(5, 5, 5, 0, 0, 0);
  f.position = {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(3, 3, 3)};
  f.orientation = {Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity()};
  f.id = {0, 1};
  w.append(f);
  w.close();
  EXPECT_THAT([&] { io::read_packing(p); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("/parameters/pressure: missing")));
  EXPECT_THAT([&] { io::read_packing((creepkit::test::scratch_dir("packing") / "nonexistent.h5")); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("nonexistent.h5")));
}

// Malformed shape entries give an error naming the file and the field, not a bare JSON type error.
TEST(PackingFile, MalformedShapeParametersNameTheFileAndField) {
  core::ContactModel model = core::ContactModel::octahedra(1.0, 1.0);
  core::RsaParams rp;
  rp.n = 8;
  rp.phi = 0.1;
  rp.seed = 3;
  const core::State x = core::random_sequential_addition(model.shapes[0], rp);
  const core::Evaluation ev = core::evaluate_configuration(x, model);
  nlohmann::json bad_name = io::model_parameters(model, 1e-4, {});
  bad_name["shape"]["name"] = 7;
  const fs::path p1 = (creepkit::test::scratch_dir("packing") / "badname.h5");
  io::write_packing(p1, x, ev, bad_name, "test");
  EXPECT_THAT([&] { io::read_packing(p1); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr(p1.string() + ": /parameters/shape/name: not a string")));
  nlohmann::json bad_vertex = io::model_parameters(model, 1e-4, {});
  bad_vertex["shape"]["vertices"][2] = "x";
  const fs::path p2 = (creepkit::test::scratch_dir("packing") / "badvertex.h5");
  io::write_packing(p2, x, ev, bad_vertex, "test");
  EXPECT_THAT([&] { io::read_packing(p2); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr(p2.string() + ": /parameters/shape/vertices: row 2")));
}
