#pragma once
// Private to libcore and its tests: the per-grain representation evaluate_configuration (contact/evaluate.hpp)
// evaluates the pairs on.
#include "creepkit/core/contact/evaluate.hpp"

namespace creepkit::core::detail {

/// automatic: all-octahedron models on the compact OctahedronPose path, any other on the GrainGeometry
/// path. grain_geometry: every model on the GrainGeometry path, through evaluate_pair (whose octahedron pairs
/// still take the octahedron kernel, on the same rotation matrices: the results are bitwise those of the
/// compact path).
enum class GrainPath { automatic, grain_geometry };

/// evaluate_configuration (same contract) on the per-grain path `path`.
void evaluate_configuration_on_path(const State& state, const ContactModel& model, const VerletList& nl,
                                    Evaluation& out, EvaluationWorkspace& workspace, const EvaluationOptions& options,
                                    GrainPath path);

}  // namespace creepkit::core::detail
