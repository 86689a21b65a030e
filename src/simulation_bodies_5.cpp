// The simulation loop compiled for the paper's three presets on 5 thrusters (the paper's vehicle,
// Table I): a translation unit of its own (simulation_loop.hpp says why).
#include "simulation_loop.hpp"

template bool rovsmc::detail::run_compiled_presets<5>(const ClosedLoop&, Measurement&,
                                                      const InitialConditions&,
                                                      const SimulationSettings&, LogSink*,
                                                      SimulationResult&);
