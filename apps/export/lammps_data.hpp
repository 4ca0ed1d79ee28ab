#pragma once
// creepkit-export --format lammps-data: one frame as a LAMMPS data file for `atom_style sphere` with the
// orientations in a `Quaternions` section, read by
//   fix q all property/atom d2_quat 4 ghost yes
//   read_data FILE fix q NULL Quaternions
// (docs/lammps.md). The frame is the file frame of frame_export.hpp: the triangular gauge h_tri = Qᵀ h
// (a1 ∥ x, a2 in the xy plane), origin 0, positions x_i = h_tri wrap(s_i) with image counters, orientations
// q(Qᵀ) ⊗ q_i. LAMMPS atom IDs are the grain ids + 1 (LAMMPS IDs start at 1). Columns of
// `Atoms # sphere`: id type diameter density x y z ix iy iz, with diameter = the in-sphere diameter d_p of
// the shape and density = V_shape / (π d_p³/6), so that LAMMPS' mass is the grain volume [d_p³] (the
// overlap-volume pair style uses neither). Every number is the shortest text that reads
// back exactly (core::format_shortest). One atom type.
//
// LAMMPS (2022-01) refuses a triclinic box whose tilt factors exceed half the box length (|xy|, |xz| > lx/2,
// |yz| > ly/2) unless `box tilt large`; such a cell is refused here with the values, never silently
// re-based.
#include "frame_export.hpp"

#include "creepkit/core/shapes/convex_polyhedron.hpp"

#include <string>

namespace creepkit::app::exporter {

/// Appends the LAMMPS data file of `f` to `out`; `title` goes into the first line (no newline in it).
/// Throws std::runtime_error if the frame has no orientations or the tilt exceeds LAMMPS' bound.
void append_lammps_data(std::string& out, const FileFrame& f, const core::ConvexPolyhedron& shape,
                        const std::string& title);

}  // namespace creepkit::app::exporter
