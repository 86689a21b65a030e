// The simulation loops compiled for 1 to 4 thrusters: every law form, allocation and
// sensor of run_compiled, a translation unit of its own (simulation_loop.hpp says why).
#include "simulation_loop.hpp"

namespace rovsmc::detail {
ROVSMC_BODIES_OF_BUCKET(, 4)
}  // namespace rovsmc::detail
