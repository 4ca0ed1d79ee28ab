#pragma once
// Contact models shared by the evaluation tests.
#include "creepkit/core/contact/evaluate.hpp"

namespace creepkit::test {

/// Regular octahedra of in-sphere diameter d_p = 1 and modulus Y = 1 (ContactModel::octahedra()), built once.
inline const core::ContactModel& octahedra() {
  static const core::ContactModel m = core::ContactModel::octahedra();
  return m;
}

}  // namespace creepkit::test
