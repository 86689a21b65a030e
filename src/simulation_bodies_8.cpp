// The simulation loops compiled for 7 and 8 thrusters (the BlueROV2 Heavy,
// scenarios/bluerov2_heavy.yaml): every law form, allocation and sensor of run_compiled, a
// translation unit of its own (simulation_loop.hpp says why).
#include "simulation_loop.hpp"

namespace rovsmc::detail {
ROVSMC_BODIES_OF_BUCKET(, 8)
}  // namespace rovsmc::detail
