#include "creepkit/io/creep_parameters.hpp"

#include <stdexcept>

namespace creepkit::io {
namespace {

const char* kBlock = "/parameters/creep";

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw std::runtime_error(std::string(kBlock) + "/" + key + ": " + what);
}

double number(const nlohmann::json& j, const std::string& key, std::optional<double> fallback = std::nullopt) {
  if (!j.contains(key)) {
    if (fallback) return *fallback;
    bad(key, "missing");
  }
  if (!j[key].is_number()) bad(key, "not a number");
  return j[key].get<double>();
}

}  // namespace

std::string dissipation_mode_name(core::DissipationMode mode) {
  return mode == core::DissipationMode::kLatticeDrag ? "A" : "B";
}

nlohmann::json creep_run_options(const CreepParameters& p) {
  const core::CreepProtocol& c = p.protocol;
  return {{"packing", p.packing},
          {"sigma_ext", c.sigma_ext},
          {"duration", c.duration},
          {"mode", dissipation_mode_name(c.mode)},
          {"dt", c.dt},
          {"D_g", c.D_g},
          {"D_r", c.D_r},
          {"D_c", c.D_c},
          {"frames_log_from", c.frames_log_from},
          {"frames_per_decade", c.frames_per_decade},
          {"frames_every", c.frames_every},
          {"frames_every_until", c.frames_every_until},
          {"frames_at", c.frames_at},
          {"observables_every", c.observables_every},
          {"skin", c.skin},
          {"integrator", c.integrator},
          {"fixed_cell", c.fixed_cell},
          {"step_strain_xx", c.step_strain_xx}};
}

nlohmann::json to_json(const CreepParameters& p) {
  nlohmann::json j = creep_run_options(p);
  j["pressure"] = p.protocol.pressure;
  j["t_0"] = p.protocol.mode == core::DissipationMode::kCartesianDrag ? "D_g/(Y d_p)" : "D_g/(Y d_p^3)";
  if (p.sigma_int_before_step) j["sigma_int_before_step"] = *p.sigma_int_before_step;
  return j;
}

CreepParameters creep_parameters_from_json(const nlohmann::json& all) {
  if (!all.is_object() || !all.contains("creep") || !all["creep"].is_object())
    throw std::runtime_error(std::string(kBlock) + ": missing (not a creepkit-creep trajectory?)");
  const nlohmann::json& j = all["creep"];
  CreepParameters p;
  core::CreepProtocol& c = p.protocol;
  if (j.contains("packing") && j["packing"].is_string()) p.packing = j["packing"].get<std::string>();
  c.sigma_ext = number(j, "sigma_ext");
  std::optional<double> packing_pressure;
  if (all.contains("pressure") && all["pressure"].is_number()) packing_pressure = all["pressure"].get<double>();
  c.pressure = number(j, "pressure", packing_pressure);
  c.duration = number(j, "duration");
  if (!j.contains("mode") || !j["mode"].is_string()) bad("mode", "missing or not a string");
  try {
    c.mode = core::parse_dissipation_mode(j["mode"].get<std::string>());
  } catch (const std::invalid_argument& e) {
    bad("mode", e.what());
  }
  c.dt = number(j, "dt");
  c.D_g = number(j, "D_g");
  c.D_r = number(j, "D_r");
  c.D_c = number(j, "D_c");
  c.frames_log_from = number(j, "frames_log_from");
  c.frames_per_decade = static_cast<int>(number(j, "frames_per_decade"));
  c.frames_every = number(j, "frames_every");
  c.frames_every_until = number(j, "frames_every_until", 0.0);
  if (j.contains("frames_at")) {
    if (!j["frames_at"].is_array()) bad("frames_at", "not an array");
    for (const auto& t : j["frames_at"]) {
      if (!t.is_number()) bad("frames_at", "an entry is not a number");
      c.frames_at.push_back(t.get<double>());
    }
  }
  c.observables_every = number(j, "observables_every", 0.0);
  c.skin = number(j, "skin");
  c.integrator = j.contains("integrator") && j["integrator"].is_string() ? j["integrator"].get<std::string>() : "heun";
  if (j.contains("fixed_cell") && !j["fixed_cell"].is_boolean()) bad("fixed_cell", "not a boolean");
  c.fixed_cell = j.contains("fixed_cell") && j["fixed_cell"].get<bool>();
  c.step_strain_xx = number(j, "step_strain_xx", 0.0);
  if (j.contains("sigma_int_before_step")) {
    const auto& s = j["sigma_int_before_step"];
    if (!s.is_array() || s.size() != 6) bad("sigma_int_before_step", "not 6 numbers");
    std::array<double, 6> v{};
    for (std::size_t k = 0; k < 6; ++k) {
      if (!s[k].is_number()) bad("sigma_int_before_step", "not 6 numbers");
      v[k] = s[k].get<double>();
    }
    p.sigma_int_before_step = v;
  }
  return p;
}

}  // namespace creepkit::io
