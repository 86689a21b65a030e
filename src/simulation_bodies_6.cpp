// The simulation loops compiled for 6 thrusters (e.g. a BlueROV2,
// examples/vehicles/bluerov2_vectored6.yaml): every law form, allocation and sensor of
// run_compiled, a translation unit of its own (simulation_loop.hpp says why).
#include "simulation_loop.hpp"

namespace rovsmc::detail {
ROVSMC_BODIES_OF_BUCKET(, 6)
}  // namespace rovsmc::detail
