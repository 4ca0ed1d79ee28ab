#include "creepkit/lammps/stage_scheme.hpp"

#include "creepkit/core/dynamics/integrator_factory.hpp"
#include "creepkit/core/dynamics/rkc.hpp"

#include <memory>
#include <stdexcept>

namespace creepkit::lammps {

StageScheme StageScheme::make(const std::string& name) {
  const std::unique_ptr<core::Integrator> integrator = core::make_integrator(name);  // validates the name
  StageScheme k;
  k.name = integrator->name();
  if (const auto* rkc = dynamic_cast<const core::RkcIntegrator*>(integrator.get())) {
    const core::RkcCoefficients& r = rkc->coefficients();
    k.stages = r.stages;
    k.mu = r.mu;
    k.nu = r.nu;
    k.mu_tilde = r.mu_tilde;
    k.gamma_tilde = r.gamma_tilde;
    k.c = r.c;
    k.c[static_cast<std::size_t>(k.stages)] = 1.0;
    return k;
  }
  if (k.name != "heun")
    throw std::invalid_argument("fix creepkit/overdamped: integrator '" + k.name + "' has no stage form here");
  // Heun: the predictor is a full Euler step, the corrector the trapezoidal mean.
  k.stages = 2;
  k.mu = {0.0, 0.0, 0.0};
  k.nu = {0.0, 0.0, 0.0};
  k.mu_tilde = {0.0, 1.0, 0.5};
  k.gamma_tilde = {0.0, 0.0, 0.5};
  k.c = {0.0, 1.0, 1.0};
  return k;
}

}  // namespace creepkit::lammps
