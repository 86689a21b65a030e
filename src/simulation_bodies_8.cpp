// The simulation loop compiled for the paper's three presets on 8 thrusters (the BlueROV2 Heavy,
// scenarios/bluerov2_heavy.yaml): a translation unit of its own (simulation_loop.hpp says why).
#include "simulation_loop.hpp"

template bool rovsmc::detail::run_compiled_presets<8>(const ClosedLoop&, Measurement&,
                                                      const InitialConditions&,
                                                      const SimulationSettings&, LogSink*,
                                                      SimulationResult&);
