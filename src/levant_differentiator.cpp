#include "rovsmc/levant_differentiator.hpp"

#include <stdexcept>

#include "estimator_fields.hpp"

namespace rovsmc {

std::optional<ParameterProblem> levant_problem(const LevantParameters& parameters) {
  return detail::parameter_problem(parameters);
}

LevantDifferentiator::LevantDifferentiator(const LevantParameters& parameters)
    : parameters_(parameters) {
  if (const auto problem = levant_problem(parameters)) {
    throw std::invalid_argument("LevantParameters." + problem->text());
  }
  root_gain_ = parameters.lambda1 * parameters.lipschitz.cwiseSqrt();
  sign_gain_ = parameters.lambda0 * parameters.lipschitz;
}

}  // namespace rovsmc
