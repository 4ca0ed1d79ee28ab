#pragma once
// Packing files: a jammed (or any) configuration as a one-frame creepkit H5MD trajectory
// (docs/file-format.md) with its contacts and everything needed to continue from it under /parameters:
//   pressure [Y], modulus Y [Y], normalising_volume V_p [d_p³], d_p, shape {name, vertices, faces,
//   volume}, seed, skin, and free-form blocks (e.g. the jamming summary).
// Readers other than creepkit see an ordinary H5MD file (positions, box, orientations, ids).
#include "creepkit/core/contact/evaluate.hpp"
#include "creepkit/core/state.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace creepkit::io {

/// What a packing file holds.
struct Packing {
  core::State state;
  core::ContactModel model;
  double pressure = 0.0;           ///< jamming pressure P [Y]
  nlohmann::json parameters;       ///< the whole /parameters block as read
};

/// The /parameters JSON block describing a contact model and pressure (shape with its body-frame vertices
/// and faces, modulus, V_p, d_p = 2 × in-radius, pressure). `extra` members are merged in.
nlohmann::json model_parameters(const core::ContactModel& model, double pressure,
                                const nlohmann::json& extra = nlohmann::json::object());

/// Writes `state` (one frame, kind start, ids 0..N−1, orientations, image counters) with the contacts
/// of `evaluation` (which must be an evaluation of this state with collect_contacts) to `path` under a
/// temporary name, renamed when complete. Throws std::runtime_error naming the file on failure.
void write_packing(const std::filesystem::path& path, const core::State& state, const core::Evaluation& evaluation,
                   const nlohmann::json& parameters, const std::string& command_line = "");

/// Reads frame `frame` (default the last) of a creepkit H5MD file and its model. Throws std::runtime_error
/// naming the file and the missing or bad field (a file without /parameters, an unknown shape, a shape
/// whose stored vertices do not match the preset, a non-positive pressure or modulus).
Packing read_packing(const std::filesystem::path& path, std::int64_t frame = -1);

}  // namespace creepkit::io
