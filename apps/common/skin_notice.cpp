#include "skin_notice.hpp"

#include <cstdio>
#include <utility>

namespace creepkit::app {

SkinNotice::SkinNotice(std::string app, double requested, double interaction_range)
    : app_(std::move(app)), requested_(requested), r_c_(interaction_range) {}

core::Action SkinNotice::on_progress(const core::Progress& p) {
  if (!printed_ && p.skin.skin < requested_) {
    printed_ = true;
    std::fprintf(stderr,
                 "%s: skin reduced from %.4g to %.4g d_p: the cell's w_min/2 = %.4g d_p leaves %.4g d_p above the contact "
                 "range r_c = %.4g d_p (results do not depend on the skin)\n",
                 app_.c_str(), requested_, p.skin.skin, p.skin.half_width, p.skin.half_width - r_c_, r_c_);
  }
  return core::Action::kContinue;
}

}  // namespace creepkit::app
