#pragma once
// Private: a JSON object stored as an HDF5 group tree (creepkit's /parameters layout) and read back.
//   object → group; string → scalar VL string dataset; integer → scalar int64 dataset; float → scalar
//   float64 dataset; bool → scalar uint8 dataset with attribute creepkit_type = "bool"; null → uint8 0 with
//   creepkit_type = "null"; rectangular arrays of numbers → N-d int64 (all integers) or float64 dataset;
//   arrays of strings → 1-d VL string dataset; any other array → VL string dataset holding its JSON text
//   with creepkit_type = "json".
#include <hdf5.h>

#include <nlohmann/json.hpp>

#include <string>

namespace creepkit::io::detail {

/// Writes the members of `obj` (a JSON object) below group `group`. Throws std::invalid_argument for a
/// key that is empty or contains '/', std::runtime_error on HDF5 failure.
void write_json_group(hid_t group, const nlohmann::json& obj);

/// Reads a group tree written by write_json_group (or any group of scalar/array datasets and scalar
/// attributes) into a JSON object. `file` and `where` are for error messages.
nlohmann::json read_json_group(hid_t group, const std::string& file, const std::string& where);

}  // namespace creepkit::io::detail
