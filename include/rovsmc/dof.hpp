// The four degrees of freedom of the body-fixed model (vehicle.hpp), by name: the order of every
// Vec4 of forces and velocities (u, v, w, r; X, Y, Z, N).
#pragma once

#include <array>

#include "rovsmc/names.hpp"

namespace rovsmc {

enum class Dof : unsigned char { surge, sway, heave, yaw };

inline constexpr std::array<Named<Dof>, 4> kDofNames{{
    {"surge", Dof::surge},
    {"sway", Dof::sway},
    {"heave", Dof::heave},
    {"yaw", Dof::yaw},
}};

constexpr const char* name(Dof dof) {
  return name_of(kDofNames, dof);
}
constexpr const auto& names_table(Dof) {
  return kDofNames;
}

}  // namespace rovsmc
