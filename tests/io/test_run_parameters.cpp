// The typed /parameters records: a creep run's block and a packing's model survive JSON and HDF5 with the
// keys and values creepkit-creep has always written, older blocks read with their defaults, and the
// committed packings parse.
#include "creepkit/io/creep_parameters.hpp"
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/packing_parameters.hpp"
#include "creepkit/io/trajectory_reader.hpp"
#include "support/files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;
using namespace creepkit;
using nlohmann::json;

namespace {

io::CreepParameters sample_run() {
  io::CreepParameters p;
  p.packing = "/data/packings/p.h5";
  core::CreepProtocol& c = p.protocol;
  c.sigma_ext = 1e-6;
  c.pressure = 1e-4;
  c.duration = 2000.0;
  c.mode = core::DissipationMode::kCartesianDrag;
  c.dt = 0.5;
  c.D_g = 1.0;
  c.D_r = 1.0;
  c.D_c = 0.25;
  c.frames_log_from = 5.0;
  c.frames_per_decade = 20;
  c.frames_every = 20.0;
  c.frames_every_until = 300.0;
  c.frames_at = {100.0, 250.5};
  c.observables_every = 2.0;
  c.skin = 0.3;
  c.integrator = "rkc2:8";
  c.fixed_cell = false;
  c.step_strain_xx = -1e-4;
  p.sigma_int_before_step = std::array<double, 6>{1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0};
  return p;
}

void expect_same(const io::CreepParameters& a, const io::CreepParameters& b) {
  EXPECT_EQ(a.packing, b.packing);
  EXPECT_EQ(to_json(a), to_json(b));
  EXPECT_EQ(a.protocol.frames_at, b.protocol.frames_at);
  EXPECT_EQ(a.protocol.integrator, b.protocol.integrator);
  EXPECT_EQ(a.protocol.mode, b.protocol.mode);
  EXPECT_EQ(a.sigma_int_before_step, b.sigma_int_before_step);
}

}  // namespace

TEST(CreepParameters, WritesTheKeysAndValuesCreepkitCreepHasAlwaysWritten) {
  const io::CreepParameters p = sample_run();
  const json expected = {{"packing", "/data/packings/p.h5"}, {"sigma_ext", 1e-6}, {"duration", 2000.0},
                         {"mode", "B"}, {"dt", 0.5}, {"D_g", 1.0}, {"D_r", 1.0}, {"D_c", 0.25},
                         {"frames_log_from", 5.0}, {"frames_per_decade", 20}, {"frames_every", 20.0},
                         {"frames_every_until", 300.0}, {"frames_at", {100.0, 250.5}}, {"observables_every", 2.0}, {"skin", 0.3},
                         {"integrator", "rkc2:8"}, {"fixed_cell", false}, {"step_strain_xx", -1e-4}};
  EXPECT_EQ(io::creep_run_options(p).dump(), expected.dump());  // same keys, value types and text
  json block = expected;
  block["pressure"] = 1e-4;
  block["t_0"] = "D_g/(Y d_p)";
  block["sigma_int_before_step"] = {1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0};
  EXPECT_EQ(io::to_json(p).dump(), block.dump());
}

TEST(CreepParameters, RoundTripsThroughJsonAndAnH5mdFile) {
  const io::CreepParameters p = sample_run();
  expect_same(io::creep_parameters_from_json(json{{"creep", io::to_json(p)}}), p);
  io::CreepParameters a = p;
  a.protocol.mode = core::DissipationMode::kLatticeDrag;
  a.protocol.frames_at.clear();
  a.sigma_int_before_step.reset();
  EXPECT_EQ(io::to_json(a)["t_0"], "D_g/(Y d_p^3)");
  const fs::path f = creepkit::test::scratch_dir("run_parameters") / "traj.h5";
  io::H5mdLayout layout;
  layout.n_grains = 1;
  layout.orientation = false;
  {
    auto w = io::H5mdWriter::create(f, layout, json{{"pressure", 1e-4}, {"creep", io::to_json(a)}});
    core::Frame fr;
    fr.cell = core::Cell::from_h(Eigen::Matrix3d::Identity() * 3.0);
    fr.position = {Eigen::Vector3d(0.5, 0.5, 0.5)};
    fr.id = {0};
    w.append(fr);
    w.close();
  }
  const std::optional<json> back = io::open_trajectory(f)->parameters();
  ASSERT_TRUE(back.has_value());
  expect_same(io::creep_parameters_from_json(*back), a);
}

TEST(CreepParameters, AnOlderBlockReadsWithTheDefaultsOfTheKeysAddedSince) {
  // A block as the first creepkit-creep wrote it: no integrator, fixed_cell, step_strain_xx,
  // frames_every_until, pressure.
  const json old = {{"pressure", 2e-5},
                    {"creep",
                     {{"packing", "/p.h5"}, {"sigma_ext", 1e-7}, {"duration", 100.0}, {"mode", "A"}, {"dt", 0.1},
                      {"D_g", 1.0}, {"D_r", 1.0}, {"D_c", 1.0}, {"frames_log_from", 1.0}, {"frames_per_decade", 10},
                      {"frames_every", 0.0}, {"frames_at", json::array()}, {"observables_every", 0.0}, {"skin", 0.3}}}};
  const io::CreepParameters p = io::creep_parameters_from_json(old);
  EXPECT_EQ(p.protocol.pressure, 2e-5);  // the packing's
  EXPECT_EQ(p.protocol.integrator, "heun");
  EXPECT_FALSE(p.protocol.fixed_cell);
  EXPECT_EQ(p.protocol.step_strain_xx, 0.0);
  EXPECT_EQ(p.protocol.frames_every_until, 0.0);
  EXPECT_EQ(p.protocol.mode, core::DissipationMode::kLatticeDrag);
  EXPECT_EQ(p.protocol.frames_per_decade, 10);
  json bad = old;
  bad["creep"].erase("dt");
  EXPECT_THAT([&] { (void)io::creep_parameters_from_json(bad); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("/parameters/creep/dt: missing")));
  EXPECT_THROW((void)io::creep_parameters_from_json(json{{"pressure", 1.0}}), std::runtime_error);
}

// Mode A / Mode B: files keep the letters they have always stored ("A", "B"), and every spelling a file or
// the command line may hold reads back to the same mode; anything else is refused with the accepted names.
TEST(CreepParameters, DissipationModesStoreTheirLettersAndReadEverySpelling) {
  EXPECT_EQ(io::dissipation_mode_name(core::DissipationMode::kLatticeDrag), "A");
  EXPECT_EQ(io::dissipation_mode_name(core::DissipationMode::kCartesianDrag), "B");
  for (const char* a : {"A", "a", "lattice-drag"}) EXPECT_EQ(core::parse_dissipation_mode(a), core::DissipationMode::kLatticeDrag) << a;
  for (const char* b : {"B", "b", "cartesian-drag"})
    EXPECT_EQ(core::parse_dissipation_mode(b), core::DissipationMode::kCartesianDrag) << b;
  for (const char* bad : {"", "C", "AB", "Lattice-Drag", "lattice", " B"})
    EXPECT_THAT([&] { (void)core::parse_dissipation_mode(bad); },
                ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("cartesian-drag"))) << bad;
  io::CreepParameters p = sample_run();
  json block = io::to_json(p);
  EXPECT_EQ(block["mode"], "B");
  block["mode"] = "b";
  const io::CreepParameters lower = io::creep_parameters_from_json(json{{"creep", block}});
  EXPECT_EQ(lower.protocol.mode, core::DissipationMode::kCartesianDrag);
  EXPECT_EQ(io::creep_run_options(lower)["mode"], "B");
}

TEST(PackingParameters, TheCommittedPackingsParseToTheirModel) {
  for (const std::string name : {"packings/oct_n64_p1e-3_s3.h5", "packings/oct_n128_p1e-4_s1.h5"}) {
    const std::optional<json> p = io::open_trajectory(std::string(CREEPKIT_TEST_DATA_DIR) + "/" + name)->parameters();
    ASSERT_TRUE(p.has_value()) << name;
    const io::PackingParameters pp = io::packing_parameters_from_json(*p);
    EXPECT_EQ(pp.shape, "octahedron");
    EXPECT_EQ(pp.d_p, 1.0);
    EXPECT_EQ(pp.model.shapes.at(0).name(), "octahedron");
    EXPECT_EQ(pp.model.law.modulus, pp.modulus);
    ASSERT_TRUE(pp.seed && pp.skin);
    EXPECT_GT(*pp.skin, 0.0);
  }
  const std::optional<json> p =
      io::open_trajectory(std::string(CREEPKIT_TEST_DATA_DIR) + "/packings/oct_n64_p1e-3_s3.h5")->parameters();
  const io::PackingParameters pp = io::packing_parameters_from_json(*p);
  EXPECT_EQ(pp.pressure, 1e-3);
  EXPECT_EQ(*pp.seed, 3u);
}

TEST(PackingParameters, AMissingOrBadFieldIsNamed) {
  const core::ContactModel m = core::ContactModel::octahedra();
  json p = {{"pressure", 1e-4}, {"modulus", 1.0}, {"normalising_volume", m.law.normalising_volume},
            {"shape", {{"name", "octahedron"}}}};
  EXPECT_EQ(io::packing_parameters_from_json(p).model.shapes.size(), 1u);
  json q = p;
  q.erase("modulus");
  EXPECT_THAT([&] { (void)io::packing_parameters_from_json(q); },
              ::testing::ThrowsMessage<std::runtime_error>(::testing::HasSubstr("/parameters/modulus: missing")));
  q = p;
  q["shape"]["name"] = "dodecahedron";
  EXPECT_THROW((void)io::packing_parameters_from_json(q), std::runtime_error);
}
