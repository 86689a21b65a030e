// The ocean current's keys (current.hpp, docs/model.md), internal (not installed): the
// `current` section of the scenario schema (scenario_fields.hpp, which includes this file at its
// end and reads its rules).
#pragma once

#include "scenario_fields.hpp"

namespace rovsmc::detail {

// The ocean current (current.hpp, docs/model.md); OceanCurrent checks these ranges too.
template <class A, either<GaussMarkovAxis> G>
void fields(A& a, G& g) {
  a.number({"time_constant", "s", kPositive, "T of dx/dt = -x/T + noise"}, g.time_constant);
  a.number({"std", "m/s", kNonNegative, "stationary standard deviation of x; 0: none"}, g.std);
  a.integer({"seed", "", kSeed, "of the axis's noise"}, g.seed);
  a.number({"limit", "m/s", kPositive, "|x| is clamped to this"}, g.limit);
}

template <class A, either<CurrentParameters> C>
void fields(A& a, C& c) {
  a.number({"speed", "m/s", kNonNegative, "horizontal speed of the constant part"}, c.speed);
  a.number({"direction", "rad", kAnyFinite, "where it flows to, from north towards east (NED)"},
           c.direction);
  a.number({"vertical", "m/s", kAnyFinite, "down component of the constant part"}, c.vertical);
  a.section("gauss_markov", [&](auto& g) {
    g.section("x", [&](auto& axis) { fields(axis, c.gauss_markov.x); });
    g.section("y", [&](auto& axis) { fields(axis, c.gauss_markov.y); });
    g.section("z", [&](auto& axis) { fields(axis, c.gauss_markov.z); });
    g.number({"sample_period", "s", kPositive, "knot spacing Delta of the exact discretization"},
             c.gauss_markov.sample_period);
  });
}

}  // namespace rovsmc::detail
