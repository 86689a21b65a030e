// Why a parameter struct built in C++ is invalid: the field, what is wrong with its value and
// what is allowed. The estimators' *_problem() functions return it (levant_differentiator.hpp,
// kalman_estimator.hpp); their ranges are the scenario schema's (src/scenario_fields.hpp).
#pragma once

#include <string>

namespace rovsmc {

struct ParameterProblem {
  std::string field;    ///< "lipschitz[2]", "period"
  std::string problem;  ///< "-1 is out of range", "nan is not a finite number"
  std::string allowed;  ///< "lipschitz > 0"
  /// "field: problem; allowed: allowed", the form of the library's other messages.
  std::string text() const { return field + ": " + problem + "; allowed: " + allowed; }
};

}  // namespace rovsmc
