// The simulation loops compiled for 9 to 12 thrusters: every law form, allocation and
// sensor of run_compiled, a translation unit of its own (simulation_loop.hpp says why).
#include "simulation_loop.hpp"

namespace rovsmc::detail {
ROVSMC_BODIES_OF_BUCKET(, 12)
}  // namespace rovsmc::detail
