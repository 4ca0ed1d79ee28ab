#pragma once
// A foreign H5MD 1.1 trajectory (one particles group, no /creepkit group), written with the raw HDF5 C API
// the way other engines and MDAnalysis write them: box/edges/value rows = box vectors in whatever gauge the
// caller gives, positions as given (wrapped or not), an optional time-dependent id and image dataset.
// Links HDF5::HDF5.
#include <Eigen/Core>
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace creepkit::test {

struct ForeignFrame {
  std::int64_t step = 0;
  double time = 0.0;
  Eigen::Matrix3d edge_rows = Eigen::Matrix3d::Identity();  ///< rows = box vectors (= hᵀ)
  std::vector<Eigen::Vector3d> position;                    ///< Cartesian, in storage order
  std::vector<std::int64_t> id;                             ///< empty: no id dataset (ids 1..N)
  std::vector<Eigen::Vector3i> image;                       ///< empty: no image dataset
};

/// Writes /particles/<group>/{position,box/edges,id,image}/{value,step,time} for `frames` (all the same N,
/// all with or all without ids and images). Throws std::runtime_error if HDF5 fails.
inline void write_foreign_h5md(const std::filesystem::path& path, const std::vector<ForeignFrame>& frames,
                               const std::string& group = "trajectory") {
  const auto nf = static_cast<hsize_t>(frames.size());
  const auto n = static_cast<hsize_t>(frames.at(0).position.size());
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(path.string() + ": cannot create");
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  bool ok = true;
  auto write = [&](const std::string& name, hid_t type, const std::vector<hsize_t>& d, const void* buf) {
    const hid_t sp = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
    const hid_t ds = H5Dcreate2(f, name.c_str(), type, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && ds >= 0 && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0;
    H5Dclose(ds);
    H5Sclose(sp);
  };
  const std::string g = "/particles/" + group;
  std::vector<double> pos, edges, time;
  std::vector<long long> step, id;
  std::vector<int> image;
  for (const ForeignFrame& fr : frames) {
    step.push_back(fr.step);
    time.push_back(fr.time);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) edges.push_back(fr.edge_rows(r, c));
    for (const auto& x : fr.position) pos.insert(pos.end(), {x.x(), x.y(), x.z()});
    for (auto i : fr.id) id.push_back(i);
    for (const auto& m : fr.image) image.insert(image.end(), {m.x(), m.y(), m.z()});
  }
  auto steps_and_times = [&](const std::string& dir) {
    write(dir + "/step", H5T_NATIVE_LLONG, {nf}, step.data());
    write(dir + "/time", H5T_NATIVE_DOUBLE, {nf}, time.data());
  };
  write(g + "/position/value", H5T_NATIVE_DOUBLE, {nf, n, 3}, pos.data());
  steps_and_times(g + "/position");
  write(g + "/box/edges/value", H5T_NATIVE_DOUBLE, {nf, 3, 3}, edges.data());
  steps_and_times(g + "/box/edges");
  if (!id.empty()) {
    write(g + "/id/value", H5T_NATIVE_LLONG, {nf, n}, id.data());
    steps_and_times(g + "/id");
  }
  if (!image.empty()) {
    write(g + "/image/value", H5T_NATIVE_INT, {nf, n, 3}, image.data());
    steps_and_times(g + "/image");
  }
  H5Pclose(lcpl);
  ok = H5Fclose(f) >= 0 && ok;
  if (!ok) throw std::runtime_error(path.string() + ": writing the foreign H5MD file failed");
}

}  // namespace creepkit::test
