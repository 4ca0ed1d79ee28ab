#pragma once
// The one-line notice creepkit-jam and creepkit-creep print on stderr the first time the neighbour list
// uses a smaller skin than the one asked for, because the cell is too small for it (fitted_skin,
// verlet_list.hpp): "APP: skin reduced from 0.3 to 0.12 d_p: the cell's w_min/2 = 2.03 d_p leaves
// 0.24 d_p above the contact range r_c = 1.73 d_p (results do not depend on the skin)". Printed once per
// process, also with --quiet (it reports a changed setting, not progress).
#include "creepkit/core/dynamics/backend.hpp"

#include <string>

namespace creepkit::app {

class SkinNotice final : public core::Observer {
 public:
  /// requested: the skin asked for [d_p]; interaction_range: r_c [d_p].
  SkinNotice(std::string app, double requested, double interaction_range);
  core::Action on_progress(const core::Progress& p) override;
  bool printed() const { return printed_; }

 private:
  std::string app_;
  double requested_, r_c_;
  bool printed_ = false;
};

}  // namespace creepkit::app
