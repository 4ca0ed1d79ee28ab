// compare_imported: a packing imported by creepkit-import from a file that LAMMPS wrote (write_data or
// write_dump, directly or after read_restart) against the packing it came from: the cell (relative to
// ‖h‖), the unwrapped positions (relative to the packing's largest length, support/packing_difference.hpp)
// and the orientations (quaternion components, up to sign), each at TOLERANCE, the orientations at
// Q_TOLERANCE if given; and the same contact model. Exit status 0 when every check holds.
//
//   compare_imported ORIGINAL.h5 IMPORTED.h5 TOLERANCE [Q_TOLERANCE]
#include "creepkit/io/packing_file.hpp"
#include "support/packing_difference.hpp"

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: %s ORIGINAL.h5 IMPORTED.h5 TOLERANCE [Q_TOLERANCE]\n", argv[0]);
    return 2;
  }
  try {
    const creepkit::io::Packing a = creepkit::io::read_packing(argv[1]), b = creepkit::io::read_packing(argv[2]);
    const double tol = std::stod(argv[3]), q_tol = argc == 5 ? std::stod(argv[4]) : tol;
    const creepkit::test::PackingDifference d = creepkit::test::packing_difference(a.state, b.state);
    const bool same_model = a.model.shapes.front().name() == b.model.shapes.front().name() &&
                            a.model.law.modulus == b.model.law.modulus &&
                            a.model.law.normalising_volume == b.model.law.normalising_volume;
    std::printf("cell %.3g  positions %.3g (%.3g d_p)  orientations %.3g  model %s  (tolerances %.3g, %.3g)\n",
                d.cell, d.position, d.position_abs, d.orientation, same_model ? "same" : "DIFFERENT", tol, q_tol);
    const bool ok = d.cell < tol && d.position < tol && d.orientation < q_tol && same_model &&
                    b.state.cell.is_symmetric_gauge(1e-15);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_imported: %s\n", e.what());
    return 1;
  }
}
