#include "creepkit/analysis/macro_strain.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace creepkit::analysis {

void MacroStrainSeries::append(double t, const core::Cell& cell) {
  if (!std::isfinite(t)) throw std::invalid_argument("MacroStrainSeries::append: non-finite time");
  const core::CellStrain s = core::cell_strain(cell, ref_);
  time.push_back(t);
  E.push_back(s.E);
  eps_v.push_back(s.eps_v);
  gamma.push_back(s.gamma);
  eps_xx.push_back(s.eps_xx);
  eps_transverse.push_back(s.eps_transverse);
  volume_ratio.push_back(s.volume_ratio);
}

MacroStrainSeries macro_strain_series(const core::Cell& reference, std::span<const double> time,
                                      std::span<const core::Cell> cells) {
  if (time.size() != cells.size())
    throw std::invalid_argument("macro_strain_series: " + std::to_string(time.size()) + " times but " +
                                std::to_string(cells.size()) + " cells");
  MacroStrainSeries s(reference);
  for (std::size_t k = 0; k < cells.size(); ++k) s.append(time[k], cells[k]);
  return s;
}

}  // namespace creepkit::analysis
