#pragma once
// creepkit-study: when a step can be skipped, resumed or must run (docs/study.md, "Resuming").
//
// A step is up to date when
//   * its stamp (OUTDIR/state/STEP.json, written after the step succeeded) records the same command,
//   * every output exists, trajectories (H5MD) with their `complete` flag = 1 (docs/file-format.md),
//   * and no output is older than any input (file modification times).
// A creep step whose trajectory exists but is incomplete, whose checkpoint exists, and whose start stamp
// (STEP.started.json) records the same command is resumed (creepkit-creep --resume). A jam step writes its
// packing only at the end, so there the checkpoint and the start stamp suffice (creepkit-jam --resume).
// Anything else runs from scratch. Header-only so the unit tests (tests/apps) can use it.
#include "creepkit/io/trajectory_reader.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace creepkit::study {

enum class StepAction { kSkip, kRun, kResume };

inline const char* to_string(StepAction a) {
  return a == StepAction::kSkip ? "skip" : a == StepAction::kResume ? "resume" : "run";
}

struct StepFiles {
  std::vector<std::filesystem::path> inputs;
  std::vector<std::filesystem::path> outputs;
  std::vector<std::filesystem::path> trajectories;  ///< outputs that are H5MD trajectories (complete flag)
  std::filesystem::path stamp;                      ///< OUTDIR/state/STEP.json
  std::filesystem::path checkpoint;                 ///< creep and jam steps: resumable if it exists
  std::string command;                              ///< the full command line, compared with the stamp
  /// jam steps: the output appears only when the step finishes, so a checkpoint alone (with the start
  /// stamp of the same command and unchanged inputs) makes the step resumable
  bool resumable_without_output = false;
};

inline std::filesystem::path started_stamp(const std::filesystem::path& stamp) {
  std::filesystem::path p = stamp;
  p.replace_extension(".started.json");
  return p;
}

/// The stamp's JSON, or nullopt if it is missing or unreadable.
inline std::optional<nlohmann::json> read_stamp(const std::filesystem::path& stamp) {
  std::ifstream in(stamp);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

inline bool stamp_matches(const std::filesystem::path& stamp, const std::string& command) {
  const std::optional<nlohmann::json> j = read_stamp(stamp);
  return j && j->contains("command") && (*j)["command"] == command;
}

/// True if the H5MD file opens and its `complete` attribute is 1.
inline bool trajectory_complete(const std::filesystem::path& p) {
  try {
    const std::optional<bool> c = io::open_trajectory(p, io::TrajectoryFormat::kH5md)->complete();
    return c.value_or(false);
  } catch (const std::exception&) {
    return false;
  }
}

/// The skip rule (see the file comment). Missing inputs never make a step up to date.
inline StepAction decide_step(const StepFiles& f) {
  namespace fs = std::filesystem;
  std::error_code ec;
  bool outputs_ok = stamp_matches(f.stamp, f.command);
  fs::file_time_type oldest_output = fs::file_time_type::max();
  for (const auto& o : f.outputs) {
    if (!outputs_ok) break;
    const fs::file_time_type t = fs::last_write_time(o, ec);
    if (ec) outputs_ok = false;
    else oldest_output = std::min(oldest_output, t);
  }
  for (const auto& t : f.trajectories)
    if (outputs_ok && !trajectory_complete(t)) outputs_ok = false;
  for (const auto& i : f.inputs) {
    if (!outputs_ok) break;
    const fs::file_time_type t = fs::last_write_time(i, ec);
    if (ec || t > oldest_output) outputs_ok = false;
  }
  if (outputs_ok) return StepAction::kSkip;
  if (f.checkpoint.empty() || !fs::exists(f.checkpoint) || !stamp_matches(started_stamp(f.stamp), f.command))
    return StepAction::kRun;
  const fs::file_time_type started = fs::last_write_time(started_stamp(f.stamp), ec);
  for (const auto& i : f.inputs)
    if (ec || fs::last_write_time(i, ec) > started || ec) return StepAction::kRun;  // an input changed meanwhile
  if (f.resumable_without_output) return StepAction::kResume;
  for (const auto& t : f.trajectories)
    if (fs::exists(t) && !trajectory_complete(t)) return StepAction::kResume;
  return StepAction::kRun;
}

}  // namespace creepkit::study
