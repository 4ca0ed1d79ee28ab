#pragma once
// LAMMPS data files (the text format of LAMMPS' read_data and write_data) of grains with orientations,
// read into a creepkit state (docs/lammps.md, "From LAMMPS to creepkit").
//
// What is read:
//  * the header: "N atoms", "xlo xhi", "ylo yhi", "zlo zhi" and "xy xz yz" (absent = 0); other header lines
//    (atom types, bonds, ellipsoids, …) are passed over. The box is the triangular cell
//      h_L = [a1 a2 a3],  a1 = (xhi − xlo, 0, 0),  a2 = (xy, yhi − ylo, 0),  a3 = (xz, yz, zhi − zlo),
//    with origin (xlo, ylo, zlo) (core::Cell::from_lammps).
//  * the Atoms section, its columns fixed by the atom style: the comment of its header line
//    ("Atoms # sphere", as write_data and creepkit-export write it) or LammpsDataOptions::atom_style:
//      sphere     id type diameter density x y z
//      ellipsoid  id type ellipsoidflag density x y z
//      atomic     id type x y z
//      hybrid S…  id type x y z, then the columns of each sub-style S (sphere: diameter density; ellipsoid:
//                 ellipsoidflag density), a column already named dropped (LAMMPS 2022-01 lists each
//                 name once). `write_data` writes "Atoms # hybrid" without the sub-styles, so a hybrid
//                 file needs atom_style = "hybrid sphere ellipsoid" (or whatever its deck said).
//    each row optionally followed by the three image flags ix iy iz (all rows alike);
//  * the orientations, unit quaternions w x y z (body → lab), from one section keyed by atom id:
//      "Quaternions" (creepkit-export; `read_data F fix q NULL Quaternions`), or the section of a
//      `fix property/atom d2_quat 4` as LAMMPS' write_data writes it (LAMMPS 2022-01: header
//      "<fix-ID> # d_quat", rows id w x y z, the values printed with %g, i.e. 6 significant digits), or
//      the "Ellipsoids" section of atom_style ellipsoid (id shapex shapey shapez quatw quati quatj quatk).
//      LammpsDataOptions::orientation_section names one; empty = the first of these found ("# d2_quat" is
//      taken as well as "# d_quat"). Every atom needs one; each must be finite with |‖q‖ − 1| ≤ 1e−5 (6
//      digits per component leave up to 1e−6) and is normalised.
// Other sections (Velocities, Masses, Pair Coeffs, …) are passed over. Lines are split at '#' (a comment).
//
// Errors: std::runtime_error with one line "<file>: <section or line N>: <problem>" — a missing or
// non-positive box length, a missing Atoms or orientation section, a row with the wrong number of
// columns or a token that is not a finite number, fewer or more rows than the header's atom count (a
// truncated file), a duplicate or unknown atom id, a quaternion that is not unit.
#include "creepkit/core/state.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace creepkit::io {

struct LammpsDataOptions {
  /// The atom style of the Atoms section ("sphere", "ellipsoid", "atomic", "hybrid sphere ellipsoid", …);
  /// empty = the comment of the Atoms header line (required for hybrid: see above).
  std::string atom_style;
  /// The section holding the orientations ("Quaternions", a fix ID, "Ellipsoids"); empty = auto.
  std::string orientation_section;
};

/// One LAMMPS data file, as the file has it (the LAMMPS frame; atoms sorted by ascending id).
struct LammpsData {
  std::string title;                           ///< the first line
  core::Cell box;                              ///< h_L, triangular gauge [length unit of the file]
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< (xlo, ylo, zlo)
  std::string atom_style;                      ///< the style the Atoms columns were read with
  std::string orientation_section;             ///< the section the quaternions came from
  std::vector<std::int64_t> id;                ///< LAMMPS atom ids, ascending
  std::vector<Eigen::Vector3d> position;       ///< x y z as in the file
  std::vector<Eigen::Vector3i> image;          ///< ix iy iz; all 0 when the file has none
  bool has_image = false;                      ///< the Atoms rows carried image flags
  std::vector<double> diameter;                ///< the sphere diameter column; empty for other styles
  std::vector<Eigen::Quaterniond> orientation; ///< unit quaternions, body → lab, LAMMPS frame
};

/// Reads a LAMMPS data file. Throws std::runtime_error as described above.
LammpsData read_lammps_data(const std::filesystem::path& path, const LammpsDataOptions& options = {});

/// A LAMMPS configuration in creepkit's gauge (state_from_lammps_data).
struct LammpsImport {
  core::State state;
  Eigen::Matrix3d rotation;  ///< R, with h_sym = R h_L (det R = +1)
};

/// The state of a LAMMPS data file in creepkit's symmetric gauge (docs/model.md §1.4):
///   h_sym = sqrtm(h_Lᵀ h_L) = R h_L,  R = h_sym h_L⁻¹ a proper rotation,
///   s_i^u = h_L⁻¹ (x_i − origin) + image_i  (the lattice coordinates are the same in both gauges),
///   q_i = q(R) ⊗ q_i^L  (the orientations rotate with the frame),
/// grain i = the i-th atom by ascending LAMMPS id; lengths times `length_scale` [d_p per file unit].
/// So the state's positions are R (x_i − origin) + h_sym image_i (lengths scaled), and the LAMMPS frame's vectors map to
/// creepkit's as v = R v_L. Throws std::invalid_argument for a state that does not validate.
LammpsImport state_from_lammps_data(const LammpsData& data, double length_scale = 1.0);

}  // namespace creepkit::io
