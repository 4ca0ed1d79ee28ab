#pragma once
// LAMMPS pair style `creepkit/overlap`: creepkit's exact overlap-volume contact law for convex polyhedra
// (docs/model.md §2–§3), evaluated by libcore's pair kernel (pair_kernel.hpp; octahedron_kernel.hpp when
// both grains are octahedra) for every pair of LAMMPS' half neighbour list.
//
//   pair_style creepkit/overlap [modulus Y] [volume V_p]      defaults Y = 1, V_p = √3/2 (ContactLaw)
//   pair_coeff I I SHAPE D_P    (or * *)  shape octahedron | cube | tetrahedron of in-sphere diameter D_P
//
// Per pair (i, j), with d_ij = x_j − x_i taken from LAMMPS' coordinates as they are (a ghost's position is
// already its periodic image; no minimum image here) and the orientations q_i, q_j (body → lab, w x y z)
// of the per-atom array d2_quat (fix property/atom d2_quat 4 ghost yes):
//   U_ij = Y V_ij² / (2 V_p)                        → eng_vdwl, eatom (½ to each atom)
//   F_{i←j} = −p_c S_i, F_{j←i} = −F_{i←j}           → f
//   M_{i←j} = −p_c T_i, M_{j←i} = −p_c T_j (about each centre) → torque (atom_style sphere or another
//                                                       style with a torque array; its reverse
//                                                       communication carries the ghosts' torques)
//   W_ij = sym(F_{i←j} ⊗ (x_i − x_j))               → virial, vatom (v_tally_tensor)
// so that LAMMPS' virial pressure tensor (compute pressure ... virial) is creepkit's σ_int =
// sym(σ_c), compressive-positive [Y] (docs/model.md §3.1), in LAMMPS' frame. The symmetric part is taken
// because the moments make F ⊗ d non-symmetric away from equilibrium and LAMMPS stores six components.
// Units: LAMMPS `units lj` with length d_p and energy Y d_p³ (forces Y d_p², torques Y d_p³, pressure Y).
//
// Cut-off: R_I + R_J (the circumspheres) for types I, J. newton_pair on and off are both supported (half
// list; with off, a pair with a ghost is computed by both owners and each keeps its own atom's part).
// The quaternions are forward-communicated at every compute (comm_forward = 4), so ghost orientations are
// current between reneighbourings. single() gives, for compute pair/local, the central projection
// fforce = F_{i←j}·(x_i − x_j)/r² and, in svector (p1…p10), F_{i←j} (3), M_{i←j} (3), M_{j←i} (3), V_ij.
// A kernel error bit (pair_kernel.hpp) stops the run with the atoms' IDs and the flags; a d2_quat that is
// not a unit quaternion to 1e−6 stops it too.
// Determinism: each pair's result is the kernel's, bit for bit, for the d_ij LAMMPS holds; the per-atom
// sums run in LAMMPS' neighbour-list order, which depends on the rank count and the binning, so totals
// agree across decompositions to round-off, not bitwise (docs/lammps.md, "Tests", has the measured sizes).
#include "creepkit/lammps/lammps_headers.hpp"

#include "creepkit/core/contact/octahedron_kernel.hpp"
#include "creepkit/core/contact/pair_kernel.hpp"
#include "creepkit/core/shapes/convex_polyhedron.hpp"
#include "creepkit/core/shapes/grain_geometry.hpp"

#include <optional>
#include <vector>

namespace creepkit::lammps {

class PairCreepkitOverlap : public LAMMPS_NS::Pair {
 public:
  explicit PairCreepkitOverlap(LAMMPS_NS::LAMMPS* lmp);
  ~PairCreepkitOverlap() override;

  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int itype, int jtype) override;
  double single(int i, int j, int itype, int jtype, double rsq, double factor_coul, double factor_lj,
                double& fforce) override;
  int pack_forward_comm(int n, int* list, double* buf, int pbc_flag, int* pbc) override;
  void unpack_forward_comm(int n, int first, double* buf) override;

  /// The LAMMPS creator function registered as "creepkit/overlap" in force->pair_map.
  static LAMMPS_NS::Pair* create(LAMMPS_NS::LAMMPS* lmp);

 private:
  void allocate();
  [[noreturn]] void fail(const std::string& message);      ///< error->all: every rank reaches it
  [[noreturn]] void fail_one(const std::string& message);  ///< error->one: a condition of one rank's atoms
  double** quaternions();  ///< atom->darray of d2_quat, checked in init_style
  /// Fills the per-atom kernel data of atoms [0, n) (local and ghost) from their types and quaternions.
  void prepare_grains(int n);
  /// The kernel data of atom i (its type's shape at its quaternion, which must be a unit one to 1e−6).
  void prepare_grain(int i);
  /// Kernel result for atoms i, j (LAMMPS indices, ghosts included) after prepare_grains.
  core::PairResult evaluate(int i, int j) const;
  void tally_energy(int i, int j, int nlocal, int newton, double energy);
  /// Stops the run on a kernel error bit, naming both atoms' IDs and the flags.
  void check_pair(int i, int j, const core::PairResult& r);

  core::ContactLaw law_;
  std::vector<std::optional<core::ConvexPolyhedron>> shape_of_type_;  ///< index 1..ntypes
  int quat_index_ = -1;
  bool all_octahedra_ = false;
  std::vector<core::OctahedronPose> poses_;      ///< per atom, when every type is an octahedron
  std::vector<core::GrainGeometry> geometries_;  ///< per atom, otherwise
};

}  // namespace creepkit::lammps
