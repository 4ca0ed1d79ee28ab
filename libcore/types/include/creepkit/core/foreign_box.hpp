#pragma once
// Periodic boxes as other programs describe them, turned into a core::Cell in the triangular gauge
// (a1 ∥ x, a2 in the xy plane; cell.hpp). Lengths in the caller's units (d_p after any scaling).
//
// LAMMPS (docs.lammps.org, "Triclinic (non-orthogonal) simulation boxes"): a dump's ITEM: BOX BOUNDS lines
// give the BOUNDING box of a triclinic cell, xlo_bound xhi_bound xy / ylo_bound yhi_bound xz /
// zlo_bound zhi_bound yz, from which
//     xlo = xlo_bound − min(0, xy, xz, xy + xz),   xhi = xhi_bound − max(0, xy, xz, xy + xz),
//     ylo = ylo_bound − min(0, yz),                yhi = yhi_bound − max(0, yz),   zlo, zhi as given;
//     a1 = (xhi − xlo, 0, 0),  a2 = (xy, yhi − ylo, 0),  a3 = (xz, yz, zhi − zlo),  origin (xlo, ylo, zlo).
// An orthogonal box has zero tilts, and its bounds are the cell's.
//
// MDAnalysis and PDB CRYST1 dimensions [lx, ly, lz, α, β, γ] (angles in degrees, α = ∠(a2, a3),
// β = ∠(a1, a3), γ = ∠(a1, a2)), as MDAnalysis.lib.mdamath.triclinic_vectors builds them (right angles
// exact: cos 90° = 0, sin 90° = 1):
//     a1 = (lx, 0, 0),  a2 = (ly cos γ, ly sin γ, 0),
//     a3 = (lz cos β, lz (cos α − cos β cos γ)/sin γ, sqrt(lz² − a3x² − a3y²)).
#include "creepkit/core/cell.hpp"

#include <Eigen/Core>

namespace creepkit::core {

struct LammpsBox {
  Cell cell;               ///< h, columns a1, a2, a3, each times length_scale
  Eigen::Vector3d origin;  ///< (xlo, ylo, zlo) of the cell, NOT scaled (positions are shifted before scaling)
};

/// The cell of a LAMMPS dump's box lines: bounds.row(k) = (lo_bound, hi_bound) along x, y, z; tilts
/// (xy, xz, yz). Throws std::invalid_argument if an entry is not finite or an edge length is ≤ 0.
LammpsBox lammps_box_from_bounds(const Eigen::Matrix<double, 3, 2>& bounds, const Eigen::Vector3d& tilts,
                                 double length_scale = 1.0);

/// The cell of dimensions [lx, ly, lz, α, β, γ] (MDAnalysis's ts.dimensions, PDB CRYST1). Throws
/// std::invalid_argument unless every length is finite and > 0, every angle in (0°, 180°), and the angles
/// make a cell of positive volume (the message prints the dimensions).
Cell cell_from_dimensions(const Eigen::Matrix<double, 6, 1>& dimensions);

}  // namespace creepkit::core
