// The simulation loops compiled for 5 thrusters (the paper's vehicle, Table I): every law form,
// allocation and sensor of run_compiled, a translation unit of its own (simulation_loop.hpp says
// why).
#include "simulation_loop.hpp"

namespace rovsmc::detail {
ROVSMC_BODIES_OF_BUCKET(, 5)
}  // namespace rovsmc::detail
