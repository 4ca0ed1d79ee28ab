#pragma once
// What the trajectory and analyze parts share: a frame built from numpy arrays (creepkit.Frame(...), the
// frames of an MDAnalysis Universe) and the source of frames an analysis reads from.
#include "bindings.hpp"

#include "creepkit/core/frame.hpp"
#include "creepkit/io/trajectory_reader.hpp"

#include <memory>

namespace creepkit::python {

/// An opened trajectory file (creepkit.Trajectory).
struct Trajectory {
  std::unique_ptr<io::TrajectoryReader> reader;
};

}  // namespace creepkit::python
