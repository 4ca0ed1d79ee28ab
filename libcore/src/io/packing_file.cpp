#include "creepkit/io/packing_file.hpp"

#include "creepkit/core/excerpt.hpp"
#include "creepkit/io/atomic_file.hpp"
#include "creepkit/io/h5md_writer.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <cmath>
#include <stdexcept>

namespace creepkit::io {

nlohmann::json model_parameters(const core::ContactModel& model, double pressure, const nlohmann::json& extra) {
  if (model.shapes.size() != 1)
    throw std::invalid_argument("model_parameters: packing files hold one species, the model has " +
                                std::to_string(model.shapes.size()));
  const core::ConvexPolyhedron& s = model.shapes.front();
  nlohmann::json verts = nlohmann::json::array();
  for (const auto& v : s.vertices()) verts.push_back({v.x(), v.y(), v.z()});
  nlohmann::json p = {{"pressure", pressure},
                      {"modulus", model.law.modulus},
                      {"normalising_volume", model.law.normalising_volume},
                      {"d_p", 2.0 * s.inradius()},
                      {"shape", {{"name", s.name()}, {"vertices", verts}, {"faces", s.faces()}, {"volume", s.volume()}}}};
  for (auto it = extra.begin(); it != extra.end(); ++it) p[it.key()] = it.value();
  return p;
}

void write_packing(const std::filesystem::path& path, const core::State& state, const core::Evaluation& ev,
                   const nlohmann::json& parameters, const std::string& command_line) {
  core::Frame frame = core::frame_from_state(state);
  frame.kind = core::kFrameStart;
  std::vector<core::Contact> contacts;
  contacts.reserve(ev.contacts.size());
  for (const auto& c : ev.contacts) {
    core::Contact k;
    k.i = c.i;  // ids are the indices 0..N−1, so i < j is id_i < id_j
    k.j = c.j;
    k.volume = c.volume;
    k.force = c.force;
    contacts.push_back(k);
  }
  frame.contacts = std::move(contacts);
  H5mdLayout layout;
  layout.n_grains = static_cast<std::int64_t>(state.size());
  layout.orientation = true;
  layout.image = true;
  layout.contacts = true;
  AtomicFile tmp(path);
  H5mdWriterOptions wo;
  wo.command_line = command_line;
  wo.crash_safe = false;  // written whole under a temporary name, renamed when complete: deflate everything
  H5mdWriter w = H5mdWriter::create(tmp.temp_path(), layout, parameters, wo);
  w.append(frame);
  w.close();
  tmp.commit();
}

Packing read_packing(const std::filesystem::path& path, std::int64_t frame) {
  auto reader = open_trajectory(path, TrajectoryFormat::kH5md);
  const auto params = reader->parameters();
  const std::string where = path.string() + ": /parameters";
  if (!params) throw std::runtime_error(where + ": missing (not a creepkit packing; shape, modulus and pressure unknown)");
  auto number = [&](const char* key) {
    if (!params->contains(key) || !(*params)[key].is_number())
      throw std::runtime_error(where + "/" + key + ": missing or not a number");
    const double v = (*params)[key].get<double>();
    if (!(v > 0.0) || !std::isfinite(v)) throw std::runtime_error(where + "/" + key + " = " + std::to_string(v) + " must be > 0");
    return v;
  };
  Packing p;
  p.parameters = *params;
  p.pressure = number("pressure");
  const double Y = number("modulus");
  const double Vp = number("normalising_volume");
  const double dp = params->contains("d_p") ? number("d_p") : 1.0;
  if (!params->contains("shape") || !(*params)["shape"].contains("name"))
    throw std::runtime_error(where + "/shape/name: missing");
  if (!(*params)["shape"]["name"].is_string()) throw std::runtime_error(where + "/shape/name: not a string");
  const std::string name = (*params)["shape"]["name"].get<std::string>();
  core::ConvexPolyhedron shape = [&]() {
    try {
      return core::make_shape(name, dp);
    } catch (const std::exception& e) {
      throw std::runtime_error(where + "/shape/name = " + core::excerpt(name) + ": " + e.what());
    }
  }();
  if ((*params)["shape"].contains("vertices")) {
    const auto& v = (*params)["shape"]["vertices"];
    bool same = v.is_array() && v.size() == shape.vertices().size();
    for (std::size_t k = 0; same && k < v.size(); ++k) {
      if (!v[k].is_array() || v[k].size() != 3 || !v[k][0].is_number() || !v[k][1].is_number() || !v[k][2].is_number())
        throw std::runtime_error(where + "/shape/vertices: row " + std::to_string(k) + " is not 3 numbers [d_p]");
      for (int c = 0; c < 3; ++c)
        if (std::abs(v[k][c].get<double>() - shape.vertices()[k](c)) > 1e-12 * dp) same = false;
    }
    if (!same)
      throw std::runtime_error(where + "/shape/vertices: do not match the '" + core::excerpt(name) + "' preset with d_p = " +
                               std::to_string(dp) + " (general polyhedra from files are not supported yet)");
  }
  p.model.shapes = {shape};
  p.model.law.modulus = Y;
  p.model.law.normalising_volume = Vp;
  p.model.validate();
  const std::int64_t k = frame < 0 ? reader->n_frames() - 1 : frame;
  if (k < 0 || k >= reader->n_frames())
    throw std::runtime_error(path.string() + ": frame " + std::to_string(frame) + " does not exist (" +
                             std::to_string(reader->n_frames()) + " frames)");
  const core::Frame f = reader->read_frame(k);
  try {
    p.state = core::state_from_frame(f);
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": frame " + std::to_string(k) + ": " + e.what());
  }
  p.state.step = static_cast<std::uint64_t>(std::max<std::int64_t>(0, f.step));
  p.state.time = f.time;
  return p;
}

}  // namespace creepkit::io
