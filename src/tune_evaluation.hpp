// The tuner's evaluation parts that its optimizer driver (tune.cpp) reuses, internal: the clock
// of an evaluation's seconds and of max_time, and the score of an evaluation at a normalization
// of the objective (tune_evaluation.cpp).
#pragma once

#include <chrono>

#include "tune.hpp"

namespace rovsmc::detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The score of an evaluation (its aggregates computed), for a normalization of the objective.
double score_of(const Tuning& t, const Evaluation& e, double normalization);

}  // namespace rovsmc::detail
